"""The independent Python reference model against the FMUs on the nominal design day.

Conditioning matters here.  The dual-mode closed loop regulates I_eff to exactly
I_sat through a stick-slip axis, and under end-of-substep capture (mech.stiction = 1)
which of two valid regimes it takes in Mode II (stick-slip bursts, or continuous
sliding just behind beta_ref) depends on round-off at the breakaway threshold:
perturbing K_v by 1e-12 relative in the reference model with that rule moves
the dual-mode exposure above I_sat from 3.00 h to 3.64 h and t_moving from 1430 s to
7357 s, while E_net changes by 3e-5 and the Mode II window not at all.  So E_net,
switches, the Mode II duration and the well-conditioned exposures (A, B: I_eff crosses
I_sat transversally) are compared tightly; the dual-mode exposure and t_moving are not
(test_design_day checks the exposure against the paper's band).
"""

from __future__ import annotations

import numpy as np
import pytest

CONFIGS = ("A", "B", "dual")
#: Two implementations of the same equations: E_net to 0.1 % (MODEL.md's "within about
#: 1 %" is for independent implementations against the paper; here the text is the same).
E_REL = 1e-3
#: Stick band: the axis breaks away when |K_v u| > tau_s, i.e. |e| > 65/(100*1.25) =
#: 0.52 deg, so two valid trajectories of the dual-mode loop may each sit up to one
#: band from beta_ref on opposite sides.
BETA_TOL = 2 * 0.52


@pytest.mark.parametrize("config", CONFIGS)
def test_net_energy_agrees(fmu_day, reference_day, config):
    f, r = fmu_day[config], reference_day[config]
    assert f.E_net == pytest.approx(r.E_net, rel=E_REL)
    assert f.E_bio == pytest.approx(r.E_bio, rel=E_REL)
    assert f.E_standby == pytest.approx(r.E_standby, rel=1e-9)


@pytest.mark.parametrize("config", CONFIGS)
def test_switches_agree(fmu_day, reference_day, config):
    assert fmu_day[config].switches == reference_day[config].switches


def test_mode2_window_agrees(fmu_day, reference_day):
    assert fmu_day["dual"].mode2_time == pytest.approx(reference_day["dual"].mode2_time, abs=5.0)


@pytest.mark.parametrize("config", ["A", "B"])
def test_exposure_agrees(fmu_day, reference_day, config):
    """Exposure above I_sat where it is well conditioned: within one minute of 4-5 h."""
    assert fmu_day[config].t_over == pytest.approx(reference_day[config].t_over, abs=60.0)


def test_fixed_mount_is_exact(fmu_day, reference_day):
    """No dynamics at all: the two must agree to integration round-off."""
    assert fmu_day["A"].E_net == pytest.approx(reference_day["A"].E_net, rel=1e-9)
    assert fmu_day["A"].t_over == pytest.approx(reference_day["A"].t_over, abs=0.2)


def test_trajectories_agree(fmu_day, reference_day):
    """Sun, irradiance and tilt follow the same course over the day (1 s points)."""
    f, r = fmu_day["dual"].traj, reference_day["dual"].traj
    np.testing.assert_array_equal(f["time"], r["time"])
    np.testing.assert_allclose(f["sun_zenith"], r["sun_zenith"], atol=1e-6)
    np.testing.assert_allclose(f["xi"] * f["dni"], r["xi"] * r["dni"], rtol=1e-9, atol=1e-6)
    assert np.abs(f["beta"] - r["beta"]).max() < BETA_TOL
    # The mode follows the filtered sensor, not the tilt: identical sample by sample.
    np.testing.assert_array_equal(f["mode"], r["mode"])
    assert fmu_day["dual"].I_eff_peak == pytest.approx(reference_day["dual"].I_eff_peak, abs=1.0)
