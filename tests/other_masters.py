"""What tests/test_libcosim.py and tests/test_ecos.py share: the FMPy reference (the
Gauss-Seidel master of experiments/engine/master.py), the tolerance, and the check that a
choice parameter is an FMI Integer, which is all libcosim and Ecos can set."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import pytest
from fmpy import read_model_description

from experiments.common import CONTROLLER_FMU, FMU_DIR, PLANT_FMU, START, STOP
from experiments.engine.master import FmuFiles, Options, run

SSP = FMU_DIR / "BpvSystem.ssp"
#: libcosim and Ecos are Jacobi masters (both FMUs step from the same communication
#: point), experiments/engine/master.py is Gauss-Seidel: close, not bit-identical.
REL = 5e-4
#: The four totals of the plant read at the end of a run.
TOTALS = ("E_bio", "E_drive", "E_standby", "E_net")
#: The controller's ParameterBindings set in the SSD (build-fmu/src/ssp.rs).
PARAMETER_SET = "linkage_limits"
DESIGN_DAY = (START, STOP)
COUPLED = ("I_av", "beta", "sun_zenith")
#: The choice parameters: (instance name, FMU, variable).
CHOICES = (
    ("plant", PLANT_FMU, "mount.type"),
    ("plant", PLANT_FMU, "sky.source"),
    ("controller", CONTROLLER_FMU, "strategy"),
)


@cache
def fmpy_reference(config: str):
    """The design day of one configuration ("A", "B", "dual") through the FMPy master."""
    files = FmuFiles(PLANT_FMU, CONTROLLER_FMU)
    try:
        return run(files, config, None, Options(record=False))
    finally:
        files.cleanup()


@cache
def _variables(fmu: Path) -> dict:
    return {v.name: v for v in read_model_description(str(fmu)).modelVariables}


def variable_type(fmu: Path, name: str) -> str:
    """The FMI type element of a variable ("Real", "Integer", "Enumeration", ...)."""
    return _variables(fmu)[name].type


def value_reference(fmu: Path, name: str) -> int:
    return _variables(fmu)[name].valueReference


def require_integer(fmu: Path, name: str, master: str, case: str) -> None:
    """Skip when a choice parameter is still an FMI Enumeration: libcosim and Ecos drop
    Enumeration variables, so the case cannot be selected in them. Once the variable is
    an Integer the test runs."""
    ty = variable_type(fmu, name)
    if ty == "Enumeration":
        pytest.skip(
            f"{case} needs {fmu.stem}.{name} = Integer, but it is an FMI Enumeration, "
            f"which {master} ignores"
        )
    assert ty == "Integer", f"{fmu.stem}.{name} is {ty}"


def window(at_start: dict, at_stop: dict) -> dict:
    """Totals over the design day from the totals read at 08:00 and 18:00 of a run
    that started at midnight."""
    return {k: at_stop[k] - at_start[k] for k in at_stop}
