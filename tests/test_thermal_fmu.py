"""BpvThermal through FMPy: validation, simulate_fmu with defaults and with an input
table, the steady state against an independent root of the heat balance, f_T(T_opt) = 1,
and a Gauss-Seidel coupling with the plant and the controller (MODEL.md section 12)."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

ROOT = Path(__file__).resolve().parents[1]
THERMAL_FMU = ROOT / "target" / "fmu" / "BpvThermal.fmu"
SIGMA = 5.670374419e-8  # Stefan-Boltzmann, W/(m2 K4), CODATA 2018


@pytest.fixture(scope="module")
def thermal_fmu() -> Path:
    if not THERMAL_FMU.is_file():
        pytest.fail(
            f"{THERMAL_FMU} is missing: run `cargo run --release -p build-fmu`", pytrace=False
        )
    return THERMAL_FMU


@pytest.fixture(scope="module")
def defaults(thermal_fmu) -> dict:
    """Start values of the parameters and inputs, by name, from the model description."""
    md = read_model_description(str(thermal_fmu))
    out = {}
    for v in md.modelVariables:
        if v.start is None:
            continue
        out[v.name] = {"Real": float, "Integer": int}.get(
            v.type, lambda s: s in ("true", "1", True)
        )(v.start)
    return out


def net_heat(p: dict, T: float, i_eff: float, t_amb: float, wind: float) -> float:
    """C dT/dt in W, written out from MODEL.md section 12 (independently of the FMU)."""
    a_s = p["tubes"] * math.pi * p["D"] / 1000.0 * p["L_tube"]
    q_sun = p["absorptance"] * p["area"] * i_eff
    q_conv = (5.7 + 3.8 * wind) * a_s * (T - t_amb)
    t_sky = 0.0552 * (t_amb + 273.15) ** 1.5
    q_rad = p["emissivity"] * SIGMA * p["F_sky"] * a_s * ((T + 273.15) ** 4 - t_sky**4)
    q_cool = 0.0
    if p["cool.enabled"]:
        q_cool = min(p["cool.Q_max"], max(0.0, p["cool.K"] * (T - p["cool.T_set"])))
    return q_sun - q_conv - q_rad - q_cool


def f_t(T: float, t_min: float, t_opt: float, t_max: float) -> float:
    """The cardinal temperature model with inflexion, from MODEL.md section 12."""
    if not t_min < T < t_max:
        return 0.0
    return (
        (T - t_max)
        * (T - t_min) ** 2
        / (
            (t_opt - t_min)
            * ((t_opt - t_min) * (T - t_opt) - (t_opt - t_max) * (t_opt + t_min - 2 * T))
        )
    )


OUTPUTS = [
    "T",
    "T_peak",
    "f_T",
    "Q_sun",
    "Q_conv",
    "Q_rad",
    "Q_cool",
    "P_cool",
    "E_cool",
    "t_above_T_max",
]


def test_fmpy_validation_is_clean(thermal_fmu):
    assert validate_fmu(str(thermal_fmu)) == []


def test_deg_c_is_kelvin_with_an_offset(thermal_fmu):
    md = read_model_description(str(thermal_fmu))
    (deg_c,) = [u for u in md.unitDefinitions if u.name == "degC"]
    b = deg_c.baseUnit
    assert (b.K, b.kg, b.m, b.s, b.factor, b.offset) == (1, 0, 0, 0, 1.0, 273.15)
    units = {v.name: v.unit for v in md.modelVariables}
    assert {units[n] for n in ("T", "T_peak", "t_amb", "T_start", "T_opt", "cool.T_set")} == {
        "degC"
    }


def test_simulate_with_default_settings(thermal_fmu, defaults):
    """The default experiment (08:00-18:00), no sun, 25 degC air: the culture starts at
    ambient and loses heat to the colder sky, monotonically, never using cooling."""
    res = simulate_fmu(str(thermal_fmu), output=OUTPUTS)
    assert res["time"][0] == 28800.0 and res["time"][-1] == pytest.approx(64800.0)
    for n in OUTPUTS:
        assert np.isfinite(res[n]).all(), n
    T = res["T"]
    assert T[0] == defaults["t_amb"] == 25.0
    assert (np.diff(T) < 0).all() and T[-1] < 24.0
    assert (res["T_peak"] == 25.0).all()
    assert (res["Q_sun"] == 0).all() and (res["E_cool"] == 0).all()
    assert (res["t_above_T_max"] == 0).all()
    want = [f_t(x, defaults["T_min"], defaults["T_opt"], defaults["T_max"]) for x in T]
    np.testing.assert_allclose(res["f_T"], want, rtol=1e-14)


@pytest.mark.parametrize("cool", [False, True])
def test_steady_state_is_the_root_of_the_heat_balance(thermal_fmu, defaults, cool):
    """Held inputs for about 37 time constants: the state is the root of the balance
    (RK4 maps a root onto itself), found here independently by Brent's method."""
    i_eff, t_amb, wind = 800.0, 30.0, 2.0
    p = {**defaults, "cool.enabled": cool}
    root = brentq(
        lambda T: net_heat(p, T, i_eff, t_amb, wind),
        t_amb - 50,
        t_amb + 100,
        xtol=1e-13,
        rtol=1e-15,
    )
    res = simulate_fmu(
        str(thermal_fmu),
        start_time=0.0,
        stop_time=150_000.0,
        output_interval=600.0,
        output=OUTPUTS,
        start_values={"cool.enabled": cool, "I_eff": i_eff, "t_amb": t_amb, "wind_speed": wind},
    )
    T = res["T"][-1]
    assert abs(T - root) < 1e-6, (T, root)
    if cool:
        assert p["cool.T_set"] < root and res["Q_cool"][-1] > 0
        assert res["P_cool"][-1] == pytest.approx(res["Q_cool"][-1] / p["cool.COP"], rel=1e-15)
    else:
        assert root > p["T_max"] and res["t_above_T_max"][-1] > 0
    last = {n: res[n][-1] for n in OUTPUTS}
    balance = last["Q_sun"] - last["Q_conv"] - last["Q_rad"] - last["Q_cool"]
    assert abs(balance) < 1e-6 * last["Q_sun"], last


@pytest.mark.parametrize("cardinal", [(5.0, 30.0, 42.0), (10.0, 35.0, 45.0), (0.0, 21.0, 40.0)])
def test_f_t_is_one_at_t_opt(thermal_fmu, cardinal):
    t_min, t_opt, t_max = cardinal
    res = simulate_fmu(
        str(thermal_fmu),
        start_time=0.0,
        stop_time=1.0,
        output=["T", "f_T"],
        start_values={
            "T_min": t_min,
            "T_opt": t_opt,
            "T_max": t_max,
            "start_at_ambient": False,
            "T_start": t_opt,
        },
    )
    assert res["T"][0] == t_opt
    assert res["f_T"][0] == pytest.approx(1.0, abs=1e-15)


def test_simulate_with_inputs_from_a_table(thermal_fmu, defaults):
    """Piecewise-constant inputs changing every hour (FMPy applies the value after each
    step of the table): the trajectory equals an independent high-accuracy integration
    of the balance, to 1e-6 K."""
    hours = [
        (0.0, 25.0, 1.0),
        (600.0, 28.0, 0.5),
        (850.0, 31.0, 3.0),
        (300.0, 33.0, 6.0),
        (0.0, 27.0, 2.0),
        (0.0, 20.0, 0.0),
    ]
    start = 28800.0
    rows = []
    for k, u in enumerate(hours):
        rows += [(start + 3600.0 * k, *u), (start + 3600.0 * (k + 1), *u)]
    table = np.array(
        rows, dtype=[("time", float), ("I_eff", float), ("t_amb", float), ("wind_speed", float)]
    )
    stop = start + 3600.0 * len(hours)
    res = simulate_fmu(
        str(thermal_fmu),
        start_time=start,
        stop_time=stop,
        output_interval=60.0,
        input=table,
        output=["T", "Q_sun", "T_peak", "t_above_T_max"],
        start_values={"start_at_ambient": False, "T_start": 22.0},
    )
    p = defaults
    T, t = 22.0, res["time"]
    for k, u in enumerate(hours):
        sol = solve_ivp(
            lambda _, y, u=u: [net_heat(p, y[0], *u) / p["C"]],
            (0.0, 3600.0),
            [T],
            method="DOP853",
            rtol=1e-12,
            atol=1e-12,
        )
        T = sol.y[0, -1]
        (i,) = np.flatnonzero(np.isclose(t, start + 3600.0 * (k + 1)))[-1:]
        assert abs(res["T"][i] - T) < 1e-6, (k, res["T"][i], T)
    # The input table reached the FMU: the sunny hours warmed the culture.
    assert res["T_peak"][-1] == pytest.approx(res["T"].max()) and res["T"].max() > 35.0
    assert res["Q_sun"].max() == pytest.approx(p["absorptance"] * p["area"] * 850.0)


# ------------------------------------------------------------------ coupled with the plant


class Slave:
    """An extracted FMU, instantiated, with value references by name."""

    def __init__(self, path: Path, name: str):
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate()

    def init(self, start: float, stop: float, reals=None, bools=None, inputs=None):
        self.fmu.setupExperiment(startTime=start, stopTime=stop)
        self.set(reals or {})
        for n, b in (bools or {}).items():
            self.fmu.setBoolean([self.vr[n]], [b])
        self.fmu.enterInitializationMode()
        self.set(inputs or {})
        self.fmu.exitInitializationMode()

    def get(self, *names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def set(self, values: dict):
        if values:
            self.fmu.setReal([self.vr[n] for n in values], list(values.values()))

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def design_day(plant_fmu, controller_fmu, thermal: dict | None):
    """The dual-mode design day with 1 s Gauss-Seidel steps, as experiments/engine/master.py
    runs it, optionally with BpvThermal (parameters `thermal`, air at 30 degC) feeding
    the plant's bio_scale. Returns per communication point: E_bio, E_net, beta, f_T."""
    start, stop, dt = 28800.0, 64800.0, 1.0
    coupled = ("I_av", "beta", "sun_zenith")
    plant = Slave(plant_fmu, "plant")
    ctrl = Slave(controller_fmu, "controller")
    therm = Slave(THERMAL_FMU, "thermal") if thermal is not None else None
    try:
        plant.init(start, stop)
        beta_min, beta_max = plant.get("linkage.beta_min", "linkage.beta_max")
        ctrl.init(
            start,
            stop,
            reals={"beta_min": beta_min, "beta_max": beta_max},
            inputs=dict(zip(coupled, plant.get(*coupled), strict=False)),
        )
        if therm is not None:
            therm.init(
                start,
                stop,
                reals={k: v for k, v in thermal.items() if not isinstance(v, bool)},
                bools={k: v for k, v in thermal.items() if isinstance(v, bool)},
                inputs={"I_eff": plant.get("I_eff")[0], "t_amb": 30.0, "wind_speed": 1.0},
            )
        n = int(round((stop - start) / dt))
        out = np.empty((n + 1, 4))
        for i in range(n + 1):
            t = start + i * dt
            e_bio, e_net, beta, i_eff = plant.get("E_bio", "E_net", "beta", "I_eff")
            f = 1.0
            if therm is not None:
                therm.set({"I_eff": i_eff})
                (f,) = therm.get("f_T")
                plant.set({"bio_scale": f})
            out[i] = (e_bio, e_net, beta, f)
            if i == n:
                break
            ctrl.set(dict(zip(coupled, plant.get(*coupled), strict=False)))
            ctrl.fmu.doStep(t, dt)
            plant.set({"u_cmd": ctrl.get("u_cmd")[0]})
            if therm is not None:
                therm.fmu.doStep(t, dt)
            plant.fmu.doStep(t, dt)
        return out
    finally:
        for s in (therm, ctrl, plant):
            if s is not None:
                s.close()


@pytest.fixture(scope="module")
def uncoupled_day(plant_fmu, controller_fmu):
    return design_day(plant_fmu, controller_fmu, None)


def test_coupling_with_f_t_one_leaves_the_plant_bit_identical(
    plant_fmu, controller_fmu, thermal_fmu, uncoupled_day
):
    """The culture held at T_opt (air at T_opt, no sky exchange, a vanishing absorptance
    and a huge heat capacity: every substep's increment is below T's round-off), so
    f_T = 1 exactly: coupling the thermal FMU changes no bit of the plant."""
    held = {
        "start_at_ambient": False,
        "T_start": 30.0,
        "T_opt": 30.0,
        "C": 1e12,
        "absorptance": 1e-12,
        "F_sky": 0.0,
    }
    day = design_day(plant_fmu, controller_fmu, held)
    assert (day[:, 3] == 1.0).all()
    assert day[-1, 1] == uncoupled_day[-1, 1] and day[-1, 1] > 0
    assert np.array_equal(day[:, :3], uncoupled_day[:, :3])


def test_coupling_scales_the_biological_energy_by_f_t(
    plant_fmu, controller_fmu, thermal_fmu, uncoupled_day
):
    """A culture starting cool (20 degC) warms in the sun: f_T varies, the tilt (which does
    not depend on bio_scale) is unchanged, and each step's biological energy is the
    uncoupled one times the f_T held over that step."""
    day = design_day(plant_fmu, controller_fmu, {"start_at_ambient": False, "T_start": 20.0})
    f = day[:-1, 3]
    assert f.min() < 0.7 and f.max() > 0.95
    assert np.array_equal(day[:, 2], uncoupled_day[:, 2])
    want = np.cumsum(f * np.diff(uncoupled_day[:, 0]))
    np.testing.assert_allclose(day[1:, 0], want, rtol=1e-9)
    drive_and_standby = uncoupled_day[-1, 0] - uncoupled_day[-1, 1]
    assert day[-1, 1] == pytest.approx(day[-1, 0] - drive_and_standby, rel=1e-12)
