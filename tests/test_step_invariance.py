"""Results must not depend on how the master slices time (MODEL.md sections 6 and 8)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from experiments.engine import interface
from experiments.engine.master import Options, instance, run

#: Relative tolerance: the plant substeps on the same grid start + k*0.1 s whatever the
#: communication step, so only floating-point round-off may differ.
RTOL = 1e-9


def assert_same(a: np.ndarray, b: np.ndarray, name: str) -> None:
    """Equal to RTOL relative; for signals that pass through zero (omega, P_drive, u_cmd)
    the absolute floor is RTOL times the signal's largest magnitude over the run."""
    scale = max(np.abs(a).max(), np.abs(b).max(), 1e-300)
    np.testing.assert_allclose(a, b, rtol=RTOL, atol=RTOL * scale, err_msg=name)


#: Plant totals read at the end of a run, each of which must not depend on the slicing.
TOTALS = ("E_bio", "E_drive", "E_standby", "E_net", "t_over", "t_over_band", "H_over", "t_moving")


@pytest.mark.parametrize("config, rule", [("dual", None), ("B", None), ("dual", "capture")])
def test_plant_at_0_1_s_equals_plant_at_1_s(fmu_files, fmu_day, config, rule):
    """The default rule against the session's design day; the first version's rule
    (mech.stiction = capture) as well, both step sizes run here."""
    overrides = (
        None
        if rule is None
        else {"plant": {"mech.stiction": interface.choice("plant", "mech.stiction", rule)}}
    )
    fine = run(fmu_files, config, overrides, Options(plant_substeps=10, record=True))
    coarse = (
        fmu_day[config] if rule is None else run(fmu_files, config, overrides, Options(record=True))
    )
    for attr in TOTALS:
        assert getattr(fine, attr) == pytest.approx(getattr(coarse, attr), rel=RTOL, abs=1e-12), (
            attr
        )
    assert coarse.H_over > 0 and coarse.t_over_band > 0 and coarse.t_moving > 0
    assert fine.switches == coarse.switches
    assert fine.traj.keys() == coarse.traj.keys()
    # Every Real output is recorded, the exposure figures of MODEL.md section 7 included.
    assert set(interface.outputs("plant", "Real")) | {"H_over", "t_over_band"} <= fine.traj.keys()
    np.testing.assert_array_equal(fine.traj["time"], coarse.traj["time"])
    for name in fine.traj.keys() - {"time"}:
        assert_same(fine.traj[name], coarse.traj[name], name)


def test_fixed_mount_one_step_per_day(fmu_files, fmu_day):
    """Baseline A in a single doStep (what the sweeps do) equals 1 s steps."""
    whole = Options(record=False)
    whole.comm_step = whole.stop - whole.start
    one = run(fmu_files, "A", None, whole)
    ref = fmu_day["A"]
    assert ref.H_over > 0 and ref.t_over_band > 0
    for attr in ("E_bio", "E_net", "t_over", "t_over_band", "H_over"):
        assert getattr(one, attr) == pytest.approx(getattr(ref, attr), rel=RTOL), attr


# --------------------------------------------------------------------------- controller alone

BLOCK = 5.0  # inputs change every 5 s: a multiple of 0.1, 1 and 2.5 s
DURATION = 900.0


def t0() -> float:
    """The controller's DefaultExperiment start, where these runs begin."""
    return interface.experiment("controller")[0]


def controller_inputs(t: float) -> tuple[float, float, float]:
    """(I_av, beta, sun_zenith), constant over 5 s blocks: I_av ramps 300 -> 700 -> 300
    W/m2 (so the filter crosses both hysteresis thresholds), the tilt lags a moving
    zenith (PID, saturation and anti-windup all act)."""
    k = math.floor((t - t0()) / BLOCK + 1e-9)
    phase = k * BLOCK / DURATION
    i_av = 300.0 + 800.0 * min(phase, 1.0 - phase)
    return i_av, 10.0 + 0.02 * k, 30.0 - 0.05 * k


def run_controller(fmu_files, dt: float) -> dict[str, np.ndarray]:
    """The controller alone from t0() for DURATION at communication step dt; outputs
    recorded after every step, indexed by the step's end time."""
    cf = fmu_files.controller
    n = int(round(DURATION / dt))
    names_r, names_i = cf.iface.outputs("Real"), cf.iface.outputs("Integer")
    vr_in = [cf.vr(v) for v in ("I_av", "beta", "sun_zenith")]
    vr_r, vr_i = [cf.vr(v) for v in names_r], [cf.vr(v) for v in names_i]
    out = {k: np.empty(n) for k in ("time", *names_r, *names_i)}
    start = t0()
    opt = Options(start, start + DURATION, comm_step=dt)
    with instance(cf, f"ctrl_dt{dt}", {}, opt) as fmu:
        for i in range(n):
            t = start + i * dt
            fmu.setReal(vr_in, list(controller_inputs(t)))
            fmu.doStep(t, dt)
            out["time"][i] = t + dt
            for k, v in zip(names_r, fmu.getReal(vr_r), strict=False):
                out[k][i] = v
            for k, v in zip(names_i, fmu.getInteger(vr_i), strict=False):
                out[k][i] = v
    return out


@pytest.fixture(scope="module")
def controller_runs(fmu_files):
    return {dt: run_controller(fmu_files, dt) for dt in (0.1, 1.0, 2.5)}


def at_times(run: dict, times: np.ndarray) -> dict:
    idx = np.searchsorted(run["time"], times - 1e-6)
    assert np.allclose(run["time"][idx], times)
    return {k: v[idx] for k, v in run.items()}


def test_controller_samples_do_not_depend_on_communication_step(controller_runs):
    common = t0() + np.arange(BLOCK, DURATION + 1e-9, BLOCK)  # multiples of 5 s
    ref = at_times(controller_runs[1.0], common)
    assert ref["switches"][-1] == 2, "the input pattern should cross both thresholds"
    omega_max = interface.default("controller", "omega_max")
    assert np.abs(ref["u_cmd"]).max() == pytest.approx(omega_max), "saturation should be exercised"
    for dt in (0.1, 2.5):
        got = at_times(controller_runs[dt], common)
        for k in ref:
            np.testing.assert_allclose(
                got[k], ref[k], rtol=1e-12, atol=1e-12, err_msg=f"dt={dt} {k}"
            )


def test_controller_holds_between_samples(controller_runs):
    """With 0.1 s steps the outputs change only in the step that contains a sample."""
    fine = controller_runs[0.1]
    every_second = t0() + np.arange(1.0, DURATION + 1e-9, 1.0)
    one = at_times(controller_runs[1.0], every_second)
    got = at_times(fine, every_second)
    for k in one:
        np.testing.assert_allclose(got[k], one[k], rtol=1e-12, atol=1e-12, err_msg=k)
    u = fine["u_cmd"].reshape(-1, 10)  # ten 0.1 s steps per second
    assert (u == u[:, :1]).all()
