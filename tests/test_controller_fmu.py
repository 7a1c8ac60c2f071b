"""BpvController through FMPy with a master written out in the test itself (issue 4):
independent of experiments/master.py, so a bug there cannot hide one here."""

from __future__ import annotations

import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

START, STOP = 28800.0, 64800.0


class Fmu:
    """One FMU2Slave with value references by name and captured log messages."""

    def __init__(self, path, unzipdir, name):
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.log = []
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=str(unzipdir),
                               modelIdentifier=self.md.coSimulation.modelIdentifier,
                               instanceName=name,
                               fmiCallLogger=None)
        self.slave.instantiate(loggingOn=True, callbacks=None)

    def real(self, *names):
        return self.slave.getReal([self.vr[n] for n in names])

    def set_real(self, **values):
        self.slave.setReal([self.vr[n] for n in values], list(values.values()))


@pytest.fixture
def pair(fmu_files):
    plant = Fmu(fmu_files.plant.path, fmu_files.plant.dir, "plant")
    ctrl = Fmu(fmu_files.controller.path, fmu_files.controller.dir, "controller")
    yield plant, ctrl
    for f in (plant, ctrl):
        f.slave.freeInstance()


def initialise(plant, ctrl, strategy=1):
    for f in (plant, ctrl):
        f.slave.setupExperiment(startTime=START, stopTime=STOP)
    plant.slave.enterInitializationMode()
    plant.slave.exitInitializationMode()
    lo, hi = plant.real("linkage.beta_min", "linkage.beta_max")
    ctrl.set_real(beta_min=lo, beta_max=hi)
    ctrl.slave.setInteger([ctrl.vr["strategy"]], [strategy])
    ctrl.slave.enterInitializationMode()
    ctrl.slave.exitInitializationMode()


def test_gauss_seidel_design_day_meets_section_10(pair):
    plant, ctrl = pair
    initialise(plant, ctrl)
    mode2_steps = 0
    t = START
    for k in range(int(STOP - START)):
        t = START + k
        ctrl.set_real(**dict(zip(("I_av", "beta", "sun_zenith"),
                                 plant.real("I_av", "beta", "sun_zenith"))))
        ctrl.slave.doStep(t, 1.0)
        (u,) = ctrl.real("u_cmd")
        mode2_steps += ctrl.slave.getInteger([ctrl.vr["mode"]])[0] == 2
        plant.set_real(u_cmd=u)
        plant.slave.doStep(t, 1.0)
    (switches,) = ctrl.slave.getInteger([ctrl.vr["switches"]])
    (e_net,) = plant.real("E_net")
    assert switches == 2
    assert mode2_steps / 3600.0 == pytest.approx(5.28, abs=0.2)
    assert e_net / 1e3 == pytest.approx(1482.6, rel=0.01)


def test_tunable_parameters_act_at_the_next_sample_fixed_ones_are_refused(pair, capsys):
    plant, ctrl = pair
    initialise(plant, ctrl)
    # Mode I, e = 0.1 deg: the linear range (|u| < omega_max), no derivative kick.
    ctrl.set_real(I_av=100.0, beta=29.9, sun_zenith=30.0)
    ctrl.slave.doStep(START, 1.0)
    (u1,) = ctrl.real("u_cmd")
    e = 30.0 - 29.9
    assert u1 == pytest.approx(1.25 * e + 0.05 * e, rel=1e-12)
    ctrl.set_real(K_p=0.5)  # tunable: accepted while stepping
    (u_held,) = ctrl.real("u_cmd")
    assert u_held == u1, "a tunable change does not act before the next sample"
    ctrl.slave.doStep(START + 1.0, 1.0)
    (u2,) = ctrl.real("u_cmd")
    assert u2 == pytest.approx(0.5 * e + 0.05 * 2 * e, rel=1e-12)
    with pytest.raises(FMICallException):
        ctrl.set_real(Ts=2.0)  # fixed after initialisation
    out = capsys.readouterr().out
    assert "Ts is a fixed parameter" in out


def test_invalid_parameters_are_reported_with_name_and_value(pair, capsys):
    plant, ctrl = pair
    ctrl.slave.setupExperiment(startTime=START)
    ctrl.set_real(beta_min=30.0, beta_max=-30.0)
    ctrl.slave.enterInitializationMode()
    with pytest.raises(FMICallException):
        ctrl.slave.exitInitializationMode()
    out = capsys.readouterr().out
    assert "beta_min = 30" in out, out
