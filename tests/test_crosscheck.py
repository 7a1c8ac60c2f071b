"""Cross-check style test of BpvPlant against a stored reference result.

`tests/reference/BpvPlant/` holds, in the FMI cross-check layout, an input file
(`BpvPlant_in.csv`: time, u_cmd, dni_in, tau_ext, bio_scale; zero-order hold written
as double rows), the reference outputs (`BpvPlant_ref.csv`) and the options
(`BpvPlant_ref.opt`).  They were generated once by `python -m experiments.reference.make_reference`
from the independent Python reference model - not from the FMU - for 11:30-12:30 of
the design day in dual-mode (switch to Mode II, slew, linkage limit, stick-slip).
"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.util import read_csv, read_ref_opt_file

from experiments.common import REPO
from experiments.engine import interface
from experiments.reference import make_reference, model as reference

REF_DIR = REPO / "tests" / "reference" / "BpvPlant"
RTOL = 1e-3
#: Absolute floors per signal, added to RTOL * |ref|.  RTOL is the paper-level accuracy
#: the two implementations of one model must reach; a floor keeps a near-zero value from
#: being compared at round-off level.  Each is far below what would change a result:
#: angles 1e-3 deg (100x below the 0.1 deg sun-position requirement), rates 1e-3 deg/s
#: (0.07 % of the slew rate), 0.01 mm of a 280 mm stroke, 0.5 W/m2 of ~1000 W/m2,
#: 1e-4 on dimensionless factors, 1e-3 W on powers of up to ~60 W, 1 J on energies of
#: up to ~200 kJ, 1 J/m2 on the exposure dose (of up to ~200 kJ/m2), and 0.2 s (two
#: 0.1 s substeps) on the exposure and moving-time counters, which add whole substeps
#: when a threshold test at a substep start flips.
ATOL = {
    "beta": 1e-3,
    "omega": 1e-3,
    "s_actuator": 1e-2,
    "sun_zenith": 1e-3,
    "sun_azimuth": 1e-3,
    "sun_altitude": 1e-3,
    "dni": 0.5,
    "xi": 1e-4,
    "I_av": 0.5,
    "I_eff": 0.5,
    "f_bio": 1e-4,
    "P_bio": 1e-3,
    "P_drive": 1e-3,
    "P_standby": 1e-3,
    "P_net": 1e-3,
    "E_bio": 1.0,
    "E_drive": 1.0,
    "E_standby": 1.0,
    "E_net": 1.0,
    "t_over": 0.2,
    "t_moving": 0.2,
    "t_over_band": 0.2,
    "H_over": 1.0,
}


@pytest.fixture(scope="module")
def ref():
    return read_csv(REF_DIR / "BpvPlant_ref.csv")


@pytest.fixture(scope="module")
def opts():
    return read_ref_opt_file(REF_DIR / "BpvPlant_ref.opt")


def signals(ref) -> list[str]:
    """The signals the reference file holds (every column but time)."""
    return [n for n in ref.dtype.names if n != "time"]


def assert_within_band(result, ref):
    """Every signal within RTOL*|ref| + ATOL[signal] at every reference time."""
    np.testing.assert_allclose(result["time"], ref["time"], rtol=0, atol=1e-6)
    failures = []
    for name in signals(ref):
        got, want = np.asarray(result[name], float), np.asarray(ref[name], float)
        err = np.abs(got - want)
        band = RTOL * np.abs(want) + ATOL[name]
        if (err > band).any():
            k = int(np.argmax(err / band))
            failures.append(
                f"{name}: worst at t = {ref['time'][k]:g}: got {got[k]:.9g}, "
                f"ref {want[k]:.9g}, band {band[k]:.3g}"
            )
    assert not failures, "\n".join(failures)


def test_reference_files_complete(ref, opts, plant_fmu):
    # Every signal the reference model records, each with its band, each a plant output.
    assert set(signals(ref)) == set(reference.PLANT_RECORD) == set(ATOL)
    assert set(signals(ref)) <= set(interface.outputs("plant", "Real"))
    assert ref["time"][0] == opts["StartTime"] and ref["time"][-1] == opts["StopTime"]
    inputs = read_csv(REF_DIR / "BpvPlant_in.csv")
    # u_cmd and the other inputs as the reference model held them, each a plant input.
    assert set(inputs.dtype.names) == {"time", "u_cmd", *make_reference.INPUT_DEFAULTS}
    assert set(inputs.dtype.names) - {"time"} <= set(interface.inputs("plant"))
    # The window must exercise the interesting behaviour, or the test proves little:
    # the slew to the lower linkage limit (the controller's default clamp).
    beta_min = interface.default("controller", "beta_min")
    assert ref["beta"].min() <= beta_min + 0.05 and np.ptp(ref["beta"]) > 50
    assert ref["t_moving"][-1] > 10 and ref["E_drive"][-1] > 0


def test_reference_files_are_current(ref):
    """The stored files still equal what the reference model gives (not stale)."""
    res = reference.simulate(
        "dual",
        start=make_reference.START,
        stop=make_reference.STOP,
        comm_step=make_reference.STEP,
        record=True,
    )
    assert_within_band(res.traj, ref)


def test_plant_fmu_against_reference(plant_fmu, ref, opts):
    inputs = read_csv(REF_DIR / "BpvPlant_in.csv")
    result = simulate_fmu(
        str(plant_fmu),
        start_time=opts["StartTime"],
        stop_time=opts["StopTime"],
        output_interval=opts["StepSize"],
        input=inputs,
        output=signals(ref),
    )
    assert_within_band(result, ref)
