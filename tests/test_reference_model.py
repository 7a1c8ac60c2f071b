"""The independent Python reference model against the FMUs on the nominal design day.

Conditioning matters here.  The dual-mode closed loop regulates I_eff to exactly I_sat
through a stick-slip axis.  Under end-of-substep capture (mech.stiction = 1) which of two
valid regimes it takes in Mode II (stick-slip bursts, or continuous sliding just behind
beta_ref) depends on round-off at the breakaway threshold: a 1e-10 relative change of K_v
moves the dual-mode exposure above I_sat by up to 0.7 h and t_moving by a factor of two,
so under that rule two implementations cannot be compared on those figures at all.  Under
the default event-located rule (mech.stiction = 2) the same perturbations move them by
hundredths of an hour and a few per cent (tests/test_conditioning.py), and that is the
band in which the two implementations must agree here.  E_net, switches, the Mode II
window, the banded exposure and the dose are compared tightly in every configuration.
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


#: The dual-mode figures that stay sensitive to round-off under the event-located rule,
#: with the band a 1e-10 relative change of K_v is allowed to move them by in one
#: implementation (tests/test_conditioning.py): two implementations may differ as much.
DUAL_T_OVER_ABS, DUAL_T_MOVING_REL, DUAL_H_OVER_REL = 0.02 * 3600.0, 0.03, 5e-4


@pytest.mark.parametrize("config", ["A", "B"])
def test_exposure_agrees(fmu_day, reference_day, config):
    """Exposure above I_sat where it is well conditioned: within one minute of 4-5 h."""
    assert fmu_day[config].t_over == pytest.approx(reference_day[config].t_over, abs=60.0)


@pytest.mark.parametrize("config", CONFIGS)
def test_dose_and_banded_exposure_agree(fmu_day, reference_day, config):
    """The exposure figures of MODEL.md section 7 that do not sit on the knife-edge."""
    f, r = fmu_day[config], reference_day[config]
    assert f.H_over > 0 and f.t_over_band > 0
    assert f.H_over == pytest.approx(r.H_over, rel=DUAL_H_OVER_REL if config == "dual" else E_REL)
    assert f.t_over_band == pytest.approx(r.t_over_band, abs=60.0)


def test_dual_mode_knife_edge_figures_agree(fmu_day, reference_day):
    """Under the event-located rule the dual-mode t_over and t_moving are comparable."""
    f, r = fmu_day["dual"], reference_day["dual"]
    assert f.t_over == pytest.approx(r.t_over, abs=DUAL_T_OVER_ABS)
    assert f.t_moving == pytest.approx(r.t_moving, rel=DUAL_T_MOVING_REL)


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
