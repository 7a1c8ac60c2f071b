"""Parameter values for the FMUs: ``--set`` and scenario files parsed into overrides,
checked against the model descriptions, coerced to the variables' types, and set on an
instance; the configurations' own choices refused as overrides."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path
from typing import TYPE_CHECKING

from ..common import CONFIGURATIONS
from . import interface

if TYPE_CHECKING:
    from fmpy.fmi2 import FMU2Slave

    from .master import FmuFile

#: The override groups, one per FMU.
GROUPS = ("plant", "controller", "weather", "thermal")


def coerce(var, value, choices: dict[str, int] | None = None):
    """Convert a value (possibly a string from the command line) to the variable's type;
    a choice parameter also takes the name of one of its ``choices``."""
    if var.type == "String":
        return str(value)
    if var.type == "Boolean":
        if isinstance(value, str):
            if value.lower() not in ("true", "false", "1", "0"):
                raise ValueError(f"{var.name}: {value!r} is not a Boolean")
            return value.lower() in ("true", "1")
        return bool(value)
    if var.type in ("Integer", "Enumeration"):
        if isinstance(value, str) and not value.lstrip("-").isdigit() and choices:
            if value not in choices:
                raise ValueError(f"{var.name}: {value!r} is not one of {list(choices)}")
            return choices[value]
        try:
            # int() of the text keeps every digit (float() would round 4294967468).
            i = (
                int(value)
                if isinstance(value, str) and value.strip().lstrip("-+").isdigit()
                else _whole(float(value))
            )
        except (ValueError, OverflowError):
            raise ValueError(f"{var.name}: {value!r} is not an integer") from None
        # fmi2Integer is 32 bits: a larger value would reach the FMU modulo 2**32.
        lo = int(var.min) if var.min is not None else INT32[0]
        hi = int(var.max) if var.max is not None else INT32[1]
        if not (max(lo, INT32[0]) <= i <= min(hi, INT32[1])):
            raise ValueError(
                f"{var.name} = {value}: must lie in [{max(lo, INT32[0])}, "
                f"{min(hi, INT32[1])}] (the variable's declared range, within "
                f"the 32 bits of an FMI Integer)"
            )
        return i
    return float(value)


#: The range of an fmi2Integer.
INT32 = (-(2**31), 2**31 - 1)


def _whole(f: float) -> int:
    if f != int(f):
        raise ValueError
    return int(f)


def set_values(fmu: FMU2Slave, file: FmuFile, values: dict) -> None:
    """Set parameters/inputs by name, using the setter that matches each variable's type."""
    for name, value in values.items():
        var = file.iface.var(name)
        v = coerce(var, value, file.iface.choices(name) if file.iface.is_choice(name) else None)
        if var.type == "Real":
            fmu.setReal([var.valueReference], [v])
        elif var.type in ("Integer", "Enumeration"):
            fmu.setInteger([var.valueReference], [v])
        elif var.type == "Boolean":
            fmu.setBoolean([var.valueReference], [v])
        elif var.type == "String":
            fmu.setString([var.valueReference], [v])
        else:
            raise TypeError(f"{name}: unsupported type {var.type}")


def check_overrides(overrides: dict[str, dict]) -> None:
    """Convert every override with its FMU's declared type and range (as ``set_values``
    will), so that a bad value fails here naming the variable, before any simulation."""
    for fmu, values in overrides.items():
        if not values:
            continue
        iface = interface.of(fmu)
        for name, value in values.items():
            var = iface.var(name)
            coerce(var, value, iface.choices(name) if iface.is_choice(name) else None)


def refuse_configured(overrides: dict[str, dict]) -> None:
    """Refuse an override of a parameter that each configuration sets itself (the
    mount, the controller's strategy): the configuration would win without a word."""
    for plant, ctrl in CONFIGURATIONS.values():
        for fmu, fixed in (("plant", plant), ("controller", ctrl or {})):
            clash = sorted(set(overrides.get(fmu) or {}) & set(fixed))
            if clash:
                raise ValueError(
                    f"{', '.join(f'{fmu}.{n}' for n in clash)} cannot be overridden: each "
                    f"configuration sets it (A, B and dual differ in "
                    f"{', '.join(f'{f}.{n}' for f, n in _configured())}); leave it out"
                )


def _configured() -> list[tuple[str, str]]:
    names = set()
    for plant, ctrl in CONFIGURATIONS.values():
        names |= {("plant", n) for n in plant} | {("controller", n) for n in ctrl or {}}
    return sorted(names)


def parse_set(items: list[str]) -> dict[str, dict]:
    """``["plant.array.P=75", "controller.K_p=1", "thermal.cool.enabled=true"]`` ->
    ``{"plant": {...}, "controller": {...}, "weather": {...}, "thermal": {...}}``.

    Values stay strings; they are converted with the variable's declared type when set.
    """
    out: dict[str, dict] = {g: {} for g in GROUPS}
    for item in items:
        key, sep, value = item.partition("=")
        fmu, dot, name = key.partition(".")
        if not sep or not dot or fmu not in out:
            raise ValueError(
                f"--set expects FMU.NAME=VALUE with FMU one of {', '.join(GROUPS)}, got {item!r}"
            )
        out[fmu][name] = value.strip()
    return out


#: Scenario-file sections that map onto plant/controller variables: section -> (fmu,
#: the prefixes a short key may stand for).  A short key is the one variable of the FMU
#: that one of the prefixes completes; a key with a dot is a full name.
_SECTIONS = {
    "site": ("plant", ("site.",)),
    "noise": ("plant", ("sensor.noise_",)),
    "gains": ("controller", ("",)),
    "geometry": ("plant", ("array.", "linkage.")),
    "plant": ("plant", ("",)),
    "controller": ("controller", ("",)),
    "weather": ("weather", ("",)),
    "thermal": ("thermal", ("",)),
}


def _qualify(fmu: str, prefixes: tuple[str, ...], key: str) -> str:
    """The variable a scenario key names (checked against the FMU's description)."""
    names = interface.of(fmu).vars
    full = [key] if "." in key else [p + key for p in prefixes if p + key in names]
    if len(full) != 1 or full[0] not in names:
        raise ValueError(
            f"{interface.of(fmu).identifier} has no variable for scenario key "
            f"{key!r} (tried {[p + key for p in prefixes]})"
        )
    return full[0]


def load_scenario(path: Path | str) -> tuple[dict[str, dict], dict[str, float]]:
    """Read a JSON or TOML scenario file.

    Sections: ``site`` (latitude, longitude, utc_offset, day_of_year), ``geometry``
    (P, D, area -> array.*, L, stroke, e, ... -> linkage.*), ``gains`` (controller K_p ...),
    ``noise`` (sigma, seed, start, stop, period -> sensor.noise_*), ``plant`` and
    ``controller``, ``weather`` and ``thermal`` (any variable by its full name),
    ``window`` (start, stop in s).  Returns (overrides, window).
    """
    path = Path(path)
    text = path.read_bytes()
    data = tomllib.loads(text.decode()) if path.suffix == ".toml" else json.loads(text)
    overrides: dict[str, dict] = {g: {} for g in GROUPS}
    window = {}
    for section, content in data.items():
        if section == "window":
            window = {k: float(v) for k, v in content.items()}
            unknown = set(window) - {"start", "stop"}
            if unknown:
                raise ValueError(f"{path}: unknown window keys {sorted(unknown)}")
            continue
        if section not in _SECTIONS:
            raise ValueError(f"{path}: unknown section [{section}]")
        fmu, prefixes = _SECTIONS[section]
        for k, v in content.items():
            overrides[fmu][_qualify(fmu, prefixes, k)] = v
    return overrides, window


def merge(*overrides: dict | None) -> dict[str, dict]:
    """Merge override dicts ``{"plant": ..., "controller": ..., "weather": ...,
    "thermal": ...}``; later ones win."""
    out: dict[str, dict] = {g: {} for g in GROUPS}
    for o in overrides:
        for fmu in GROUPS:
            out[fmu].update((o or {}).get(fmu, {}))
    return out


def baseline_a_mount(latitude: float) -> dict[str, float]:
    """Baseline A's fixed mount at a site (MODEL.md section 9): tilt = |latitude|, facing
    the equator (azimuth 180° north of it, 0° south of it)."""
    return {
        "mount.fixed_tilt": abs(float(latitude)),
        "mount.fixed_azimuth": 180.0 if latitude >= 0 else 0.0,
    }
