"""The FMUs' interface as their model descriptions declare it: defaults, units, bounds,
value references, outputs and the values of choice parameters.

Everything on the FMU side of ``experiments/`` and ``tests/`` reads these from here
rather than keeping its own copy, so a changed default or a renamed value reaches every
user at once.  (The NumPy reference model keeps its own constants on purpose;
``tests/test_interface.py`` compares them with what is read here.)

``of("plant")`` and ``of("controller")`` read ``target/fmu/*.fmu`` once per process;
``Interface(read_model_description(path))`` wraps any other description.  The
module-level functions take the FMU's key first::

    default("plant", "bio.I_sat")          # 450.0
    choice("plant", "mount.type", "fixed") # 2
    outputs("controller", "Integer")       # ("mode", "switches")

A choice parameter is an FMI Enumeration (items with values) or an Integer with min/max
whose description lists the allowed values, as in ``"1 tracker (...), 2 fixed (...)"``;
both give the same :meth:`Interface.choices`.
"""

from __future__ import annotations

import math
import re
from functools import cache
from pathlib import Path

from fmpy import read_model_description

from ..common import CONTROLLER_FMU, PLANT_FMU, THERMAL_FMU, WEATHER_FMU

#: The FMUs by key.
PATHS = {
    "plant": PLANT_FMU,
    "controller": CONTROLLER_FMU,
    "weather": WEATHER_FMU,
    "thermal": THERMAL_FMU,
}

#: "<value> <name>", optionally "<value> = <name>" or "<value>: <name>", in a description.
_CHOICE = re.compile(r"(?<![\w.])(-?\d+)\s*[=:]?\s*[`'\"]?([A-Za-z_][\w-]*)")


def _typed(var, text: str | None):
    """A start/min/max attribute as the variable's Python type (None if absent)."""
    if text is None:
        return None
    if var.type == "Real":
        return float(text)
    if var.type in ("Integer", "Enumeration"):
        return int(text)
    if var.type == "Boolean":
        return text in ("true", "1", True)
    return text


class Interface:
    """One FMU's model description, with variables by name."""

    def __init__(self, md):
        self.md = md
        self.identifier = md.coSimulation.modelIdentifier
        self.vars = {v.name: v for v in md.modelVariables}

    def var(self, name: str):
        """The ScalarVariable ``name``, with the FMU named in the error."""
        try:
            return self.vars[name]
        except KeyError:
            raise KeyError(f"{self.identifier} has no variable {name!r}") from None

    def vr(self, name: str) -> int:
        return self.var(name).valueReference

    def type(self, name: str) -> str:
        """ "Real", "Integer", "Enumeration", "Boolean" or "String"."""
        return self.var(name).type

    def default(self, name: str):
        """The declared start value, as float, int or bool."""
        v = self.var(name)
        if v.start is None:
            raise ValueError(f"{self.identifier}.{name} declares no start value")
        return _typed(v, v.start)

    def defaults(self, causality: str = "parameter") -> dict:
        """Every variable of ``causality`` that has a start value -> its default."""
        return {
            v.name: _typed(v, v.start)
            for v in self.md.modelVariables
            if v.causality == causality and v.start is not None
        }

    def unit(self, name: str) -> str | None:
        return self.var(name).unit

    def bounds(self, name: str) -> tuple:
        """(min, max) as declared, None where a side is open; for an Enumeration its
        smallest and largest item value."""
        v = self.var(name)
        if v.type == "Enumeration" and v.min is None and v.max is None:
            values = self.choices(name).values()
            return min(values), max(values)
        return _typed(v, v.min), _typed(v, v.max)

    def description(self, name: str) -> str:
        return self.var(name).description or ""

    def _names(self, causality: str, type_: str | None) -> tuple[str, ...]:
        return tuple(
            v.name
            for v in self.md.modelVariables
            if v.causality == causality and (type_ is None or v.type == type_)
        )

    def outputs(self, type_: str | None = None) -> tuple[str, ...]:
        """Output names in description order, optionally of one type."""
        return self._names("output", type_)

    def inputs(self, type_: str | None = None) -> tuple[str, ...]:
        return self._names("input", type_)

    def parameters(self, type_: str | None = None) -> tuple[str, ...]:
        return self._names("parameter", type_)

    def is_choice(self, name: str) -> bool:
        v = self.var(name)
        return v.type == "Enumeration" or (v.type == "Integer" and bool(self._listed(v)))

    def _listed(self, v) -> dict[str, int]:
        """Values listed in an Integer's description, within its min/max, naming both
        ends (a day number or a seed is not a choice)."""
        lo, hi = _typed(v, v.min), _typed(v, v.max)
        if lo is None or hi is None:
            return {}
        found: dict[str, int] = {}
        for value, name in _CHOICE.findall(v.description or ""):
            value = int(value)
            if lo <= value <= hi and value not in found.values() and name not in found:
                found[name] = value
        return found if {lo, hi} <= set(found.values()) else {}

    def choices(self, name: str) -> dict[str, int]:
        """The allowed values of a choice parameter: item name -> value."""
        v = self.var(name)
        if v.type == "Enumeration":
            items = v.declaredType.items
            # FMI 2.0 items carry their value; fall back to the 1-based position.
            return {
                it.name: int(it.value) if getattr(it, "value", None) is not None else k
                for k, it in enumerate(items, start=1)
            }
        listed = self._listed(v) if v.type == "Integer" else {}
        if not listed:
            raise ValueError(
                f"{self.identifier}.{name} is not a choice parameter "
                f"(type {v.type}, description {v.description!r})"
            )
        return listed

    def choice(self, name: str, item: str) -> int:
        """The value of choice ``item`` of parameter ``name``."""
        allowed = self.choices(name)
        try:
            return allowed[item]
        except KeyError:
            raise ValueError(
                f"{self.identifier}.{name}: {item!r} is not one of "
                f"{', '.join(f'{v} ({n})' for n, v in allowed.items())}"
            ) from None

    def experiment(self) -> tuple[float, float, float]:
        """(startTime, stopTime, stepSize) of the DefaultExperiment."""
        de = self.md.defaultExperiment
        return tuple(
            float(x) if x is not None else math.nan
            for x in (de.startTime, de.stopTime, de.stepSize)
        )


@cache
def of(fmu: str) -> Interface:
    """The interface of the built FMU ``"plant"`` or ``"controller"`` (read once)."""
    try:
        path = Path(PATHS[fmu])
    except KeyError:
        raise KeyError(f"unknown FMU {fmu!r}; one of {sorted(PATHS)}") from None
    if not path.is_file():
        raise FileNotFoundError(
            f"FMU not found: {path} (build it: cargo run --release -p build-fmu)"
        )
    return Interface(read_model_description(str(path)))


def var(fmu: str, name: str):
    return of(fmu).var(name)


def vr(fmu: str, name: str) -> int:
    return of(fmu).vr(name)


def default(fmu: str, name: str):
    return of(fmu).default(name)


def unit(fmu: str, name: str) -> str | None:
    return of(fmu).unit(name)


def bounds(fmu: str, name: str) -> tuple:
    return of(fmu).bounds(name)


def outputs(fmu: str, type_: str | None = None) -> tuple[str, ...]:
    return of(fmu).outputs(type_)


def inputs(fmu: str, type_: str | None = None) -> tuple[str, ...]:
    return of(fmu).inputs(type_)


def choices(fmu: str, name: str) -> dict[str, int]:
    return of(fmu).choices(name)


def choice(fmu: str, name: str, item: str) -> int:
    return of(fmu).choice(name, item)


def experiment(fmu: str = "plant") -> tuple[float, float, float]:
    return of(fmu).experiment()


def is_choice(fmu: str, name: str) -> bool:
    return of(fmu).is_choice(name)
