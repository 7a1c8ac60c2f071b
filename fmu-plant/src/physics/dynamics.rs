//! Tilt dynamics (MODEL.md §5–§7): velocity servo, Stribeck friction, the stick
//! condition, classical RK4 on the augmented state `[β, ω, E_bio, E_drive]`, stiction
//! capture and the hard stop at the linkage limits.
//!
//! Tilt β in degrees, rate ω in deg/s, torques in N·m, J in kg·m².

use nalgebra::Vector4;

/// The augmented state `[β, ω, E_bio, E_drive]` (deg, deg/s, J, J) that one RK4
/// substep advances; the energies ride along so they are integrated to the same order.
pub type Augmented = Vector4<f64>;

/// Index of β in [`Augmented`].
pub const BETA: usize = 0;
/// Index of ω in [`Augmented`].
pub const OMEGA: usize = 1;
/// Index of E_bio in [`Augmented`].
pub const E_BIO: usize = 2;
/// Index of E_drive in [`Augmented`].
pub const E_DRIVE: usize = 3;

/// Degrees per radian: torque / J gives rad/s², the state is in deg/s².
const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// Sign with `sgn(0) = 0` (unlike `f64::signum`, which gives ±1 for ±0): at rest the
/// Stribeck term must vanish so the stick test alone decides break-away.
#[inline]
pub fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Mechanical parameters of the tilt axis and its drive.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Mechanics {
    /// Inertia J, kg·m².
    pub j: f64,
    /// Servo stiffness K_v, N·m/(deg/s).
    pub k_v: f64,
    /// Static (break-away) friction τ_s, N·m.
    pub tau_s: f64,
    /// Coulomb friction τ_c, N·m.
    pub tau_c: f64,
    /// Stribeck velocity ω_s, deg/s.
    pub omega_s: f64,
    /// Viscous coefficient b, N·m/(deg/s).
    pub b: f64,
    /// Drive-chain efficiency η_drive (0, 1].
    pub eta_drive: f64,
}

impl Mechanics {
    /// Velocity servo `τ_drive = K_v · (u − ω)`, u the commanded rate.
    #[inline]
    pub fn drive_torque(&self, u: f64, omega: f64) -> f64 {
        self.k_v * (u - omega)
    }

    /// Stribeck friction (eq. 10)
    /// `F(ω) = sgn(ω) · (τ_c + (τ_s − τ_c) · exp(−|ω/ω_s|)) + b · ω`.
    #[inline]
    pub fn friction(&self, omega: f64) -> f64 {
        if omega == 0.0 {
            return 0.0; // sgn(0) = 0, and skips the exp at rest
        }
        sgn(omega)
            * (self.tau_c + (self.tau_s - self.tau_c) * (-(omega / self.omega_s).abs()).exp())
            + self.b * omega
    }

    /// Angular acceleration in deg/s² from the torque balance
    /// `J · dω/dt = τ_drive − F(ω) + τ_ext`.
    #[inline]
    pub fn acceleration(&self, tau_drive: f64, omega: f64, tau_ext: f64) -> f64 {
        (tau_drive - self.friction(omega) + tau_ext) / self.j * DEG_PER_RAD
    }

    /// Motor electrical power `P_drive = max(0, τ_drive · ω · π/180) / η_drive` in W
    /// (no regeneration: braking power is not recovered).
    #[inline]
    pub fn drive_power(&self, tau_drive: f64, omega: f64) -> f64 {
        (tau_drive * omega.to_radians()).max(0.0) / self.eta_drive
    }

    /// Stick condition at the start of a substep: at rest, the axis stays put when the
    /// torque that would move it, `|τ_drive(ω = 0) + τ_ext|`, does not exceed τ_s.
    #[inline]
    pub fn is_stuck(&self, omega: f64, tau_drive_at_rest: f64, tau_ext: f64) -> bool {
        omega == 0.0 && (tau_drive_at_rest + tau_ext).abs() <= self.tau_s
    }
}

/// Whether the drive is switched off by the hardware protection: the axis sits on a
/// limit and the command pushes further out (§5).
#[inline]
pub fn drive_blocked(beta: f64, u: f64, beta_min: f64, beta_max: f64) -> bool {
    (beta >= beta_max && u > 0.0) || (beta <= beta_min && u < 0.0)
}

/// Stiction capture: after a slipping substep, an ω that changed sign (from a non-zero
/// start) is set to 0, so friction cannot make the axis chatter through zero.
#[inline]
pub fn stiction_capture(omega_start: f64, omega_end: f64) -> f64 {
    if omega_start != 0.0 && omega_start * omega_end < 0.0 {
        0.0
    } else {
        omega_end
    }
}

/// Hard stop (§5): β never leaves [β_min, β_max]; reaching a limit sets ω = 0.
/// Returns the corrected (β, ω).
#[inline]
pub fn hard_stop(beta: f64, omega: f64, beta_min: f64, beta_max: f64) -> (f64, f64) {
    if beta > beta_max || (beta == beta_max && omega > 0.0) {
        (beta_max, 0.0)
    } else if beta < beta_min || (beta == beta_min && omega < 0.0) {
        (beta_min, 0.0)
    } else {
        (beta, omega)
    }
}

/// Where in the substep an RK4 stage is evaluated: its start, its midpoint (stages 2
/// and 3) or its end. The caller precomputes the sun and optics for these three times
/// (`stage as usize` indexes them in that order).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// `t`.
    Start = 0,
    /// `t + h/2`.
    Mid = 1,
    /// `t + h`.
    End = 2,
}

/// One classical RK4 step of length `h` on `y' = f(stage, y)`.
#[inline]
pub fn rk4(y0: &Augmented, h: f64, mut f: impl FnMut(Stage, &Augmented) -> Augmented) -> Augmented {
    let k1 = f(Stage::Start, y0);
    let k2 = f(Stage::Mid, &(y0 + k1 * (h / 2.0)));
    let k3 = f(Stage::Mid, &(y0 + k2 * (h / 2.0)));
    let k4 = f(Stage::End, &(y0 + k3 * h));
    y0 + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
}

/// The held inputs and limits one substep needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SubstepInput {
    /// Commanded tilt rate u, deg/s.
    pub u: f64,
    /// External torque τ_ext, N·m.
    pub tau_ext: f64,
    /// Lower tilt limit, deg.
    pub beta_min: f64,
    /// Upper tilt limit, deg.
    pub beta_max: f64,
}

/// What a substep did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SubstepOutcome {
    /// The state at the end of the substep.
    pub y: Augmented,
    /// The axis was stuck for the substep.
    pub stuck: bool,
    /// The axis counted as moving (not stuck and ω ≠ 0 at either end).
    pub moving: bool,
}

/// Advance the tracker's augmented state by one substep of length `h` (§6):
/// stick test at the start, RK4 on `[β, ω, E_bio, E_drive]` (only the energies move
/// when stuck), then stiction capture and the hard stop.
///
/// `p_bio(stage, β)` is the biological power at that stage's time and tilt; the
/// drive is off for the whole substep if it starts on a limit pushing outwards.
pub fn substep(
    mech: &Mechanics,
    y0: &Augmented,
    h: f64,
    input: &SubstepInput,
    mut p_bio: impl FnMut(Stage, f64) -> f64,
) -> SubstepOutcome {
    let (beta0, omega0) = (y0[BETA], y0[OMEGA]);
    let blocked = drive_blocked(beta0, input.u, input.beta_min, input.beta_max);
    let drive = |omega: f64| {
        if blocked {
            0.0
        } else {
            mech.drive_torque(input.u, omega)
        }
    };
    let stuck = stuck_at(mech, beta0, omega0, input);

    let mut y = if stuck {
        // β and ω frozen, P_drive = 0 at ω = 0; the biology still integrates.
        rk4(y0, h, |stage, _| {
            Vector4::new(0.0, 0.0, p_bio(stage, beta0), 0.0)
        })
    } else {
        rk4(y0, h, |stage, y| {
            let (beta, omega) = (y[BETA], y[OMEGA]);
            let tau = drive(omega);
            Vector4::new(
                omega,
                mech.acceleration(tau, omega, input.tau_ext),
                p_bio(stage, beta),
                mech.drive_power(tau, omega),
            )
        })
    };

    if !stuck {
        y[OMEGA] = stiction_capture(omega0, y[OMEGA]);
        let (beta, omega) = hard_stop(y[BETA], y[OMEGA], input.beta_min, input.beta_max);
        y[BETA] = beta;
        y[OMEGA] = omega;
    }
    let moving = !stuck && (omega0 != 0.0 || y[OMEGA] != 0.0);
    SubstepOutcome { y, stuck, moving }
}

/// The stick test at the start of a substep from (β, ω) (§6), with the drive off if
/// it starts on a limit pushing outwards. A stuck substep leaves β and ω as they are,
/// so with held inputs every following substep is stuck too.
#[inline]
pub fn stuck_at(mech: &Mechanics, beta: f64, omega: f64, input: &SubstepInput) -> bool {
    let blocked = drive_blocked(beta, input.u, input.beta_min, input.beta_max);
    let tau_at_rest = if blocked {
        0.0
    } else {
        mech.drive_torque(input.u, 0.0)
    };
    mech.is_stuck(omega, tau_at_rest, input.tau_ext)
}

/// The state after a substep of length `h` in which β and ω do not move (a stuck
/// axis, or the fixed mount) and the biological power at its start, midpoint and end
/// is `p = [p0, pm, p1]`: exactly what [`rk4`] computes for the derivative
/// `[0, 0, p(stage), 0]` (the same operations in the same order, component by
/// component), written out so a caller can compute many substeps' stage values first.
#[inline]
pub fn rk4_at_rest(y0: &Augmented, h: f64, [p0, pm, p1]: [f64; 3]) -> Augmented {
    // k1 + (k2 + k3)·2 + k4 for k = [0, 0, p, 0], then times h/6 and added to y0.
    let rest = (0.0 + (0.0 + 0.0) * 2.0 + 0.0) * (h / 6.0);
    let bio = (p0 + (pm + pm) * 2.0 + p1) * (h / 6.0);
    Vector4::new(
        y0[BETA] + rest,
        y0[OMEGA] + rest,
        y0[E_BIO] + bio,
        y0[E_DRIVE] + rest,
    )
}

/// One RK4 substep of a mount without dynamics (the fixed mount): β and ω stay put,
/// only the biological energy integrates `p_bio(stage, β)`.
pub fn energies_only(
    y0: &Augmented,
    h: f64,
    mut p_bio: impl FnMut(Stage, f64) -> f64,
) -> Augmented {
    let beta = y0[BETA];
    rk4(y0, h, |stage, _| {
        Vector4::new(0.0, 0.0, p_bio(stage, beta), 0.0)
    })
}

#[cfg(test)]
mod tests {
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
    fn run(y: &mut Augmented, n: usize, inp: &SubstepInput) -> (usize, usize) {
        let (mut stuck, mut moving) = (0, 0);
        for _ in 0..n {
            let o = substep(&mech(), y, 0.1, inp, |_, _| 0.0);
            *y = o.y;
            stuck += usize::from(o.stuck);
            moving += usize::from(o.moving);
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
        let y0 = Vector4::new(1.0, 0.0, 0.0, 0.0);
        let y = rk4(&y0, 0.1, |_, y| Vector4::new(-y[0], 0.0, 0.0, 0.0));
        let h: f64 = 0.1;
        let expect = 1.0 - h + h * h / 2.0 - h.powi(3) / 6.0 + h.powi(4) / 24.0;
        assert!((y[0] - expect).abs() < 1e-15);
    }

    #[test]
    fn rk4_at_rest_is_rk4_bit_for_bit() {
        let cases = [
            (Vector4::new(12.5, 0.0, 1234.5, 6.0), [10.0, 11.5, 13.25]),
            (Vector4::new(-0.0, -0.0, 0.0, 0.0), [-0.0, -0.0, -0.0]),
            (Vector4::new(55.6, 0.0, 7.0e5, 3.0), [0.0, 0.0, 0.0]),
            (Vector4::new(1.0, 0.0, 2.0, 3.0), [f64::NAN, 1.0, 2.0]),
        ];
        for (y0, p) in cases {
            for h in [0.1, 0.099_999_999_991_268_85, 0.037, 1e-6] {
                let by_rk4 = rk4(&y0, h, |stage, _| {
                    Vector4::new(0.0, 0.0, p[stage as usize], 0.0)
                });
                let written_out = rk4_at_rest(&y0, h, p);
                assert_eq!(
                    by_rk4.map(f64::to_bits),
                    written_out.map(f64::to_bits),
                    "{y0:?} {p:?} {h}"
                );
            }
        }
    }

    #[test]
    fn below_breakaway_stays_stuck() {
        // |K_v · u + τ_ext| = |100 · 0.6 + 0| = 60 ≤ 65: stuck.
        let mut y = Vector4::new(10.0, 0.0, 0.0, 0.0);
        let (stuck, moving) = run(&mut y, 600, &input(0.6, 0.0));
        assert_eq!((stuck, moving), (600, 0));
        assert_eq!(y, Vector4::new(10.0, 0.0, 0.0, 0.0));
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
        let mut y = Vector4::new(0.0, 0.0, 0.0, 0.0);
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
        let mut y = Vector4::new(-40.0, 0.0, 0.0, 0.0);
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
        let mut y = Vector4::new(0.0, 0.0, 0.0, 0.0);
        run(&mut y, 100, &input(1.0, 0.0));
        assert!((y[OMEGA] - 0.5706).abs() < 1e-3);
        // Command u = −0.5: dω/dt ≈ (100·(−0.5 − 0.57) − 43.4) / 770 · 57.3 ≈ −11 deg/s²,
        // so ω crosses zero inside the next substep (RK4 lands at ≈ −0.15 deg/s) and is
        // captured at exactly 0 ...
        let beta = {
            let o = substep(&mech(), &y, 0.1, &input(-0.5, 0.0), |_, _| 0.0);
            assert!(!o.stuck && o.moving);
            assert_eq!(o.y[OMEGA], 0.0);
            y = o.y;
            y[BETA]
        };
        // ... and since |K_v · u| = 50 ≤ τ_s = 65 the axis then stays stuck.
        let (stuck, moving) = run(&mut y, 100, &input(-0.5, 0.0));
        assert_eq!((stuck, moving), (100, 0));
        assert_eq!(y[BETA], beta);
        // A reversal command beyond break-away: captured, then slips the other way.
        let mut y = Vector4::new(0.0, 0.0, 0.0, 0.0);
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
        let mut y = Vector4::new(50.0, 0.0, 0.0, 0.0);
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
        let mut y = Vector4::new(-50.0, 0.0, 0.0, 0.0);
        run(&mut y, 200, &input(-1.4, 0.0));
        assert_eq!((y[BETA], y[OMEGA]), (LIMITS.0, 0.0));
        assert_eq!(hard_stop(60.0, 1.0, -55.0, 55.0), (55.0, 0.0));
        assert_eq!(hard_stop(55.0, -1.0, -55.0, 55.0), (55.0, -1.0));
    }

    #[test]
    fn energies_integrate_when_stuck() {
        // Constant 10 W biology for 1 s while stuck: exactly 10 J.
        let mut y = Vector4::new(0.0, 0.0, 0.0, 0.0);
        for _ in 0..10 {
            y = substep(&mech(), &y, 0.1, &input(0.0, 0.0), |_, _| 10.0).y;
        }
        assert!((y[E_BIO] - 10.0).abs() < 1e-12);
        // RK4 on a pure quadrature is Simpson's rule, exact for cubics in t; checked with
        // P(stage) = t² on [0, 0.1]: ∫ t² dt = 0.1³/3 = 3.3333e−4.
        let y = substep(
            &mech(),
            &Vector4::zeros(),
            0.1,
            &input(0.0, 0.0),
            |s, _| match s {
                Stage::Start => 0.0,
                Stage::Mid => 0.05 * 0.05,
                Stage::End => 0.01,
            },
        )
        .y;
        assert!((y[E_BIO] - 0.1f64.powi(3) / 3.0).abs() < 1e-15);
    }
}
