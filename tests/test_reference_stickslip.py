"""The reference model's event-located stick-slip rule (MODEL.md section 6, mech.stiction
= 2), its exposure dose and banded exposure (section 7) and the day wrap (section 1).

Like test_reference_physics.py these need no FMU.
"""

from __future__ import annotations

import math
import random

import pytest

from experiments.reference import model as R

#: A linear slip branch: tau_s = tau_c makes the friction on branch d equal d*tau_c + b*omega.
LINEAR = {"mech.tau_s": 40.0, "mech.tau_c": 40.0, "mech.start_aligned": False}


def rk4_factor(z: float) -> float:
    """RK4's amplification factor R(z) for y' = lambda*y, z = lambda*h."""
    return 1.0 + z + z * z / 2.0 + z**3 / 6.0 + z**4 / 24.0


def plant_at(params: dict, beta: float, omega: float) -> R.Plant:
    p = R.Plant({"mech.start_aligned": False, **params})
    p.beta, p.omega = beta, omega
    return p


def test_day_number_wraps_every_365_days():
    assert R.day_and_clock(0.0, 1) == (1, 0.0)
    assert R.day_and_clock(364 * 86400.0 + 43200.0, 1) == (365, 43200.0)
    assert R.day_and_clock(365 * 86400.0 + 100.0, 1) == (1, 100.0)
    # Day 172 plus 194 days is day 366 = day 1 of the repeated year; two years on, 172 again.
    assert R.day_and_clock(194 * 86400.0, 172) == (1, 0.0)
    assert R.day_and_clock(2 * 365 * 86400.0 + 5.0, 172) == (172, 5.0)
    assert R.day_and_clock(-1.0, 1) == (365, 86399.0)
    # The sun repeats with the year.
    year = 365 * 86400.0
    p = R.Plant({})
    assert p.sun(43200.0 + 3 * year) == p.sun(43200.0)


def test_stiction_parameter_is_checked():
    assert R.Plant({}).stiction == R.EVENT_LOCATED
    assert R.Plant({"mech.stiction": 1}).stiction == R.CAPTURE
    with pytest.raises(ValueError, match=r"mech\.stiction = 3"):
        R.Plant({"mech.stiction": 3})


def test_branch_friction():
    p = R.Plant({})
    assert R.stribeck_g(0.0) == 1.0
    for eps in (1e-6, 1e-8):  # slope -1 from both sides
        assert (R.stribeck_g(eps) - 1.0) / eps == pytest.approx(-1.0, abs=2 * eps)
        assert (1.0 - R.stribeck_g(-eps)) / eps == pytest.approx(-1.0, abs=2 * eps)
    assert R.stribeck_g(-40.0) <= 2.0
    for d in (1.0, -1.0):
        assert p.branch_friction(d, 0.0) == d * 65.0
        for w in (1e-12, 0.01, 0.1, 0.57, 1.4, 50.0):
            assert p.branch_friction(d, d * w) == p.friction(d * w)


def test_stop_is_located_where_the_rk4_step_crosses_zero():
    """Linear branch (tau_s = tau_c = 40), u = 0.3 below break-away (K_v u = 30), slip
    from omega0 = 0.5: omega' = -lam (omega - A), lam = (K_v + b) (180/pi) / J,
    A = (K_v u - tau_c)/(K_v + b) < 0, so omega = A + (omega0 - A) exp(-lam t) stops at
    t* = ln((omega0 - A)/(-A))/lam. RK4 maps omega - A by R(-lam tau) per step of length
    tau, so the stopping step, from omega_s, crosses 0 where R(-lam tau) = -A/(omega_s - A).
    """
    p = plant_at({**LINEAR, "mech.J": 7700.0}, 3.0, 0.5)
    lam = 105.0 * R.RAD / 7700.0
    a = (100.0 * 0.3 - 40.0) / 105.0
    t_exact = math.log((0.5 - a) / -a) / lam
    h = p.h
    n = 0
    while True:
        omega_s = p.omega
        p.step(p.t, h, 0.3)
        if p.omega == 0.0:
            break
        n += 1
    tau = p.t_moving - n * h
    assert 0.0 < tau < h
    # The step's own crossing by Newton from the left.
    q = -a / (omega_s - a)
    x = 0.0
    for _ in range(50):
        x -= (rk4_factor(-x) - q) / -(1.0 - x + x * x / 2.0 - x**3 / 6.0)
    assert -1e-12 <= tau - x / lam <= 1e-9 + 1e-12
    # Closed form: |exp(-z) - R(-z)| <= z^5/120, so |omega_rk4 - omega| <= delta at the
    # RK4 stop, where |omega'| >= lam (-A - delta).
    delta = (0.5 - a) * (n + 1) * (lam * h) ** 5 / 120.0
    bound = delta / (lam * (-a - delta)) + 1e-9
    assert bound < 1e-5
    assert abs(p.t_moving - t_exact) <= bound
    # Stuck afterwards.
    beta = p.beta
    p.step(p.t, 1.0, 0.3)
    assert (p.beta, p.omega) == (beta, 0.0)


@pytest.mark.parametrize(
    "u, tau_ext, d",
    [
        (0.5, 20.0, 1),
        (0.5, -120.0, -1),
        (-0.5, -20.0, -1),
        (-0.5, 120.0, 1),
        (0.0, 70.0, 1),
        (0.5, 10.0, 0),
        (-0.5, -15.0, 0),
    ],
)
def test_break_away_follows_the_torque_at_rest(u, tau_ext, d):
    p = plant_at({}, 10.0, 0.0)
    p.step(p.t, p.h, u, tau_ext)
    assert R.sgn(p.omega) == d and R.sgn(p.beta - 10.0) == d
    substep = (p.start + p.h) - p.start  # the grid's substep length
    assert p.t_moving == (substep if d else 0.0)
    assert (p.E_drive > 0.0) == (u * d > 0.0)


def test_rest_rule_on_a_limit():
    p = plant_at({}, 0.0, 0.0)
    hi = p.beta_max
    # Drive inwards, tau_ext = 130 outwards: tau_a = 100 > tau_s pushes out, stays stuck.
    p.beta = hi
    p.step(p.t, 1.0, -0.3, 130.0)
    assert (p.beta, p.omega, p.t_moving, p.E_drive) == (hi, 0.0, 0.0, 0.0)
    # Command pushing out: drive blocked, tau_a = tau_ext; -100 breaks away inwards.
    p.step(p.t, 1.0, 1.4, 0.0)
    assert (p.beta, p.t_moving) == (hi, 0.0)
    p.step(p.t, p.h, 1.4, -100.0)
    assert p.omega < 0.0 and p.beta < hi and p.E_drive == 0.0


def test_a_fifth_piece_waits_for_the_next_substep():
    """Stiff axis (J = 50): lam h ~ 12 is beyond RK4's stability bound, and each break-away
    step from rest turns back at lam tau = 2.785..., after ~0.023 s: the substep would need
    five pieces; the fourth runs to its end, where omega is set to 0."""
    p = plant_at({**LINEAR, "mech.J": 50.0}, 0.0, 0.0)
    p.u_cmd = 1.0
    for k in range(3):
        t0 = p.t
        assert p._substep_event_located(t0, p.h) == R.MAX_PIECES
        assert p.omega == 0.0 and p.beta > 0.0
        assert p.t_moving == pytest.approx((k + 1) * p.h, abs=1e-12)
        p.t = t0 + p.h


def test_hard_stop_holds_and_pieces_add_up():
    """Random inputs near the limits, nominal and stiff axes: the tilt never leaves the
    limits, never rests on one while moving out, and moving time never exceeds the run."""
    rng = random.Random(5)
    for params in ({}, {"mech.J": 50.0}):
        p = plant_at(params, 55.0, 0.0)
        for k in range(3000):
            t_moving = p.t_moving
            u = rng.uniform(-1.6, 1.6)
            tau_ext = rng.uniform(-150.0, 150.0) if k % 3 == 0 else 0.0
            h = p.h if k % 5 else p.h * rng.random()
            p.step(p.t, h, u, tau_ext)
            assert p.beta_min <= p.beta <= p.beta_max
            assert not (p.beta == p.beta_max and p.omega > 0.0)
            assert not (p.beta == p.beta_min and p.omega < 0.0)
            assert -1e-12 <= p.t_moving - t_moving <= h + 1e-9
            if k % 400 == 0:
                p.beta, p.omega = (p.beta_max if k % 800 == 0 else p.beta_min), 0.0


def test_rules_agree_while_slipping_one_way():
    """From omega = 0.3 toward the steady rate every stage has omega > 0, where F_d = F:
    both rules integrate the same numbers."""
    a = plant_at({"mech.stiction": 1}, -40.0, 0.3)
    b = plant_at({"mech.stiction": 2}, -40.0, 0.3)
    for _ in range(30):
        a.step(a.t, 1.0, 1.0)
        b.step(b.t, 1.0, 1.0)
    assert (a.beta, a.omega, a.E_bio, a.E_drive, a.H_over, a.t_moving) == (
        b.beta,
        b.omega,
        b.E_bio,
        b.E_drive,
        b.H_over,
        b.t_moving,
    )


@pytest.mark.parametrize("stiction", [1, 2])
def test_dose_and_banded_exposure(stiction):
    """H_over is the integral of max(0, I_eff - I_sat) (checked against a fine trapezoid
    rule on the fixed mount around noon), t_over_band counts I_eff > I_sat + band."""
    p = R.Plant({"mount.type": 2, "mech.stiction": stiction}, start=43200.0)
    for _ in range(60):
        p.step(p.t, 1.0, 0.0)
    n = 60000
    ts = [43200.0 + 60.0 * i / n for i in range(n + 1)]
    f = [max(0.0, p.irradiance(t, p.beta)[6] - p.i_sat) for t in ts]
    trapezoid = 60.0 / n * (sum(f) - 0.5 * (f[0] + f[-1]))
    assert f[0] > 0.0
    assert p.H_over == pytest.approx(trapezoid, rel=1e-8)
    assert p.outputs()["H_over"] == p.H_over
    assert p.t_over == pytest.approx(60.0)
    assert p.outputs()["t_over_band"] == p.t_over_band
    # A band above the day's peak excess: nothing counts; a zero band: same as t_over.
    peak = max(f)
    q = R.Plant({"mount.type": 2, "bio.exposure_band": peak + 1.0}, start=43200.0)
    z = R.Plant({"mount.type": 2, "bio.exposure_band": 0.0}, start=43200.0)
    for pl in (q, z):
        pl.step(pl.t, 60.0, 0.0)
    assert q.t_over_band == 0.0 and z.t_over_band == z.t_over == pytest.approx(60.0)


def test_design_day_exposure_figures(reference_day):
    """Section 7's figures on the design day: the dose and the banded exposure are
    reported, ordered as they must be (the band is a subset, the dual mode's dose is a
    small fraction of tracking's), and carried by the result's summary."""
    for r in reference_day.values():
        assert 0.0 <= r.t_over_band <= r.t_over
        assert r.H_over > 0.0
        assert r.summary()["H_over_kJm2"] == r.H_over / 1e3
    assert reference_day["dual"].H_over < 0.05 * reference_day["B"].H_over
    assert reference_day["dual"].t_moving > 0.0
