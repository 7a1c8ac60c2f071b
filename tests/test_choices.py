"""Choice parameters (MODEL.md section 9; INTERFACE.md) through FMPy: Integer variables
whose allowed values the description lists, set with fmi2SetInteger.  Integer, not
Enumeration, because masters such as OSP libcosim and Ecos cannot set Enumerations, which
made Baselines A and B unreachable there."""

from __future__ import annotations

import re

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from experiments.common import PAPER, gain_pct
from experiments.engine import interface
from experiments.engine.master import Options, run

#: The choice parameters the configurations of MODEL.md section 9 need.
REQUIRED = {("plant", "mount.type"), ("plant", "sky.source"), ("controller", "strategy")}


def choice_parameters() -> list[tuple[str, str]]:
    """Every parameter of either FMU that the description declares as a choice."""
    return sorted(
        (fmu, name)
        for fmu in ("plant", "controller")
        for name in interface.of(fmu).parameters()
        if interface.is_choice(fmu, name)
    )


def slave(fmu_files, fmu: str, name: str) -> FMU2Slave:
    """An instance with FMPy's own logger callbacks, logging on."""
    return getattr(fmu_files, fmu).instantiate(name, logging=True)


def test_choice_parameters_are_integer_with_their_values_listed(plant_fmu, controller_fmu):
    """Fails while the FMUs still declare these as Enumerations."""
    found = choice_parameters()
    assert REQUIRED <= set(found), REQUIRED - set(found)
    for fmu, name in found:
        v = interface.var(fmu, name)
        assert v.type == "Integer", f"{fmu} {name} is declared {v.type}"
        allowed = interface.choices(fmu, name)
        assert interface.bounds(fmu, name) == (min(allowed.values()), max(allowed.values()))
        assert interface.default(fmu, name) in allowed.values()


def test_every_choice_value_is_taken_through_set_integer(fmu_files):
    for fmu, name in choice_parameters():
        vr = interface.vr(fmu, name)
        start, stop, h = interface.experiment(fmu)
        for item, value in interface.choices(fmu, name).items():
            s = slave(fmu_files, fmu, f"{fmu}-{name}-{item}")
            s.setupExperiment(startTime=start, stopTime=stop)
            s.setInteger([vr], [value])
            s.enterInitializationMode()
            s.exitInitializationMode()
            assert s.getInteger([vr]) == [value], (name, item)
            s.doStep(start, h)
            s.terminate()
            s.freeInstance()


def test_sky_source_selects_the_dni_input(fmu_files):
    """sky.source = input: the DNI is the dni_in input; clear_sky: it is not."""
    start, stop, _ = interface.experiment("plant")
    noon = (start + stop) / 2  # mid design day: the sun is up
    dni_in = 777.0
    out = {}
    for item in ("clear_sky", "input"):
        s = slave(fmu_files, "plant", f"sky-{item}")
        s.setupExperiment(startTime=noon)
        s.setInteger(
            [interface.vr("plant", "sky.source")], [interface.choice("plant", "sky.source", item)]
        )
        s.enterInitializationMode()
        s.setReal([interface.vr("plant", "dni_in")], [dni_in])
        s.exitInitializationMode()
        s.doStep(noon, 1.0)
        (out[item],) = s.getReal([interface.vr("plant", "dni")])
        s.terminate()
        s.freeInstance()
    assert out["input"] == dni_in
    assert out["clear_sky"] > 0 and out["clear_sky"] != dni_in


def test_baselines_are_selected_by_integer_choices(fmu_files, monkeypatch):
    """The master sets mount.type and strategy with fmi2SetInteger and gets Baseline A
    (plant alone, fixed mount), Baseline B (tracking) and the dual-mode day."""
    calls = []
    set_integer = FMU2Slave.setInteger

    def spy(self, vr, values):
        calls.append((self.instanceName, list(vr), list(values)))
        return set_integer(self, vr, values)

    monkeypatch.setattr(FMU2Slave, "setInteger", spy)
    res = {c: run(fmu_files, c, None, Options(record=False), name=c) for c in ("A", "B", "dual")}

    mount, strategy = interface.vr("plant", "mount.type"), interface.vr("controller", "strategy")
    fixed, tracker = (interface.choice("plant", "mount.type", x) for x in ("fixed", "tracker"))
    dual_mode, tracking = (
        interface.choice("controller", "strategy", x) for x in ("dual_mode", "tracking")
    )
    assert ("plantA", [mount], [fixed]) in calls
    assert not any(name == "controllerA" for name, _, _ in calls), "Baseline A has no controller"
    assert ("plantB", [mount], [tracker]) in calls and (
        "controllerB",
        [strategy],
        [tracking],
    ) in calls
    assert ("plantdual", [mount], [tracker]) in calls
    assert ("controllerdual", [strategy], [dual_mode]) in calls

    e = {c: r.E_net / 1e3 for c, r in res.items()}
    target, tol, _ = PAPER["E_net_A"]
    assert e["A"] == pytest.approx(target, abs=tol)
    target, tol, _ = PAPER["E_net_dual"]
    assert e["dual"] == pytest.approx(target, abs=tol)
    target, tol, _ = PAPER["gain_vs_B"]
    assert gain_pct(e["dual"], e["B"]) == pytest.approx(target, abs=tol)
    assert e["B"] < e["A"] < e["dual"], e
    assert (res["B"].switches, res["dual"].switches) == (0, 2)


@pytest.mark.parametrize("side", ["below", "above"])
def test_a_value_outside_the_list_is_refused_naming_the_variable_and_the_values(
    fmu_files, capsys, side
):
    for fmu, name in choice_parameters():
        allowed = interface.choices(fmu, name)
        bad = min(allowed.values()) - 1 if side == "below" else max(allowed.values()) + 1
        s = slave(fmu_files, fmu, f"bad-{name}-{bad}")
        s.setupExperiment(startTime=interface.experiment(fmu)[0])
        capsys.readouterr()
        with pytest.raises(FMICallException):
            s.setInteger([interface.vr(fmu, name)], [bad])
        logged = capsys.readouterr().out  # FMPy's logger prints the FMU's messages
        s.freeInstance()
        line = next((m for m in logged.splitlines() if name in m), None)
        assert line is not None, (name, logged)
        assert re.search(rf"(?<![\d.-]){bad}(?![\d.])", line), (bad, line)
        for item, value in allowed.items():
            # Each allowed value next to its name, in either order: "1 (tracker)", "fixed = 2".
            near = (
                rf"(?<![\d.]){value}\W{{1,4}}{re.escape(item)}"
                rf"|{re.escape(item)}\W{{1,4}}{value}(?![\d.])"
            )
            assert re.search(near, line), (item, value, line)
