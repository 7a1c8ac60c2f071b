"""Both FMUs and BpvSystem.ssp in OSP libcosim (libcosimpy), against the FMPy master
(FMI.md item 33). The recipes are the README's "Running in other masters".

libcosim times are integer nanoseconds. `CosimExecution.from_ssp_file` starts at the
SSD's DefaultExperiment (08:00) and takes its step from the OSP annotation;
`from_step_size` always starts at t = 0 (midnight), so the design day is the
difference of the totals read at 08:00 and 18:00.
"""

from __future__ import annotations

import pytest
from other_masters import (
    CHOICES,
    COUPLED,
    REL,
    SSP,
    TOTALS,
    fmpy_reference,
    require_integer,
    value_reference,
    variable_type,
    window,
)

from experiments.common import CONTROLLER_FMU, FIXED, PLANT_FMU, START, STOP, TRACKING

try:
    from libcosimpy.CosimEnums import CosimVariableCausality
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)  # loads libcosimc.so
except (ImportError, OSError) as e:  # the wheel's library cannot load here
    pytest.skip(f"libcosimpy cannot be used on this machine: {e}", allow_module_level=True)

NS = 1_000_000_000


def ns(t: float) -> int:
    return int(round(t * NS))


class Run:
    """An execution with a last-value observer and the variables of each slave by name."""

    def __init__(self, execution: CosimExecution):
        self.ex = execution
        self.obs = CosimObserver.create_last_value()
        self.ex.add_observer(self.obs)
        self.index = {i.name.decode(): i.index for i in self.ex.slave_infos()}
        self.vars = {
            name: {v.name.decode(): v for v in self.ex.slave_variables(i)}
            for name, i in self.index.items()
        }

    def vr(self, slave: str, name: str) -> int:
        return self.vars[slave][name].reference

    def real(self, slave: str, *names: str) -> dict:
        vals = self.obs.last_real_values(self.index[slave], [self.vr(slave, n) for n in names])
        return dict(zip(names, vals, strict=False))

    def integer(self, slave: str, name: str) -> int:
        return self.obs.last_integer_values(self.index[slave], [self.vr(slave, name)])[0]

    def set_integer(self, slave: str, name: str, value: int) -> None:
        assert name in self.vars[slave], f"libcosim does not see {slave}.{name}"
        assert self.ex.integer_initial_value(self.index[slave], self.vr(slave, name), value)

    def until(self, t: float) -> None:
        assert self.ex.simulate_until(ns(t)), f"simulate_until({t} s) failed"
        assert self.ex.status().current_time == ns(t)

    def totals(self) -> dict:
        return self.real("plant", *TOTALS)


def from_ssp() -> Run:
    assert SSP.is_file(), f"{SSP} is missing: run `cargo run --release -p build-fmu`"
    # No step size given: it must come from the SSD's OSP annotation (without one,
    # libcosim's SSP loader crashes the process).
    return Run(CosimExecution.from_ssp_file(str(SSP)))


def hand_built(controller: bool = True) -> Run:
    """The README recipe for a system built in code: 1 s steps, the four connections."""
    ex = CosimExecution.from_step_size(step_size=ns(1.0))
    ex.add_local_slave(CosimLocalSlave(fmu_path=str(PLANT_FMU), instance_name="plant"))
    if controller:
        ex.add_local_slave(
            CosimLocalSlave(fmu_path=str(CONTROLLER_FMU), instance_name="controller")
        )
    run = Run(ex)
    if controller:
        p, c = run.index["plant"], run.index["controller"]
        for name in COUPLED:
            ex.connect_real_variables(p, run.vr("plant", name), c, run.vr("controller", name))
        ex.connect_real_variables(c, run.vr("controller", "u_cmd"), p, run.vr("plant", "u_cmd"))
        # The plant's calculated limits, copied as the README says (libcosim cannot
        # read them before the run, so they come from the FMPy run of the plant).
        for name, value in zip(
            ("beta_min", "beta_max"), fmpy_reference("dual").limits, strict=False
        ):
            assert ex.real_initial_value(c, run.vr("controller", name), value)
    return run


def check_against_fmpy(config: str, totals: dict, switches: int | None) -> None:
    ref = fmpy_reference(config)
    assert totals["E_net"] == pytest.approx(ref.E_net, rel=REL)
    assert totals["E_bio"] == pytest.approx(ref.E_bio, rel=REL)
    assert totals["E_standby"] == pytest.approx(ref.E_standby, rel=1e-9, abs=1e-6)
    if switches is not None:
        assert switches == ref.switches


def test_ssp_design_day_dual_mode():
    run = from_ssp()
    assert set(run.index) == {"plant", "controller"}
    assert run.ex.status().current_time == ns(START)  # the SSD's DefaultExperiment
    run.until(STOP)
    totals = run.totals()
    check_against_fmpy("dual", totals, run.integer("controller", "switches"))
    assert run.integer("controller", "switches") == 2
    # The SSD's ParameterBindings gave the controller the plant's limits, bit for bit
    # (the controller's own defaults are the rounded ±55.636).
    limits = run.real("plant", "linkage.beta_min", "linkage.beta_max")
    clamps = run.real("controller", "beta_min", "beta_max")
    assert (clamps["beta_min"], clamps["beta_max"]) == (
        limits["linkage.beta_min"],
        limits["linkage.beta_max"],
    )
    assert clamps["beta_max"] != 55.636


def test_ssp_baseline_b():
    require_integer(CONTROLLER_FMU, "strategy", "libcosim", "Baseline B")
    run = from_ssp()
    run.set_integer("controller", "strategy", TRACKING)
    run.until(STOP)
    check_against_fmpy("B", run.totals(), run.integer("controller", "switches"))
    assert run.integer("controller", "switches") == 0


def test_hand_built_system_from_midnight_gives_the_design_day_as_a_difference():
    run = hand_built()
    run.until(START)
    at_start, switches_at_start = run.totals(), run.integer("controller", "switches")
    run.until(STOP)
    at_stop, switches = run.totals(), run.integer("controller", "switches")
    check_against_fmpy("dual", window(at_start, at_stop), switches - switches_at_start)
    assert switches - switches_at_start == 2
    # What a master that starts at t = 0 silently gets if it reads the totals at the
    # end: the tracker's standby through the night, 18 h instead of 10 h.
    assert at_stop["E_standby"] == pytest.approx(fmpy_reference("dual").E_standby * 18 / 10)
    assert at_stop["E_net"] < 0.95 * fmpy_reference("dual").E_net


def test_plant_alone_baseline_a():
    require_integer(PLANT_FMU, "mount.type", "libcosim", "Baseline A")
    run = hand_built(controller=False)
    run.set_integer("plant", "mount.type", FIXED)
    run.until(START)
    at_start = run.totals()
    run.until(STOP)
    totals = window(at_start, run.totals())
    check_against_fmpy("A", totals, None)
    assert totals["E_drive"] == 0 and totals["E_standby"] == 0


def test_what_libcosim_does_with_the_choice_parameters():
    """libcosim drops FMI Enumeration variables (it logs a warning, then the variable
    does not exist for it, not even by value reference); Integers it sets."""
    run = hand_built()
    for slave, fmu, name in CHOICES:
        if variable_type(fmu, name) == "Enumeration":
            assert name not in run.vars[slave]
            vr = value_reference(fmu, name)
            assert not run.ex.integer_initial_value(run.index[slave], vr, 1), name
        else:
            assert run.vars[slave][name].causality == CosimVariableCausality.PARAMETER.value
            assert run.ex.integer_initial_value(run.index[slave], run.vr(slave, name), 1), name


@pytest.mark.parametrize("name", ["BpvSystemWeather", "BpvSystemThermal"])
def test_weather_systems_from_ssp(name, fmu_files):
    """libcosim loads the systems with weather, applies their bindings (the String
    `file` too: the weather FMU reads the TMY3 file in its resources) and starts at the
    SSD's DefaultExperiment (1 January 00:00); the first hour agrees with the FMPy master."""
    from experiments.common import THERMAL_FMU, WEATHER_FMU
    from experiments.engine.master import FmuFiles, Options, run as master_run

    path = SSP.parent / f"{name}.ssp"
    assert path.is_file(), f"{path} is missing: run `cargo run --release -p build-fmu`"
    run = Run(CosimExecution.from_ssp_file(str(path)))
    thermal = name == "BpvSystemThermal"
    assert set(run.index) == {"weather", "plant", "controller"} | (
        {"thermal"} if thermal else set()
    )
    assert run.ex.status().current_time == 0
    run.until(3600.0)
    site = ("site.latitude", "site.longitude", "site.utc_offset")
    assert run.real("plant", *site) == run.real("weather", *site)
    assert run.real("plant", *site)["site.latitude"] == pytest.approx(36.1)
    files = FmuFiles(
        PLANT_FMU, CONTROLLER_FMU, weather=WEATHER_FMU, thermal=THERMAL_FMU if thermal else None
    )
    try:
        ref = master_run(
            files, "dual", {"weather": {"file": "723170TYA.CSV"}}, Options(start=0.0, stop=3600.0)
        )
    finally:
        files.cleanup()
    outs = ("dni", "dhi", "t_amb", "wind_speed")
    assert run.real("weather", *outs) == {k: ref.traj[f"weather.{k}"][-1] for k in outs}
    assert run.real("plant", "E_net")["E_net"] == pytest.approx(ref.E_net, rel=1e-12)
    if thermal:
        assert 0.0 < run.real("thermal", "f_T")["f_T"] < 1.0  # a January night: cold culture


def test_thermal_system_starts_the_culture_at_the_files_ambient():
    """libcosim reads the initial unknowns in Initialization Mode and passes the
    weather's t_amb to the thermal FMU then: they must be the file's (6.1 degC on
    1 January at Greensboro), not the defaults (0 degC), so the culture starts there."""
    path = SSP.parent / "BpvSystemThermal.ssp"
    assert path.is_file(), f"{path} is missing: run `cargo run --release -p build-fmu`"
    run = Run(CosimExecution.from_ssp_file(str(path)))
    run.until(1.0)
    t_amb = run.real("weather", "t_amb")["t_amb"]
    assert 5.0 < t_amb < 7.0, t_amb
    # One second of a January night cannot move the culture by more than a few mK.
    assert run.real("thermal", "T")["T"] == pytest.approx(t_amb, abs=0.01)
