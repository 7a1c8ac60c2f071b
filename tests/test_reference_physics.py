"""The Python reference model on its own: building blocks and MODEL.md section 10.

These tests need no FMU; they keep the cross-check reference honest.
"""

from __future__ import annotations

import math

import pytest

from experiments.common import PAPER, gain_pct
from experiments.reference import model as R


@pytest.mark.parametrize("length, expected", [(300.0, 55.636), (250.0, 68.1), (200.0, 70.0)])
def test_linkage_limits(length, expected):
    lo, hi = R.linkage_limits({**R.PLANT_DEFAULTS, "linkage.L": length})
    assert hi == pytest.approx(expected, abs=0.05 if length == 250 else 1e-3)
    assert lo == pytest.approx(-hi)


def test_linkage_inverse():
    for beta in (-50.0, -3.0, 0.0, 12.5, 55.0):
        s = R.linkage_displacement(beta, 300.0, 0.0, 0.0)
        assert R.linkage_tilt(s, 300.0, 0.0, 0.0) == pytest.approx(beta, abs=1e-12)


def test_steele_peak_and_shape():
    assert R.steele(450.0, 450.0) == pytest.approx(1.0)
    assert R.steele(300.0, 450.0) < 1 and R.steele(900.0, 450.0) < 1
    assert R.steele(0.0, 450.0) == 0.0


def test_canyon_factor():
    assert R.canyon_factor(90.0, 50.0, 69.0) == pytest.approx(1.0)
    assert R.canyon_factor(-1.0, 50.0, 69.0) == 0.0
    assert R.canyon_factor(20.0, 50.0, 69.0) == 0.0  # deep in the canyon shadow
    assert R.canyon_factor(45.0, 50.0, 69.0) == pytest.approx(1 - 50 / 69)


def test_dni_is_i_peak_at_solar_noon():
    p = R.Plant({})
    n = 172
    theta_noon = abs(23.5 - R.declination(n))
    assert p.dni(43200.0, theta_noon) == pytest.approx(1000.0, rel=1e-12)


def test_friction_signs():
    p = R.Plant({})
    assert p.friction(0.0) == 0.0
    assert p.friction(1e-9) == pytest.approx(65.0, rel=1e-6)  # static at breakaway
    assert p.friction(-1.0) == -(40.0 + 25.0 * math.exp(-10.0) + 5.0)


def test_stuck_axis_does_not_move():
    p = R.Plant({"mech.start_aligned": False, "mech.beta_start": 10.0})
    p.step(p.t, 5.0, u_cmd=0.6)  # K_v*u = 60 N.m < tau_s = 65 N.m
    assert p.beta == 10.0 and p.omega == 0.0 and p.t_moving == 0.0 and p.E_drive == 0.0
    p.step(p.t, 5.0, u_cmd=0.7)  # 70 N.m breaks away
    assert p.beta > 10.0 and p.t_moving > 0 and p.E_drive > 0


def test_hard_stop_holds_the_limit():
    p = R.Plant({"mech.start_aligned": False, "mech.beta_start": 54.0})
    p.step(p.t, 10.0, u_cmd=1.4)
    assert p.beta == pytest.approx(p.beta_max) and p.omega == 0.0
    e_drive = p.E_drive
    p.step(p.t, 10.0, u_cmd=1.4)  # pushing further out: no torque, no energy
    assert p.beta == p.beta_max and p.E_drive == e_drive


def test_plant_step_invariance():
    """0.1 s and 1 s steps with the same held input give the same state (round-off)."""
    a, b = R.Plant({}), R.Plant({})
    for k in range(60):
        u = 1.0 if k < 30 else -0.8
        a.step(a.t, 1.0, u)
        for _ in range(10):
            b.step(b.t, 0.1, u)
    assert a.beta == pytest.approx(b.beta, rel=1e-9)
    assert a.outputs()["E_net"] == pytest.approx(b.outputs()["E_net"], rel=1e-9)


def test_noise_is_pure_function_of_period():
    p = {**R.PLANT_DEFAULTS, "sensor.noise_sigma": 50.0}
    assert R.noise_value(p, 43200.0) == R.noise_value(p, 43200.7)
    assert R.noise_value(p, 43200.0) != R.noise_value(p, 43201.0)
    assert R.noise_value(p, 43199.0) == 0.0 and R.noise_value(p, 45000.0) == 0.0


# --------------------------------------------------------------------------- section 10


@pytest.mark.parametrize(
    "key, config, attr, scale",
    [
        ("E_net_A", "A", "E_net", 1e-3),
        ("t_over_A", "A", "t_over", 1 / 3600),
        ("E_net_dual", "dual", "E_net", 1e-3),
        ("t_over_B", "B", "t_over", 1 / 3600),
        ("t_over_dual", "dual", "t_over", 1 / 3600),
        ("mode2", "dual", "mode2_time", 1 / 3600),
        ("I_eff_peak", "dual", "I_eff_peak", 1.0),
        ("E_standby", "dual", "E_standby", 1e-3),
        ("switches", "dual", "switches", 1),
    ],
)
def test_reference_reproduces_paper(reference_day, key, config, attr, scale):
    value = getattr(reference_day[config], attr) * scale
    target, tol, _ = PAPER[key]
    assert abs(value - target) <= tol, f"{key}: {value:.4g} vs {target} ± {tol}"


def test_reference_gains(reference_day):
    e = {c: r.E_net for c, r in reference_day.items()}
    for key, base in (("gain_vs_A", "A"), ("gain_vs_B", "B")):
        target, tol, _ = PAPER[key]
        assert abs(gain_pct(e["dual"], e[base]) - target) <= tol, key
