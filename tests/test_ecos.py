"""Both FMUs and BpvSystem.ssp in Ecos (ecospy), against the FMPy master (FMI.md item
33). The recipes are the README's "Running in other masters".

ecospy 0.7.2 can only run from t = 0 (midnight): `init(start_time=...)` sets the FMUs
up at that time but leaves its own clock at 0, so every doStep is refused and Ecos
goes on without saying so. The design day is therefore the difference of the totals
read at 08:00 and 18:00, reached with `step(n)` (its `step_until(t)` stops one step
short of t).
"""

from __future__ import annotations

import pytest
from other_masters import (
    CHOICES,
    PARAMETER_SET,
    REL,
    SSP,
    TOTALS,
    fmpy_reference,
    require_integer,
    variable_type,
    window,
)

from experiments.common import CONTROLLER_FMU, FIXED, PLANT_FMU, START, STOP, TRACKING

try:
    from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure  # loads libecosc.so

    EcosLib.set_log_level("err")
except (ImportError, OSError) as e:  # e.g. libtbb.so.12 missing (the Makefile installs it)
    pytest.skip(f"ecospy cannot be used on this machine: {e}", allow_module_level=True)

STEP = 1.0


def totals(sim: EcosSimulation) -> dict:
    return {k: sim.get_real(f"plant::{k}") for k in TOTALS}


def to(sim: EcosSimulation, t: float) -> None:
    """Step to t with an explicit step count, and check the clock got there."""
    n = round((t - sim.get_time()) / STEP)
    sim.step(n)
    assert sim.get_time() == t


def design_day(sim: EcosSimulation, parameter_set: str | None, controller: bool = True):
    """init at 0, then the totals (and switches) over [08:00, 18:00]."""
    assert sim.init(parameter_set=parameter_set)
    assert sim.get_time() == 0.0
    to(sim, START)
    at_start = totals(sim)
    switches_at_start = sim.get_integer("controller::switches") if controller else 0
    to(sim, STOP)
    day = window(at_start, totals(sim))
    switches = (sim.get_integer("controller::switches") if controller else 0) - switches_at_start
    sim.terminate()
    return day, switches


def check_against_fmpy(config: str, day: dict, switches: int) -> None:
    ref = fmpy_reference(config)
    assert day["E_net"] == pytest.approx(ref.E_net, rel=REL)
    assert day["E_bio"] == pytest.approx(ref.E_bio, rel=REL)
    assert day["E_standby"] == pytest.approx(ref.E_standby, rel=1e-9, abs=1e-6)
    assert switches == ref.switches


def ssp_simulation() -> EcosSimulation:
    assert SSP.is_file(), f"{SSP} is missing: run `cargo run --release -p build-fmu`"
    return EcosSimulation(ssp_path=str(SSP), step_size=STEP)


def test_ssp_design_day_dual_mode():
    with ssp_simulation() as sim:
        day, switches = design_day(sim, PARAMETER_SET)
        # The SSD's ParameterBindings reached the controller, bit for bit.
        assert sim.get_real("controller::beta_max") == sim.get_real("plant::linkage.beta_max")
        assert sim.get_real("controller::beta_min") == sim.get_real("plant::linkage.beta_min")
        assert sim.get_real("controller::beta_max") != 55.636  # not the rounded default
    check_against_fmpy("dual", day, switches)
    assert switches == 2


def test_ssp_baseline_b():
    require_integer(CONTROLLER_FMU, "strategy", "Ecos", "Baseline B")
    with ssp_simulation() as sim:
        sim.set_integer("controller::strategy", TRACKING)  # applied in init
        day, switches = design_day(sim, PARAMETER_SET)
        assert sim.get_integer("controller::strategy") == TRACKING
    check_against_fmpy("B", day, switches)
    assert switches == 0


def test_plant_alone_baseline_a():
    require_integer(PLANT_FMU, "mount.type", "Ecos", "Baseline A")
    with EcosSimulationStructure() as ss:
        ss.add_model("plant", str(PLANT_FMU))
        ss.add_parameter_set("A", {"plant::mount.type": FIXED})
        with EcosSimulation(structure=ss, step_size=STEP) as sim:
            day, _ = design_day(sim, "A", controller=False)
            assert sim.get_integer("plant::mount.type") == FIXED
    check_against_fmpy("A", day, 0)
    assert day["E_drive"] == 0 and day["E_standby"] == 0


def test_hand_built_structure_dual_mode():
    """The coupled pair built in code, with the limits copied as the README says."""
    ref = fmpy_reference("dual")
    with EcosSimulationStructure() as ss:
        ss.add_model("plant", str(PLANT_FMU))
        ss.add_model("controller", str(CONTROLLER_FMU))
        for name in ("I_av", "beta", "sun_zenith"):
            ss.make_real_connection(f"plant::{name}", f"controller::{name}")
        ss.make_real_connection("controller::u_cmd", "plant::u_cmd")
        ss.add_parameter_set(
            "limits", {"controller::beta_min": ref.limits[0], "controller::beta_max": ref.limits[1]}
        )
        with EcosSimulation(structure=ss, step_size=STEP) as sim:
            day, switches = design_day(sim, "limits")
    check_against_fmpy("dual", day, switches)


def test_what_ecos_does_with_the_choice_parameters():
    """Ecos drops FMI Enumeration variables silently: no property of that name, so
    neither get nor set; Integers it reads and writes."""
    with ssp_simulation() as sim:
        for instance, fmu, name in CHOICES:
            if variable_type(fmu, name) == "Enumeration":
                with pytest.raises(Exception, match="No int property"):
                    sim.get_integer(f"{instance}::{name}")
                with pytest.raises(Exception, match="No int property"):
                    sim.set_integer(f"{instance}::{name}", 1)
            else:
                sim.set_integer(f"{instance}::{name}", 1)
                assert sim.init(parameter_set=PARAMETER_SET)
                assert sim.get_integer(f"{instance}::{name}") == 1


@pytest.mark.xfail(
    strict=True,
    reason="ecospy 0.7.2: init(start_time) sets the FMUs up at "
    "start_time but leaves the master clock at 0; if this passes, Ecos honours "
    "start times and the README's Ecos recipe can start at 08:00",
)
def test_ecos_honours_a_start_time():
    with ssp_simulation() as sim:
        sim.init(start_time=START, parameter_set=PARAMETER_SET)
        assert sim.get_time() == START


@pytest.mark.xfail(
    strict=True,
    reason="ecospy 0.7.2: step_until(t) stops one step short of t; "
    "if this passes, the README's Ecos recipe can use step_until",
)
def test_ecos_step_until_reaches_the_time():
    with ssp_simulation() as sim:
        sim.init(parameter_set=PARAMETER_SET)
        sim.step_until(10.0)
        assert sim.get_time() == 10.0
