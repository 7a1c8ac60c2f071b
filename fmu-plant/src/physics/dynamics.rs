//! Tilt dynamics (MODEL.md §5–§7): velocity servo, Stribeck friction, classical RK4 on
//! the augmented state `[β, ω, E_bio, E_drive, H_over]`, the two stick-slip rules of
//! `mech.stiction` and the hard stop at the linkage limits.
//!
//! - [`capture_substep`] is rule 1, end-of-substep capture (the model's first version):
//!   one RK4 step per substep, an ω that changed sign is set to 0 afterwards.
//! - [`event_located_substep`] is rule 2, the default: a substep is cut into at most
//!   [`MAX_PIECES`] pieces at the instants the axis comes to rest, each slipping piece
//!   integrated on the friction branch of its slip direction ([`Mechanics::branch_friction`]).
//!
//! Both take the substep's absolute start and end times and a rate callback
//! `rates(t, β) -> Rates` (biological power and dose rate at time `t` and tilt β). A
//! piece from `ta` to `tb` evaluates it at exactly `ta`, `ta + 0.5 * (tb - ta)`, `tb`
//! (the midpoint twice), in that order, and only for pieces that are kept; the first
//! call of every substep is at `(t0, β0)`.
//!
//! Drive power during a piece is the law of §7, `P_drive = max(0, τ_drive · ω · π/180) /
//! η_drive`, evaluated at the RK4 stage states of that piece and integrated with it as
//! the fourth component. A stuck piece spends none (ω = 0, and τ_drive · 0 = 0); a
//! slipping piece that ends at a located stop integrates up to the stop only, so the
//! overshoot past ω = 0 that a full step would have computed is never paid for.
//!
//! Tilt β in degrees, rate ω in deg/s, torques in N·m, J in kg·m².

use nalgebra::{SVector, Vector2, Vector3, Vector5};

/// The augmented state `[β, ω, E_bio, E_drive, H_over]` (deg, deg/s, J, J, J/m²) that
/// one RK4 step advances; the energies and the dose ride along so they are integrated to
/// the same order. Every operation on it is componentwise, so the first four components
/// come out bit for bit as they would without the fifth.
pub type Augmented5 = Vector5<f64>;

/// Index of β in [`Augmented5`] and [`Augmented`].
pub const BETA: usize = 0;
/// Index of ω in [`Augmented5`] and [`Augmented`].
pub const OMEGA: usize = 1;
/// Index of E_bio in [`Augmented5`] and [`Augmented`].
pub const E_BIO: usize = 2;
/// Index of E_drive in [`Augmented5`] and [`Augmented`].
pub const E_DRIVE: usize = 3;
/// Index of the exposure dose H_over in [`Augmented5`].
pub const H_OVER: usize = 4;

/// At most this many pieces per substep under rule 2 (§6); the last one runs to the
/// end of the substep, and a stop inside it is applied at that end.
pub const MAX_PIECES: usize = 4;
/// Rule 2's bisection stops once its bracket on the step length is this short, s.
pub const STOP_BRACKET: f64 = 1e-9;
/// ... or after this many halvings.
pub const STOP_HALVINGS: usize = 60;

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

/// The Stribeck shape on a slip branch (§6): `g(x) = exp(−x)` for x ≥ 0, `2 − exp(x)`
/// for x < 0. Continuous with a continuous slope (−1) at 0, and bounded by 2 on the
/// far side, so an RK4 stage that overshoots past ω = 0 sees a smooth, bounded friction.
#[inline]
pub fn stribeck_shape(x: f64) -> f64 {
    if x >= 0.0 { (-x).exp() } else { 2.0 - x.exp() }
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

    /// Friction on the slip branch `d` = ±1 (§6, rule 2):
    /// `F_d(ω) = d · (τ_c + (τ_s − τ_c) · g(d·ω/ω_s)) + b · ω`, equal to [`Self::friction`]
    /// (bit for bit) wherever `sgn ω = d`, and `d · τ_s` at ω = 0.
    #[inline]
    pub fn branch_friction(&self, d: f64, omega: f64) -> f64 {
        d * (self.tau_c + (self.tau_s - self.tau_c) * stribeck_shape(d * omega / self.omega_s))
            + self.b * omega
    }

    /// Angular acceleration in deg/s² from the torque balance
    /// `J · dω/dt = τ_drive − F(ω) + τ_ext`.
    #[inline]
    pub fn acceleration(&self, tau_drive: f64, omega: f64, tau_ext: f64) -> f64 {
        (tau_drive - self.friction(omega) + tau_ext) / self.j * DEG_PER_RAD
    }

    /// [`Self::acceleration`] with the branch friction `F_d` in place of F.
    #[inline]
    pub fn branch_acceleration(&self, d: f64, tau_drive: f64, omega: f64, tau_ext: f64) -> f64 {
        (tau_drive - self.branch_friction(d, omega) + tau_ext) / self.j * DEG_PER_RAD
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

/// One classical RK4 step from `ta` to `tb` on `y' = f(t, y)`: step length
/// `h = tb − ta`, stages at `ta`, `ta + 0.5 · (tb − ta)` (twice) and `tb`, in that order.
/// Works on any dimension; the operations are componentwise, so a component's result
/// does not depend on the others' except through `f`.
#[inline]
pub fn rk4<const D: usize>(
    y0: &SVector<f64, D>,
    ta: f64,
    tb: f64,
    f: impl FnMut(f64, &SVector<f64, D>) -> SVector<f64, D>,
) -> SVector<f64, D> {
    rk4_stages(y0, ta, tb, f).0
}

/// [`rk4`], also returning the four stage states it evaluated `f` at (k1's at `ta`, k2's
/// and k3's at the midpoint, k4's at `tb`), so a caller can integrate further components
/// that depend on them without repeating the derivative evaluations.
#[inline]
fn rk4_stages<const D: usize>(
    y0: &SVector<f64, D>,
    ta: f64,
    tb: f64,
    mut f: impl FnMut(f64, &SVector<f64, D>) -> SVector<f64, D>,
) -> (SVector<f64, D>, [SVector<f64, D>; 4]) {
    let h = tb - ta;
    let tm = ta + 0.5 * (tb - ta);
    let k1 = f(ta, y0);
    let y2 = y0 + k1 * (h / 2.0);
    let k2 = f(tm, &y2);
    let y3 = y0 + k2 * (h / 2.0);
    let k3 = f(tm, &y3);
    let y4 = y0 + k3 * h;
    let k4 = f(tb, &y4);
    (
        y0 + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0),
        [*y0, y2, y3, y4],
    )
}

/// What the rate callback returns for one stage: the rates of the two integrated
/// quantities that depend on the optics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rates {
    /// Biological power P_bio, W (dE_bio/dt).
    pub p_bio: f64,
    /// Dose rate `max(0, I_eff − I_sat)`, W/m² (dH_over/dt, §7).
    pub dose: f64,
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

impl SubstepInput {
    /// The drive torque at rate ω for an axis at β: 0 while the drive is blocked (§5).
    #[inline]
    fn drive(&self, mech: &Mechanics, blocked: bool, omega: f64) -> f64 {
        if blocked {
            0.0
        } else {
            mech.drive_torque(self.u, omega)
        }
    }

    /// τ_a = K_v · u + τ_ext, the torque on the axis at rest at tilt β (§6, rule 2),
    /// with the drive term 0 where the drive is blocked (§5): the drive applies no
    /// torque there, as in rule 1's stick test ([`stuck_at`]).
    #[inline]
    pub fn torque_at_rest(&self, mech: &Mechanics, beta: f64) -> f64 {
        let blocked = drive_blocked(beta, self.u, self.beta_min, self.beta_max);
        self.drive(mech, blocked, 0.0) + self.tau_ext
    }
}

fmu_export::declare_choices! {
    /// The stick-slip rule, parameter `mech.stiction` (§6).
    #[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
    pub enum Stiction {
        /// End-of-substep capture, the model's first version ([`capture_substep`]).
        Capture = 1 => "capture",
            "end-of-substep capture, the first version (ill-conditioned exposure and duty cycle)";
        /// Event-located stops, the default ([`event_located_substep`]).
        EventLocated = 2 => "event_located",
            "stops located inside the substep by bisection, at most 4 pieces per substep";
    }
}

impl Stiction {
    /// Whether a substep that starts from (β, ω) is stuck throughout under this rule
    /// ([`stuck_at`] or [`held_at_rest`]). A stuck substep leaves β and ω as they are,
    /// so with held inputs every following substep is stuck too.
    #[inline]
    pub fn stuck_at(self, mech: &Mechanics, beta: f64, omega: f64, input: &SubstepInput) -> bool {
        match self {
            Self::Capture => stuck_at(mech, beta, omega, input),
            Self::EventLocated => held_at_rest(mech, beta, omega, input),
        }
    }

    /// One substep from `t0` to `t1` under this rule.
    #[inline]
    pub fn substep(
        self,
        mech: &Mechanics,
        y0: &Augmented5,
        t0: f64,
        t1: f64,
        input: &SubstepInput,
        rates: impl FnMut(f64, f64) -> Rates,
    ) -> Outcome {
        match self {
            Self::Capture => capture_substep(mech, y0, t0, t1, input, rates),
            Self::EventLocated => event_located_substep(mech, y0, t0, t1, input, rates),
        }
    }
}

/// What a substep did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// The state at the end of the substep.
    pub y: Augmented5,
    /// The substep ended in a stuck piece (rule 1: the whole substep was stuck): the end
    /// state is at rest and, with the same inputs, the next substeps are stuck too.
    pub stuck: bool,
    /// Time the axis counted as moving, s (§7's t_moving): rule 2, the total length of
    /// the slipping pieces; rule 1, the substep's length if ω ≠ 0 at either end of a
    /// substep that was not stuck, else 0.
    pub t_moving: f64,
    /// Pieces the substep was cut into (1 under rule 1; 1 to [`MAX_PIECES`] under rule 2).
    pub pieces: usize,
}

/// The stick test of rule 1 at the start of a substep from (β, ω) (§6), with the drive
/// off if it starts on a limit pushing outwards. A stuck substep leaves β and ω as they
/// are, so with held inputs every following substep is stuck too.
#[inline]
pub fn stuck_at(mech: &Mechanics, beta: f64, omega: f64, input: &SubstepInput) -> bool {
    let blocked = drive_blocked(beta, input.u, input.beta_min, input.beta_max);
    mech.is_stuck(omega, input.drive(mech, blocked, 0.0), input.tau_ext)
}

/// The rest rule of rule 2 (§6) for an axis at (β, ω): at rest, and either
/// `|τ_a| ≤ τ_s` or on a linkage limit with τ_a pushing further out. Such an axis stays
/// stuck for the rest of the substep, and, with held inputs, for every following one.
#[inline]
pub fn held_at_rest(mech: &Mechanics, beta: f64, omega: f64, input: &SubstepInput) -> bool {
    omega == 0.0 && stays_at_rest(mech, beta, input.torque_at_rest(mech, beta), input)
}

/// Rule 2's rest rule for an axis at rest at β with torque τ_a.
#[inline]
fn stays_at_rest(mech: &Mechanics, beta: f64, tau_a: f64, input: &SubstepInput) -> bool {
    tau_a.abs() <= mech.tau_s
        || (beta >= input.beta_max && tau_a > 0.0)
        || (beta <= input.beta_min && tau_a < 0.0)
}

/// RK4 from `ta` to `tb` of an axis that does not move: only E_bio and H_over
/// integrate, with the rates at tilt β. Bit for bit what [`rest_rk4`] gives for the
/// three stage rates.
#[inline]
fn rest_piece(
    y0: &Augmented5,
    ta: f64,
    tb: f64,
    beta: f64,
    rates: &mut impl FnMut(f64, f64) -> Rates,
) -> Augmented5 {
    rk4(y0, ta, tb, |t, _| {
        let r = rates(t, beta);
        Vector5::new(0.0, 0.0, r.p_bio, 0.0, r.dose)
    })
}

/// Rule 1, end-of-substep capture (§6), from `t0` to `t1`: stick test at the start, one
/// RK4 step on `[β, ω, E_bio, E_drive, H_over]` with F(ω) (only the energies and the
/// dose move when stuck), then stiction capture and the hard stop. The drive is off for
/// the whole substep if it starts on a limit pushing outwards.
pub fn capture_substep(
    mech: &Mechanics,
    y0: &Augmented5,
    t0: f64,
    t1: f64,
    input: &SubstepInput,
    mut rates: impl FnMut(f64, f64) -> Rates,
) -> Outcome {
    let (beta0, omega0) = (y0[BETA], y0[OMEGA]);
    let blocked = drive_blocked(beta0, input.u, input.beta_min, input.beta_max);
    let stuck = stuck_at(mech, beta0, omega0, input);

    let mut y = if stuck {
        // β and ω frozen, P_drive = 0 at ω = 0; the biology and the dose still integrate.
        rest_piece(y0, t0, t1, beta0, &mut rates)
    } else {
        rk4(y0, t0, t1, |t, y| {
            let (beta, omega) = (y[BETA], y[OMEGA]);
            let tau = input.drive(mech, blocked, omega);
            let r = rates(t, beta);
            Vector5::new(
                omega,
                mech.acceleration(tau, omega, input.tau_ext),
                r.p_bio,
                mech.drive_power(tau, omega),
                r.dose,
            )
        })
    };

    if !stuck {
        y[OMEGA] = stiction_capture(omega0, y[OMEGA]);
        (y[BETA], y[OMEGA]) = hard_stop(y[BETA], y[OMEGA], input.beta_min, input.beta_max);
    }
    let moving = !stuck && (omega0 != 0.0 || y[OMEGA] != 0.0);
    Outcome {
        y,
        stuck,
        t_moving: if moving { t1 - t0 } else { 0.0 },
        pieces: 1,
    }
}

/// Rule 2, event-located stick-slip (§6), from `t0` to `t1`.
///
/// Piece by piece from `ta = t0`: an axis at rest that satisfies the rest rule
/// ([`held_at_rest`]) stays stuck to `t1`; otherwise it slips with direction
/// `d = sgn(τ_a)` from rest, or `d = sgn(ω)`, integrated on the branch `F_d` by one RK4
/// step to `t1`. If that step ends with `d · ω ≤ 0` the axis came to rest inside it: the
/// length τ* at which it does is bisected on the length of that single step from the
/// same start (β and ω only; the energies and the dose do not feed back, so the rate
/// callback is not called), the piece ends at `ta + τ*` with ω = 0, and the rest rule
/// decides the next piece. The hard stop applies at the end of every piece. The
/// [`MAX_PIECES`]-th piece runs to `t1` whatever happens inside it; if it ends with
/// `d · ω ≤ 0`, ω is set to 0 there and the rest rule runs at the next substep's start.
///
/// The drive is off for a piece that starts on a limit pushing outwards (§5).
pub fn event_located_substep(
    mech: &Mechanics,
    y0: &Augmented5,
    t0: f64,
    t1: f64,
    input: &SubstepInput,
    mut rates: impl FnMut(f64, f64) -> Rates,
) -> Outcome {
    let mut y = *y0;
    let mut ta = t0;
    let mut t_moving = 0.0;
    let mut pieces = 0;
    while pieces < MAX_PIECES {
        pieces += 1;
        let (beta, omega) = (y[BETA], y[OMEGA]);
        let blocked = drive_blocked(beta, input.u, input.beta_min, input.beta_max);
        let d = if omega == 0.0 {
            let tau_a = input.drive(mech, blocked, 0.0) + input.tau_ext;
            if stays_at_rest(mech, beta, tau_a, input) {
                y = rest_piece(&y, ta, t1, beta, &mut rates);
                return Outcome {
                    y,
                    stuck: true,
                    t_moving,
                    pieces,
                };
            }
            sgn(tau_a)
        } else {
            sgn(omega)
        };

        // β and ω on the branch d; their RK4 does not involve the rates.
        let axis = |_: f64, s: &Vector2<f64>| {
            let tau = input.drive(mech, blocked, s[1]);
            Vector2::new(s[1], mech.branch_acceleration(d, tau, s[1], input.tau_ext))
        };
        let start = Vector2::new(beta, omega);
        let (mut end, mut stages) = rk4_stages(&start, ta, t1, axis);
        let mut tb = t1;
        let stopped = d * end[1] <= 0.0;
        if stopped && pieces < MAX_PIECES {
            let tau = stop_length(&start, t1 - ta, d, axis);
            if tau < t1 - ta {
                tb = (ta + tau).min(t1);
                (end, stages) = rk4_stages(&start, ta, tb, axis);
            }
        }

        // The energies and the dose over the kept piece, from its stage states: the
        // same sums as a five-component RK4 step, component by component.
        let h = tb - ta;
        let tm = ta + 0.5 * (tb - ta);
        let times = [ta, tm, tm, tb];
        let k: [Vector3<f64>; 4] = std::array::from_fn(|i| {
            let (t, s) = (times[i], stages[i]);
            let r = rates(t, s[0]);
            let p_drive = mech.drive_power(input.drive(mech, blocked, s[1]), s[1]);
            Vector3::new(r.p_bio, p_drive, r.dose)
        });
        let e0 = Vector3::new(y[E_BIO], y[E_DRIVE], y[H_OVER]);
        let e = e0 + (k[0] + (k[1] + k[2]) * 2.0 + k[3]) * (h / 6.0);
        let omega_end = if stopped { 0.0 } else { end[1] };
        let (beta_end, omega_end) = hard_stop(end[0], omega_end, input.beta_min, input.beta_max);
        y = Vector5::new(beta_end, omega_end, e[0], e[1], e[2]);
        t_moving += h;
        ta = tb;
        if tb == t1 {
            break;
        }
    }
    Outcome {
        y,
        stuck: false,
        t_moving,
        pieces,
    }
}

/// The length τ* ∈ (0, `len`] of the RK4 step on `axis` from `start` at which the axis
/// comes to rest on branch `d`, by bisection: lower end lengths with `d · ω > 0`, upper
/// end lengths with `d · ω ≤ 0` (the full `len` is one), until the bracket is at most
/// [`STOP_BRACKET`] or after [`STOP_HALVINGS`] halvings; τ* is the upper end.
fn stop_length(
    start: &Vector2<f64>,
    len: f64,
    d: f64,
    mut axis: impl FnMut(f64, &Vector2<f64>) -> Vector2<f64>,
) -> f64 {
    let (mut lo, mut hi) = (0.0, len);
    for _ in 0..STOP_HALVINGS {
        if hi - lo <= STOP_BRACKET {
            break;
        }
        let mid = lo + 0.5 * (hi - lo);
        // Times do not enter the axis' derivative; the step length is exactly `mid`.
        if d * rk4(start, 0.0, mid, &mut axis)[1] > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// The state after a step of length `h` in which β and ω do not move (a stuck axis, or
/// the fixed mount) and the rates at its start, midpoint and end are `[r0, rm, r1]`:
/// exactly what [`rk4`] computes for the derivative `[0, 0, p_bio, 0, dose]` (the same
/// operations in the same order, component by component), written out so a caller can
/// compute many substeps' stage values first.
#[inline]
pub fn rest_rk4(y0: &Augmented5, h: f64, [r0, rm, r1]: [Rates; 3]) -> Augmented5 {
    // k1 + (k2 + k3)·2 + k4 for k = [0, 0, p, 0, q], then times h/6 and added to y0.
    let rest = (0.0 + (0.0 + 0.0) * 2.0 + 0.0) * (h / 6.0);
    let bio = (r0.p_bio + (rm.p_bio + rm.p_bio) * 2.0 + r1.p_bio) * (h / 6.0);
    let dose = (r0.dose + (rm.dose + rm.dose) * 2.0 + r1.dose) * (h / 6.0);
    Vector5::new(
        y0[BETA] + rest,
        y0[OMEGA] + rest,
        y0[E_BIO] + bio,
        y0[E_DRIVE] + rest,
        y0[H_OVER] + dose,
    )
}

/// One RK4 step from `t0` to `t1` of a mount without dynamics (the fixed mount): β and ω
/// stay put, only E_bio and H_over integrate `rates(t, β)`.
pub fn held_rk4(
    y0: &Augmented5,
    t0: f64,
    t1: f64,
    mut rates: impl FnMut(f64, f64) -> Rates,
) -> Augmented5 {
    rest_piece(y0, t0, t1, y0[BETA], &mut rates)
}

#[cfg(test)]
mod tests;
