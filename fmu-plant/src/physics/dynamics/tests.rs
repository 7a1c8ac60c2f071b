//! Tests of `physics::dynamics`: friction, drive power, the two stick-slip rules, hard
//! stops and the energy and dose integrals.

use super::*;

fn mech() -> Mechanics {
    Mechanics {
        j: 770.0,
        k_v: 100.0,
        tau_s: 65.0,
        tau_c: 40.0,
        omega_s: 0.1,
        b: 5.0,
        eta_drive: 0.6,
    }
}

const LIMITS: (f64, f64) = (-55.636, 55.636);

fn input(u: f64, tau_ext: f64) -> SubstepInput {
    SubstepInput {
        u,
        tau_ext,
        beta_min: LIMITS.0,
        beta_max: LIMITS.1,
    }
}

/// Run `n` substeps of 0.1 s with no biology.
fn run(y: &mut Augmented5, n: usize, inp: &SubstepInput) -> (usize, usize) {
    let (mut stuck, mut moving) = (0, 0);
    for _ in 0..n {
        let o = capture_substep(&mech(), y, 0.0, 0.1, inp, |_, _| Rates::default());
        *y = o.y;
        stuck += usize::from(o.stuck);
        moving += usize::from(o.t_moving > 0.0);
    }
    (stuck, moving)
}

#[test]
fn sgn_zero_is_zero() {
    assert_eq!(sgn(0.0), 0.0);
    assert_eq!(sgn(-0.0), 0.0);
    assert_eq!(sgn(1e-300), 1.0);
    assert_eq!(sgn(-2.0), -1.0);
}

#[test]
fn stribeck_values() {
    let m = mech();
    assert_eq!(m.friction(0.0), 0.0);
    // F(0.1) = 40 + 25 · e^−1 + 5 · 0.1 = 40 + 9.196986 + 0.5 = 49.696986.
    assert!((m.friction(0.1) - 49.696_986).abs() < 1e-6);
    assert!((m.friction(-0.1) + 49.696_986).abs() < 1e-6);
    // Just above rest: ≈ τ_s.
    assert!((m.friction(1e-12) - 65.0).abs() < 1e-9);
}

#[test]
fn drive_power_no_regeneration() {
    let m = mech();
    // τ = 100 · (1 − 0.5) = 50 N·m at 0.5 deg/s: 50 · 0.5 · π/180 / 0.6 = 0.72722 W.
    let tau = m.drive_torque(1.0, 0.5);
    assert!((m.drive_power(tau, 0.5) - 0.727_220_5).abs() < 1e-6);
    // Braking (τ · ω < 0): no power back.
    assert_eq!(m.drive_power(m.drive_torque(0.0, 0.5), 0.5), 0.0);
}

#[test]
fn rk4_matches_its_taylor_polynomial() {
    // y' = −y, one step of h = 0.1: RK4 gives exactly 1 − h + h²/2 − h³/6 + h⁴/24.
    let y0 = Vector5::new(1.0, 0.0, 0.0, 0.0, 0.0);
    let y = rk4(&y0, 0.0, 0.1, |_, y| {
        Vector5::new(-y[0], 0.0, 0.0, 0.0, 0.0)
    });
    let h: f64 = 0.1;
    let expect = 1.0 - h + h * h / 2.0 - h.powi(3) / 6.0 + h.powi(4) / 24.0;
    assert!((y[0] - expect).abs() < 1e-15);
}

#[test]
fn rk4_at_rest_is_rk4_bit_for_bit() {
    let cases = [
        (
            Vector5::new(12.5, 0.0, 1234.5, 6.0, 7.5),
            [10.0, 11.5, 13.25],
        ),
        (Vector5::new(-0.0, -0.0, 0.0, 0.0, -0.0), [-0.0, -0.0, -0.0]),
        (Vector5::new(55.6, 0.0, 7.0e5, 3.0, 1.0e6), [0.0, 0.0, 0.0]),
        (Vector5::new(1.0, 0.0, 2.0, 3.0, 4.0), [f64::NAN, 1.0, 2.0]),
    ];
    for (y0, p) in cases {
        // The dose rate differs from P_bio so a mix-up of the two would show.
        let r = p.map(|p| Rates {
            p_bio: p,
            dose: 3.0 * p + 1.0,
        });
        for (t0, t1) in [
            (0.0, 0.1),
            (43_200.1, 43_200.2),
            (0.0, 1e-6),
            (28_800.0, 28_800.037),
        ] {
            let h = t1 - t0;
            let tm = t0 + 0.5 * (t1 - t0);
            let by_rk4 = rk4(&y0, t0, t1, |t, _| {
                let i = if t == t0 {
                    0
                } else if t == tm {
                    1
                } else {
                    2
                };
                assert!(i < 2 || t == t1);
                Vector5::new(0.0, 0.0, r[i].p_bio, 0.0, r[i].dose)
            });
            let bits = |y: Augmented5| y.map(f64::to_bits);
            assert_eq!(bits(by_rk4), bits(rest_rk4(&y0, h, r)), "{y0:?} {p:?} {h}");
            let by_callback = held_rk4(&y0, t0, t1, |t, _| {
                r[usize::from(t != t0) + usize::from(t == t1)]
            });
            assert_eq!(bits(by_rk4), bits(by_callback));
        }
    }
}

#[test]
fn below_breakaway_stays_stuck() {
    // |K_v · u + τ_ext| = |100 · 0.6 + 0| = 60 ≤ 65: stuck.
    let mut y = Vector5::new(10.0, 0.0, 0.0, 0.0, 0.0);
    let (stuck, moving) = run(&mut y, 600, &input(0.6, 0.0));
    assert_eq!((stuck, moving), (600, 0));
    assert_eq!(y, Vector5::new(10.0, 0.0, 0.0, 0.0, 0.0));
    // 100 · 0.6 − 10 = 50 and 100 · (−0.3) + 90 = 60: still stuck.
    assert_eq!(run(&mut y, 10, &input(0.6, -10.0)).0, 10);
    assert_eq!(run(&mut y, 10, &input(-0.3, 90.0)).0, 10);
    // Exactly at τ_s (100 · 0.65 = 65): stuck (the condition is ≤).
    assert_eq!(run(&mut y, 10, &input(0.65, 0.0)).0, 10);
    assert_eq!(y[BETA], 10.0);
}

#[test]
fn above_breakaway_moves_to_steady_rate() {
    // 100 · 0.6 + 10 = 70 > 65: breaks away.
    let mut y = Vector5::new(0.0, 0.0, 0.0, 0.0, 0.0);
    let (stuck, _) = run(&mut y, 1, &input(0.6, 10.0));
    assert_eq!(stuck, 0);
    assert!(y[OMEGA] > 0.0 && y[BETA] > 0.0);

    // Steady rate at u = 1 deg/s: 100 (1 − ω) = 40 + 25 e^(−10ω) + 5ω, i.e.
    // 60 − 105ω − 25 e^(−10ω) = 0 → ω ≈ 60/105 = 0.5714 minus the Stribeck tail
    // 25 e^−5.71 / 105 ≈ 0.0008 → ω* ≈ 0.57063 (Newton below for the exact root).
    let mut w: f64 = 0.57;
    for _ in 0..20 {
        let g = 60.0 - 105.0 * w - 25.0 * (-10.0 * w).exp();
        let dg = -105.0 + 250.0 * (-10.0 * w).exp();
        w -= g / dg;
    }
    assert!((w - 0.5706).abs() < 1e-3);
    let mut y = Vector5::new(-40.0, 0.0, 0.0, 0.0, 0.0);
    let (_, moving) = run(&mut y, 300, &input(1.0, 0.0));
    assert_eq!(moving, 300);
    assert!((y[OMEGA] - w).abs() < 1e-9, "{} vs {w}", y[OMEGA]);
    // Drive energy accumulated, and it is P_drive = τ ω π/180 / η at steady state:
    // τ = 100 (1 − ω*) = 42.94 N·m → P = 42.94 · 0.5706 · 0.017453 / 0.6 = 0.7127 W.
    assert!(y[E_DRIVE] > 0.0);
    let m = mech();
    let p = m.drive_power(m.drive_torque(1.0, w), w);
    assert!((p - 0.7127).abs() < 1e-3, "{p}");
}

#[test]
fn stiction_capture_stops_the_axis() {
    let mut y = Vector5::new(0.0, 0.0, 0.0, 0.0, 0.0);
    run(&mut y, 100, &input(1.0, 0.0));
    assert!((y[OMEGA] - 0.5706).abs() < 1e-3);
    // Command u = −0.5: dω/dt ≈ (100·(−0.5 − 0.57) − 43.4) / 770 · 57.3 ≈ −11 deg/s²,
    // so ω crosses zero inside the next substep (RK4 lands at ≈ −0.15 deg/s) and is
    // captured at exactly 0 ...
    let beta = {
        let o = capture_substep(&mech(), &y, 0.0, 0.1, &input(-0.5, 0.0), |_, _| {
            Rates::default()
        });
        assert!(!o.stuck && o.t_moving > 0.0);
        assert_eq!(o.y[OMEGA], 0.0);
        y = o.y;
        y[BETA]
    };
    // ... and since |K_v · u| = 50 ≤ τ_s = 65 the axis then stays stuck.
    let (stuck, moving) = run(&mut y, 100, &input(-0.5, 0.0));
    assert_eq!((stuck, moving), (100, 0));
    assert_eq!(y[BETA], beta);
    // A reversal command beyond break-away: captured, then slips the other way.
    let mut y = Vector5::new(0.0, 0.0, 0.0, 0.0, 0.0);
    run(&mut y, 100, &input(1.0, 0.0));
    run(&mut y, 1, &input(-1.0, 0.0));
    assert_eq!(y[OMEGA], 0.0);
    run(&mut y, 1, &input(-1.0, 0.0));
    assert!(y[OMEGA] < 0.0);
    assert_eq!(stiction_capture(0.3, -0.01), 0.0);
    assert_eq!(stiction_capture(0.3, 0.01), 0.01);
    assert_eq!(stiction_capture(0.0, -0.01), -0.01);
}

#[test]
fn hard_stop_holds() {
    let mut y = Vector5::new(50.0, 0.0, 0.0, 0.0, 0.0);
    run(&mut y, 200, &input(1.4, 0.0));
    assert_eq!(y[BETA], LIMITS.1);
    assert_eq!(y[OMEGA], 0.0);
    // Still pushing out: drive off, stuck, no drive energy spent.
    let e = y[E_DRIVE];
    let (stuck, moving) = run(&mut y, 100, &input(1.4, 0.0));
    assert_eq!((stuck, moving), (100, 0));
    assert_eq!((y[BETA], y[E_DRIVE]), (LIMITS.1, e));
    // An outward external torque beyond τ_s slips but cannot pass the stop.
    run(&mut y, 100, &input(1.4, 500.0));
    assert_eq!(y[BETA], LIMITS.1);
    assert_eq!(y[E_DRIVE], e);
    // Commanding back in releases it.
    run(&mut y, 20, &input(-1.4, 0.0));
    assert!(y[BETA] < LIMITS.1 && y[OMEGA] < 0.0);
    // And the lower stop.
    let mut y = Vector5::new(-50.0, 0.0, 0.0, 0.0, 0.0);
    run(&mut y, 200, &input(-1.4, 0.0));
    assert_eq!((y[BETA], y[OMEGA]), (LIMITS.0, 0.0));
    assert_eq!(hard_stop(60.0, 1.0, -55.0, 55.0), (55.0, 0.0));
    assert_eq!(hard_stop(55.0, -1.0, -55.0, 55.0), (55.0, -1.0));
}

#[test]
fn energies_integrate_when_stuck() {
    // Constant 10 W biology for 1 s while stuck: exactly 10 J.
    let mut y = Vector5::new(0.0, 0.0, 0.0, 0.0, 0.0);
    for _ in 0..10 {
        y = capture_substep(&mech(), &y, 0.0, 0.1, &input(0.0, 0.0), |_, _| Rates {
            p_bio: 10.0,
            dose: 0.0,
        })
        .y;
    }
    assert!((y[E_BIO] - 10.0).abs() < 1e-12);
    // RK4 on a pure quadrature is Simpson's rule, exact for cubics in t; checked with
    // P(stage) = t² on [0, 0.1]: ∫ t² dt = 0.1³/3 = 3.3333e−4.
    let y = capture_substep(
        &mech(),
        &Vector5::zeros(),
        0.0,
        0.1,
        &input(0.0, 0.0),
        |t, _| Rates {
            p_bio: t * t,
            dose: 0.0,
        },
    )
    .y;
    assert!((y[E_BIO] - 0.1f64.powi(3) / 3.0).abs() < 1e-15);
}

// ----------------------------------------------------------------- rule 2 and the dose

/// A xorshift generator for the randomised checks: uniform in [0, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Biological power and dose rate that depend on time and tilt, distinct from each other.
fn some_rates(t: f64, beta: f64) -> Rates {
    Rates {
        p_bio: 50.0 + 0.01 * t.sin() + 0.2 * beta,
        dose: (100.0 * t.cos() + beta).max(0.0),
    }
}

fn at(beta: f64, omega: f64) -> Augmented5 {
    Vector5::new(beta, omega, 0.0, 0.0, 0.0)
}

/// One rule-2 substep that records the (t, β) of every rate call.
fn located(
    m: &Mechanics,
    y: &Augmented5,
    t0: f64,
    t1: f64,
    inp: &SubstepInput,
) -> (Outcome, Vec<(f64, f64)>) {
    let mut calls = Vec::new();
    let out = event_located_substep(m, y, t0, t1, inp, |t, beta| {
        calls.push((t, beta));
        some_rates(t, beta)
    });
    assert_eq!(
        calls.len(),
        4 * out.pieces,
        "four rate calls per kept piece"
    );
    (out, calls)
}

/// `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`, RK4's amplification factor for y' = λy, z = λh.
fn rk4_factor(z: f64) -> f64 {
    1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0
}

#[test]
fn branch_friction_is_stribeck_on_its_side_and_smooth_at_rest() {
    let m = mech();
    assert_eq!(stribeck_shape(0.0), 1.0);
    assert_eq!(stribeck_shape(-0.0), 1.0);
    // Slope −1 from both sides; bounded by 2 far on the overshoot side.
    for eps in [1e-4, 1e-6] {
        let right = (stribeck_shape(eps) - 1.0) / eps;
        let left = (1.0 - stribeck_shape(-eps)) / eps;
        assert!(
            (right + 1.0).abs() < eps && (left + 1.0).abs() < eps,
            "{right} {left}"
        );
    }
    assert!(stribeck_shape(-50.0) <= 2.0 && stribeck_shape(-50.0) > 2.0 - 1e-15);
    for d in [1.0, -1.0] {
        // F_d(0) = d · τ_s, continuous with slope −(τ_s − τ_c)/ω_s + b = −245 across 0.
        assert_eq!(m.branch_friction(d, 0.0), d * 65.0);
        let slope = -(65.0 - 40.0) / 0.1 + 5.0;
        // One-sided differences are off by |F_d''| · ε/2 ≤ 2500 · ε/2 on either side.
        for eps in [1e-6, 1e-8] {
            let right = (m.branch_friction(d, eps) - m.branch_friction(d, 0.0)) / eps;
            let left = (m.branch_friction(d, 0.0) - m.branch_friction(d, -eps)) / eps;
            let tol = 1250.0 * eps + 1e-5;
            assert!(
                (right - slope).abs() < tol && (left - slope).abs() < tol,
                "{right} {left}"
            );
        }
        // Equal to F, bit for bit, wherever sgn ω = d.
        for w in [1e-300, 1e-9, 0.003, 0.1, 0.57, 1.4, 30.0, 1e6] {
            assert_eq!(
                m.branch_friction(d, d * w).to_bits(),
                m.friction(d * w).to_bits()
            );
        }
    }
}

#[test]
fn stop_is_located_where_the_rk4_step_crosses_zero() {
    // τ_s = τ_c = 40 makes the branch-(+1) friction 40 + b·ω, so with u = 0.3
    // (K_v · u = 30 ≤ τ_s: below break-away) the slip from ω0 = 0.5 obeys the linear
    //   ω' = c · (K_v (u − ω) − τ_c − b ω) = −λ (ω − A),
    //   c = (180/π)/J, λ = c (K_v + b), A = (K_v u − τ_c)/(K_v + b) = −10/105,
    // so ω(t) = A + (ω0 − A) e^(−λt) reaches 0 at t* = ln((ω0 − A)/(−A)) / λ. RK4 on
    // it maps ω − A by R(−λτ) per step of length τ; the step that stops the axis,
    // from ω_s at its start, crosses zero where A + (ω_s − A) R(−λτ) = 0. J = 7700
    // makes λh ≈ 0.078 and t* ≈ 2.35 s, 24 substeps.
    let m = Mechanics {
        j: 7700.0,
        tau_s: 40.0,
        ..mech()
    };
    let inp = input(0.3, 0.0);
    let (c, a): (f64, f64) = (DEG_PER_RAD / m.j, (100.0 * 0.3 - 40.0) / 105.0);
    let lambda = c * 105.0;
    let omega0: f64 = 0.5;
    let t_exact = ((omega0 - a) / -a).ln() / lambda;

    let h = 0.1;
    let mut y = at(3.0, omega0);
    let mut n = 0;
    let (omega_start, out) = loop {
        let (t0, t1) = (n as f64 * h, (n + 1) as f64 * h);
        let out = event_located_substep(&m, &y, t0, t1, &inp, some_rates);
        if out.pieces > 1 {
            break (y[OMEGA], out);
        }
        assert!(out.y[OMEGA] > 0.0 && out.t_moving == t1 - t0);
        y = out.y;
        n += 1;
    };
    // Stopped inside the substep, then stuck for its rest (30 ≤ 65 ... and ≤ 40).
    assert_eq!((out.pieces, out.stuck, out.y[OMEGA]), (2, true, 0.0));
    let tau = out.t_moving;
    assert!(tau > 0.0 && tau < h);

    // The step's own crossing: R(−λτ) = −A/(ω_s − A), Newton from the left (R is
    // decreasing and convex there).
    let q = -a / (omega_start - a);
    let mut x: f64 = 0.0;
    for _ in 0..50 {
        let dr = -(1.0 - x + x * x / 2.0 - x.powi(3) / 6.0);
        x -= (rk4_factor(-x) - q) / dr;
    }
    let tau_root = x / lambda;
    // τ* is the upper end of a bracket of at most 1e-9 s around that crossing (plus
    // the round-off of evaluating the step, far below 1e-12 s here).
    assert!(
        tau - tau_root >= -1e-12 && tau - tau_root <= 1e-9 + 1e-12,
        "{tau} vs {tau_root}"
    );

    // Against the closed form: |e^(−z) − R(−z)| ≤ z⁵/120 (the alternating Taylor
    // tail), so after n steps and the stopping step |ω_rk4 − ω_exact| ≤ δ =
    // (ω0 − A) (n + 1) (λh)⁵/120 at the RK4 stop, and there |ω'_exact| ≥ λ (−A − δ).
    let t_stop = n as f64 * h + tau;
    let delta = (omega0 - a) * (n + 1) as f64 * (lambda * h).powi(5) / 120.0;
    let bound = delta / (lambda * (-a - delta)) + 1e-9;
    assert!(bound < 1e-5, "a meaningful bound: {bound}");
    assert!(
        (t_stop - t_exact).abs() <= bound,
        "{t_stop} vs {t_exact} ± {bound}"
    );

    // It stays stuck afterwards: β held, only the energies and the dose integrate.
    let next = event_located_substep(&m, &out.y, 20.0, 20.1, &inp, some_rates);
    assert_eq!((next.pieces, next.stuck, next.t_moving), (1, true, 0.0));
    assert_eq!(next.y[BETA], out.y[BETA]);
    assert!(next.y[E_BIO] > out.y[E_BIO] && next.y[H_OVER] > out.y[H_OVER]);
    assert_eq!(next.y[E_DRIVE], out.y[E_DRIVE]);
}

#[test]
fn break_away_follows_the_torque_at_rest() {
    let m = mech();
    // τ_a = K_v · u + τ_ext against τ_s = 65 N·m.
    for (u, tau_ext, d) in [
        (0.5, 20.0, 1.0),
        (0.5, -120.0, -1.0),
        (-0.5, -20.0, -1.0),
        (-0.5, 120.0, 1.0),
        (0.0, 70.0, 1.0),
        (0.5, 10.0, 0.0),
        (-0.5, -15.0, 0.0),
        (0.3, -95.0, 0.0),
    ] {
        let inp = input(u, tau_ext);
        let y0 = at(10.0, 0.0);
        let (out, _) = located(&m, &y0, 100.0, 100.1, &inp);
        assert_eq!(held_at_rest(&m, 10.0, 0.0, &inp), d == 0.0);
        if d == 0.0 {
            assert_eq!((out.pieces, out.stuck, out.t_moving), (1, true, 0.0));
            assert_eq!((out.y[BETA], out.y[OMEGA]), (10.0, 0.0));
            continue;
        }
        assert_eq!((out.pieces, out.stuck), (1, false), "{u} {tau_ext}");
        assert_eq!(out.t_moving, 100.1 - 100.0);
        assert_eq!(sgn(out.y[OMEGA]), d, "{u} {tau_ext}");
        assert_eq!(sgn(out.y[BETA] - 10.0), d);
        // The drive spends energy only where it pushes the way the axis goes.
        assert_eq!(out.y[E_DRIVE] > 0.0, u * d > 0.0, "{u} {tau_ext}");
    }
}

#[test]
fn a_fifth_piece_waits_for_the_next_substep() {
    // A deliberately stiff axis (J = 50, linear branch as above): λ = (K_v + b) ·
    // (180/π)/J ≈ 120 /s, λh ≈ 12, beyond RK4's stability bound. From rest with
    // K_v · u = 100 > τ_s = 40 the step from rest gives ω(τ) = A (1 − R(−λτ)), which
    // turns negative at λτ = x*, the real root of 1 − x/2 + x²/6 − x³/24 (≈ 2.785):
    // each break-away stops again after τ* = x*/λ ≈ 0.023 s, so the substep would
    // need ⌈0.1/τ*⌉ = 5 pieces. The fourth runs to its end and stops there.
    let m = Mechanics {
        j: 50.0,
        tau_s: 40.0,
        ..mech()
    };
    let lambda = 105.0 * DEG_PER_RAD / m.j;
    let mut x: f64 = 2.8;
    for _ in 0..50 {
        let f = 24.0 - 12.0 * x + 4.0 * x * x - x.powi(3);
        x -= f / (-12.0 + 8.0 * x - 3.0 * x * x);
    }
    let tau_star = x / lambda;
    assert!(4.0 * tau_star < 0.1 && 3.0 * tau_star < 0.1);

    let inp = input(1.0, 0.0);
    let mut y = at(0.0, 0.0);
    for k in 0..3 {
        let t0 = 1.0 + 0.1 * k as f64;
        let (out, calls) = located(&m, &y, t0, t0 + 0.1, &inp);
        assert_eq!((out.pieces, out.stuck), (MAX_PIECES, false));
        // Pieces 1–3 start at rest after located stops, the fourth one too.
        for (i, &(t, _)) in calls.iter().step_by(4).enumerate() {
            let expect = t0 + i as f64 * tau_star;
            assert!((t - expect).abs() < 4e-9, "piece {i}: {t} vs {expect}");
        }
        // The stop the fifth piece would have located is applied at the end; every
        // piece slipped.
        assert_eq!(out.y[OMEGA], 0.0);
        assert!((out.t_moving - 0.1).abs() < 1e-15);
        assert!(out.y[BETA] > y[BETA]);
        y = out.y;
    }
}

#[test]
fn hard_stop_holds_on_every_piece() {
    let m = mech();
    let (lo, hi) = LIMITS;
    // A slip toward the upper limit that stops inside the substep beyond it: the
    // stopping piece ends on the limit, and the rest piece holds it there.
    let (out, calls) = located(&m, &at(hi - 1e-4, 0.3), 0.0, 0.1, &input(0.0, 0.0));
    assert_eq!((out.pieces, out.stuck), (2, true));
    assert_eq!((calls[4].1, out.y[BETA], out.y[OMEGA]), (hi, hi, 0.0));
    // Reaching the limit at the end of a full piece: ω = 0 there.
    let (out, _) = located(&m, &at(hi - 0.01, 0.6), 0.0, 0.1, &input(1.0, 0.0));
    assert_eq!((out.pieces, out.y[BETA], out.y[OMEGA]), (1, hi, 0.0));
    // On the limit, τ_a pushing out beyond τ_s (drive inwards, not blocked, and
    // τ_ext = 130 out): stuck by the limit clause, where rule 1 would slip.
    let inp = input(-0.3, 130.0);
    assert!(held_at_rest(&m, hi, 0.0, &inp) && !stuck_at(&m, hi, 0.0, &inp));
    let (out, _) = located(&m, &at(hi, 0.0), 0.0, 0.1, &inp);
    assert_eq!(
        (out.pieces, out.stuck, out.y[BETA], out.y[E_DRIVE]),
        (1, true, hi, 0.0)
    );
    // The command pushing out: the drive is blocked, τ_a = τ_ext. Zero: stuck; −100:
    // breaks away inwards, with the drive off (no energy).
    let (out, _) = located(&m, &at(lo, 0.0), 0.0, 0.1, &input(-1.4, 0.0));
    assert!(out.stuck && out.y[BETA] == lo);
    let (out, _) = located(&m, &at(hi, 0.0), 0.0, 0.1, &input(1.4, -100.0));
    assert!(!out.stuck && out.y[OMEGA] < 0.0 && out.y[BETA] < hi);
    assert_eq!(out.y[E_DRIVE], 0.0);

    // Random inputs, nominal and stiff axes, started near the limits: every piece
    // starts inside the limits, no substep ends outside them or moving outwards
    // from one, and the bookkeeping is consistent.
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let stiff = Mechanics { j: 50.0, ..mech() };
    for (case, m) in [mech(), stiff].iter().enumerate() {
        let mut y = at(hi - 0.3, 0.0);
        for k in 0..20_000 {
            let u = (rng.next() - 0.5) * 3.2;
            let tau_ext = if k % 3 == 0 {
                (rng.next() - 0.5) * 300.0
            } else {
                0.0
            };
            let inp = input(u, tau_ext);
            let t0 = 0.1 * k as f64;
            let h = if k % 7 == 0 { 0.1 * rng.next() } else { 0.1 };
            let (out, calls) = located(m, &y, t0, t0 + h, &inp);
            assert!(out.pieces <= MAX_PIECES);
            for &(_, beta) in calls.iter().step_by(4) {
                assert!((lo..=hi).contains(&beta), "case {case} step {k}: {beta}");
            }
            let (beta, omega) = (out.y[BETA], out.y[OMEGA]);
            assert!((lo..=hi).contains(&beta), "case {case} step {k}: {beta}");
            assert!(!((beta == hi && omega > 0.0) || (beta == lo && omega < 0.0)));
            // Piece lengths add up to the substep's to round-off of t.
            assert!(out.t_moving >= 0.0 && out.t_moving <= h + 1e-12);
            if out.stuck {
                assert!(held_at_rest(m, beta, omega, &inp), "case {case} step {k}");
            }
            assert!(out.y[E_DRIVE] >= y[E_DRIVE] && out.y[H_OVER] >= y[H_OVER]);
            y = out.y;
            if k % 500 == 0 {
                y[BETA] = if k % 1000 == 0 { hi } else { lo };
                y[OMEGA] = 0.0;
            }
        }
    }
}

#[test]
fn rules_agree_while_the_axis_slips_one_way_and_while_it_is_stuck() {
    // From ω0 = 0.3 toward the steady 0.5706 deg/s every stage has ω > 0, where
    // F_d = F bit for bit: both rules integrate the same numbers.
    let m = mech();
    let inp = input(1.0, 0.0);
    let (mut y1, mut y2) = (at(-40.0, 0.3), at(-40.0, 0.3));
    for k in 0..300 {
        let (t0, t1) = (28_800.0 + 0.1 * k as f64, 28_800.0 + 0.1 * (k + 1) as f64);
        let a = capture_substep(&m, &y1, t0, t1, &inp, some_rates);
        let b = event_located_substep(&m, &y2, t0, t1, &inp, some_rates);
        assert_eq!(a.y.map(f64::to_bits), b.y.map(f64::to_bits), "substep {k}");
        assert_eq!((a.t_moving, b.t_moving, b.pieces), (t1 - t0, t1 - t0, 1));
        (y1, y2) = (a.y, b.y);
    }
    // Stuck: the same rest RK4, and the same as the written-out one from the three
    // stage rates (the plant's block path relies on that).
    let inp = input(0.2, 0.0);
    let (t0, t1) = (43_200.1, 43_200.2);
    let a = Stiction::Capture.substep(&m, &at(5.0, 0.0), t0, t1, &inp, some_rates);
    let b = Stiction::EventLocated.substep(&m, &at(5.0, 0.0), t0, t1, &inp, some_rates);
    let tm = t0 + 0.5 * (t1 - t0);
    let c = rest_rk4(
        &at(5.0, 0.0),
        t1 - t0,
        [t0, tm, t1].map(|t| some_rates(t, 5.0)),
    );
    assert!(a.stuck && b.stuck);
    assert_eq!(a.y.map(f64::to_bits), b.y.map(f64::to_bits));
    assert_eq!(a.y.map(f64::to_bits), c.map(f64::to_bits));
    assert_eq!(Stiction::try_from(1), Ok(Stiction::Capture));
    assert_eq!(Stiction::try_from(2), Ok(Stiction::EventLocated));
    assert!(Stiction::try_from(0).is_err());
}

#[test]
fn rates_are_evaluated_at_the_piece_times() {
    let m = mech();
    let (t0, t1) = (43_200.1, 43_200.2);
    let tm = t0 + 0.5 * (t1 - t0);
    // Slipping, stuck and stopping-inside first pieces all start at (t0, β0).
    for (y0, inp) in [
        (at(5.0, 0.3), input(1.0, 0.0)),
        (at(5.0, 0.0), input(0.2, 0.0)),
        (at(5.0, 0.3), input(-0.2, 0.0)),
    ] {
        let (out, calls) = located(&m, &y0, t0, t1, &inp);
        assert_eq!(calls[0], (t0, 5.0));
        let times: Vec<f64> = calls.iter().map(|c| c.0).collect();
        if out.pieces == 1 {
            assert_eq!(times, [t0, tm, tm, t1]);
        } else {
            // A stop at tb: [t0, mid, mid, tb] then [tb, …, t1].
            let tb = times[3];
            assert!(tb > t0 && tb < t1);
            assert_eq!(
                times[..4],
                [t0, t0 + 0.5 * (tb - t0), t0 + 0.5 * (tb - t0), tb]
            );
            assert_eq!(
                times[4..],
                [tb, tb + 0.5 * (t1 - tb), tb + 0.5 * (t1 - tb), t1]
            );
        }
        let mut v1 = Vec::new();
        capture_substep(&m, &y0, t0, t1, &inp, |t, b| {
            v1.push(t);
            some_rates(t, b)
        });
        assert_eq!(v1, [t0, tm, tm, t1]);
    }
}

#[test]
fn the_dose_leaves_the_other_components_alone() {
    // The same substeps with and without a dose rate: the first four components
    // agree bit for bit under both rules.
    let m = mech();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for rule in [Stiction::Capture, Stiction::EventLocated] {
        let (mut y, mut z) = (at(10.0, 0.0), at(10.0, 0.0));
        for k in 0..5_000 {
            let inp = input((rng.next() - 0.5) * 3.0, 0.0);
            let (t0, t1) = (0.1 * k as f64, 0.1 * (k + 1) as f64);
            let with = rule.substep(&m, &y, t0, t1, &inp, some_rates);
            let without = rule.substep(&m, &z, t0, t1, &inp, |t, b| Rates {
                dose: 0.0,
                ..some_rates(t, b)
            });
            let first_four = |y: &Augmented5| [y[0], y[1], y[2], y[3]].map(f64::to_bits);
            assert_eq!(first_four(&with.y), first_four(&without.y));
            assert_eq!(
                (with.stuck, with.t_moving),
                (without.stuck, without.t_moving)
            );
            assert_eq!(without.y[H_OVER], 0.0);
            (y, z) = (with.y, without.y);
        }
        assert!(y[H_OVER] > 0.0);
    }
}

#[test]
fn dose_integrates_like_the_energies() {
    // A constant 100 W/m² above I_sat for 1 s while stuck: exactly 100 J/m²; while
    // slipping too, and on the fixed mount.
    let dose = |_: f64, _: f64| Rates {
        p_bio: 0.0,
        dose: 100.0,
    };
    for rule in [Stiction::Capture, Stiction::EventLocated] {
        for (y0, u) in [(at(0.0, 0.0), 0.0), (at(0.0, 0.3), 1.0)] {
            let mut y = y0;
            for k in 0..10 {
                let t0 = 0.1 * k as f64;
                y = rule
                    .substep(&mech(), &y, t0, t0 + 0.1, &input(u, 0.0), dose)
                    .y;
            }
            assert!((y[H_OVER] - 100.0).abs() < 1e-12, "{rule:?} {u}");
        }
    }
    let y = (0..10).fold(at(23.5, 0.0), |y, k| {
        held_rk4(&y, 0.1 * k as f64, 0.1 * (k + 1) as f64, dose)
    });
    assert!((y[H_OVER] - 100.0).abs() < 1e-12);
    assert_eq!(y[BETA], 23.5);
}
