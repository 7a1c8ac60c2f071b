//! Time slicing into RK4 substeps aligned to `startTime + k·h` (MODEL.md §6) and the
//! substep itself: blocks of substeps whose optics are computed together, the rest
//! block, the dark substep, and the plain path the tests hold them to.

use fmu_export::substeps::SubstepGrid;
use nalgebra::Vector5;
use serde::{Deserialize, Serialize};

use crate::physics::dynamics::{self, Augmented5, Rates, SubstepInput};
use crate::physics::irradiance::external_dni;

use super::optics::{DarkFixedPoint, Light, Optics, bio_response, optics_at};
use super::params::{Derived, StandbyMode};
use super::{MountType, Plant, SkySource};

/// The integrated state (everything that determines the future besides parameters
/// and inputs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct State {
    /// Current time, s.
    pub(super) time: f64,
    pub(super) beta: f64,
    pub(super) omega: f64,
    pub(super) e_bio: f64,
    pub(super) e_drive: f64,
    pub(super) t_over: f64,
    pub(super) t_moving: f64,
    pub(super) t_over_band: f64,
    /// H_over, J/m² (the fifth RK4 state).
    pub(super) h_over: f64,
    /// Standby energy, J, accumulated substep by substep under `mech.standby_mode = 2`
    /// (under 1 it is P_standby times the run length, under 3 P_standby·t_awake +
    /// P_sleep·(run − t_awake), both computed where they are read).
    pub(super) e_standby: f64,
    /// Time drawing P_standby, s, accumulated under `mech.standby_mode` 2 (sun up) and
    /// 3 (awake); under 1 it is the run length, computed where it is read.
    pub(super) t_awake: f64,
    /// Under `mech.standby_mode = 3`: the last substep start with u_cmd ≠ 0 or ω ≠ 0
    /// (startTime before any), s. The electronics are awake up to `mech.sleep_delay`
    /// after it.
    pub(super) last_active: f64,
}

impl State {
    /// Every field, as bits.
    pub(super) fn bits(&self) -> [u64; 12] {
        [
            self.time,
            self.beta,
            self.omega,
            self.e_bio,
            self.e_drive,
            self.t_over,
            self.t_moving,
            self.t_over_band,
            self.h_over,
            self.e_standby,
            self.t_awake,
            self.last_active,
        ]
        .map(f64::to_bits)
    }

    /// Equal bit for bit (unlike `==`, which equates ±0 and never NaN).
    pub(super) fn same_bits(&self, o: &Self) -> bool {
        // OR of the XORs rather than `==` on the arrays, which is a memcmp call.
        let (a, b) = (self.bits(), o.bits());
        a.iter().zip(&b).fold(0, |acc, (x, y)| acc | (x ^ y)) == 0
    }
}

/// Substeps per block of [`Plant::run_block`]: 10 stage times at once is where the
/// overlap of their libm calls stops paying, and 1 s communication steps (10
/// substeps) split into two whole blocks.
pub(super) const BLOCK: usize = 5;

/// How [`Plant::step_along`] computes: the production path, or the plain one the tests
/// hold it to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Path {
    /// Blocks of substeps with their optics computed together, rest blocks, the dark
    /// window.
    Fast,
    /// One substep at a time with its own stage optics.
    #[cfg_attr(not(test), allow(dead_code))]
    Plain,
}

impl Plant {
    /// Advance from `t` to `t + dt` with the inputs held; on return the outputs are
    /// those of `t + dt`.
    ///
    /// Substep boundaries are the grid `startTime + k·h` (computed from k, never by
    /// accumulating) plus the communication points: a step that ends off the grid ends
    /// with one shorter substep, and the next step starts by completing it. Steps that
    /// are multiples of h therefore give bit-identical trajectories however the master
    /// slices time.
    pub fn do_step(&mut self, t: f64, dt: f64) {
        self.step_along(t, dt, Path::Fast);
    }

    /// [`Plant::do_step`] along the plain path: one substep at a time, each with its own
    /// three stage optics, no dark window. The fast path must give its bits.
    #[cfg(test)]
    pub(crate) fn do_step_plain(&mut self, t: f64, dt: f64) {
        self.step_along(t, dt, Path::Plain);
    }

    fn step_along(&mut self, t: f64, dt: f64, path: Path) {
        let sane = dt > 0.0 && t.is_finite() && dt.is_finite();
        if !sane {
            return;
        }
        // The inputs may have changed since the last step.
        self.dark_fixed_point = None;
        let (start, h) = (self.derived.start_time, self.derived.h);
        let valid_h = h > 0.0 && h.is_finite();
        if !valid_h {
            // Only reachable with a parameter set validation rejects: one substep.
            self.run_block(&[t, t + dt], path);
            self.state.time = t + dt;
            self.update_outputs();
            return;
        }
        let mut substeps = SubstepGrid::new(start, h).substeps(t, dt);

        // The substep boundaries go into blocks of up to `block` substeps; each block
        // computes the optics of all its stage times together (see `run_block`).
        let block = if path == Path::Plain { 1 } else { BLOCK };
        let mut bounds = [0.0; BLOCK + 1];
        bounds[0] = substeps.current();
        let mut n = 0;
        for t1 in substeps.by_ref() {
            n += 1;
            bounds[n] = t1;
            if n == block {
                self.run_block(&bounds[..=n], path);
                bounds[0] = t1;
                n = 0;
            }
        }
        if n > 0 {
            self.run_block(&bounds[..=n], path);
        }
        self.state.time = substeps.current();
        self.update_outputs();
    }

    /// The consecutive substeps `[b[0], b[1]], [b[1], b[2]], …` (at most [`BLOCK`]).
    ///
    /// The optics are a function of time alone, so those of every stage time of the
    /// block (each substep's midpoint and end; its start is the previous end) are
    /// computed first, lane by lane, which lets the CPU overlap their libm calls
    /// ([`SunPosition::at_many`]); then the substeps run in order. Where the block has
    /// no beam (the day's certified dark window, [`Day::dark`], or DNI = 0 from the
    /// input) no optics are computed at all: without diffuse light either its substeps
    /// are dark, else every stage sees the same diffuse I_eff at a resting tilt. All
    /// give the bits of the plain path, substep by substep with its three stage optics
    /// (`Path::Plain`, which the tests compare against).
    fn run_block(&mut self, b: &[f64], path: Path) {
        let n = b.len() - 1;
        let dni_ext =
            (self.derived.source == SkySource::Input).then(|| external_dni(self.inputs.dni_in));
        if self.derived.standby_mode == StandbyMode::SunUp {
            // §7: the electronics draw standby power only while the sun is up, counted
            // like t_over from the condition at each substep's start. The same sums in
            // the same order as substep by substep, kept in locals and the day looked
            // up once where the block's starts all lie in it (they increase).
            let (p, tracker) = (
                self.derived.p_standby,
                self.derived.mount == MountType::Tracker,
            );
            let (mut e, mut awake) = (self.state.e_standby, self.state.t_awake);
            self.day_clock(b[0]);
            let one_day = b[n - 1] < self.day.t_end;
            for i in 0..n {
                if !one_day {
                    self.day_clock(b[i]);
                }
                if self.day.sun_up(b[i]) {
                    e += p * (b[i + 1] - b[i]);
                    if tracker {
                        awake += b[i + 1] - b[i];
                    }
                }
            }
            (self.state.e_standby, self.state.t_awake) = (e, awake);
        }
        // Diffuse light reaches the array even where the beam is shaded off.
        let no_diffuse = self.derived.diffuse_factor * self.inputs.dhi_in == 0.0;
        // No beam: DNI = 0 from the input, or the whole block in the dark window.
        let mut beamless = false;
        if path == Path::Fast {
            self.day_clock(b[0]);
            beamless = dni_ext == Some(0.0) || self.day.dark(b[0], b[n]);
            if beamless && no_diffuse {
                for i in 0..n {
                    self.dark_substep(b[i], b[i + 1]);
                }
                self.end_optics = None;
                return;
            }
        }
        // stage = [start of the block, mid 0, end 0, mid 1, end 1, …]: substep i reads
        // its start, midpoint and end optics at stage[2i..2i + 3], in place.
        let mut times = [0.0; 2 * BLOCK];
        for i in 0..n {
            let (t0, t1) = (b[i], b[i + 1]);
            // The same midpoint as the plain path computes.
            times[2 * i] = t0 + 0.5 * (t1 - t0);
            times[2 * i + 1] = t1;
        }
        let mut stage = [Optics::ZERO; 2 * BLOCK + 1];
        if beamless {
            // Diffuse light only: a stage reads its optics only through the beam ξ·DNI,
            // which is +0 at every stage whatever the sun (ξ·0 with ξ > 0, or ξ = 0),
            // as it is for these stand-ins with ξ = 0. No sun is computed.
            stage[0].t = b[0];
            for (o, &t) in stage[1..].iter_mut().zip(&times[..2 * n]) {
                o.t = t;
            }
        } else {
            stage[0] = match self.end_optics {
                Some(o) if o.t == b[0] => o,
                _ => self.optics(b[0]),
            };
            self.optics_many(&times[..2 * n], &mut stage[1..]);
        }
        let d = &self.derived;
        let at_rest = path == Path::Fast
            && match d.mount {
                MountType::Fixed => true,
                MountType::Tracker => {
                    let input = self.substep_input();
                    (d.stiction).stuck_at(&d.mech, self.state.beta, self.state.omega, &input)
                }
            };
        if at_rest {
            self.rest_block(b, &stage[..=2 * n], dni_ext, beamless);
        } else {
            for i in 0..n {
                self.substep_with(b[i], b[i + 1], Some(&stage[2 * i..2 * i + 3]));
            }
        }
        // The stand-ins have no sun for the outputs: they compute their own.
        self.end_optics = (!beamless).then_some(stage[2 * n]);
    }

    /// The substeps of a block in which the axis does not move: stuck at the block's
    /// start (and so, with held inputs, throughout: a stuck substep leaves β and ω), or
    /// the fixed mount. Only E_bio integrates, P_bio at the stage times and the one tilt
    /// β, so the stage values are computed first, lane by lane like the optics (their
    /// exponentials overlap), then the RK4 sums in order with
    /// [`dynamics::rest_rk4`], which is the plain path's stuck RK4 written out.
    ///
    /// `beamless`: no stage has a beam, so every stage has the same I_eff (the diffuse
    /// light on the one tilt β), computed once.
    fn rest_block(&mut self, b: &[f64], stage: &[Optics], dni_ext: Option<f64>, beamless: bool) {
        let n = b.len() - 1;
        let d = &self.derived;
        let diffuse = d.diffuse_factor * self.inputs.dhi_in;
        let light = |o: &Optics| Light {
            beam: o.beam(dni_ext),
            diffuse,
        };
        // The plain path's tilt after a stuck substep is β + 0, which is β up to the
        // sign of a zero, and that sign cannot change I_eff where there is a beam
        // (sin α > 0 there, so sin α cos β + cos α sin β = sin α for β = ±0).
        let beta = self.state.beta;
        let (mut i_eff, mut f) = ([0.0; 2 * BLOCK + 1], [0.0; 2 * BLOCK + 1]);
        // The block's start is the previous end: usually in the memo.
        let o = &stage[0];
        (i_eff[0], f[0]) = self.memo.eval(o, light(o), beta, d);
        if beamless {
            // I_eff and f_bio are pure functions of (beam = +0, diffuse, β): the same
            // bits at every stage.
            i_eff = [i_eff[0]; 2 * BLOCK + 1];
            f = [f[0]; 2 * BLOCK + 1];
        } else {
            for (i, o) in i_eff.iter_mut().zip(stage).skip(1) {
                *i = self.memo.irradiance(o, light(o), beta, d);
            }
            for (f, &i) in f.iter_mut().zip(&i_eff).take(stage.len()).skip(1) {
                *f = bio_response(i, d.bio.i_sat);
            }
        }
        let mut r = [Rates::default(); 2 * BLOCK + 1];
        for ((r, &f), &i) in r.iter_mut().zip(&f).zip(&i_eff) {
            *r = rates(d, self.inputs.bio_scale, i, f);
        }
        let s = &mut self.state;
        let mut y = s.augmented();
        // At rest ω = 0 at every substep start, so only the held u_cmd can wake it.
        let active = self.inputs.u_cmd != 0.0;
        for i in 0..n {
            let hs = b[i + 1] - b[i];
            y = dynamics::rest_rk4(&y, hs, [r[2 * i], r[2 * i + 1], r[2 * i + 2]]);
            s.count_exposure(d, i_eff[2 * i], hs);
            s.count_awake(d, active, b[i], hs);
        }
        s.set_augmented(&y);
        // The end stage, as the plain path leaves it, for the outputs and the next block.
        let o = &stage[2 * n];
        self.memo
            .remember((o.t, light(o).beam, diffuse, beta), i_eff[2 * n], f[2 * n]);
    }

    /// The held inputs and limits of a substep of the tracker.
    fn substep_input(&self) -> SubstepInput {
        SubstepInput {
            u: self.inputs.u_cmd,
            tau_ext: self.inputs.tau_ext,
            beta_min: self.derived.beta_min,
            beta_max: self.derived.beta_max,
        }
    }

    /// A substep in the certified dark (no optics). Such a substep is a pure function
    /// of the state, the held inputs and its length; once one has mapped the state onto
    /// itself bit for bit (a stuck axis: ω = 0, β held, the energies gain +0), the next
    /// one of the same length would do the same, so it is skipped: a night at rest then
    /// costs nothing per substep.
    fn dark_substep(&mut self, t0: f64, t1: f64) {
        let hs = (t1 - t0).to_bits();
        let known = (self.dark_fixed_point.as_ref()).filter(|f| f.state.same_bits(&self.state));
        if known.is_some_and(|f| f.lengths.contains(&hs)) {
            return;
        }
        let same_state = known.is_some();
        let before = self.state.clone();
        self.substep_with(t0, t1, None);
        if !before.same_bits(&self.state) {
            self.dark_fixed_point = None;
        } else if let (true, Some(f)) = (same_state, self.dark_fixed_point.as_mut()) {
            // Another length of the grid (t1 − t0 varies in its last bits along it).
            f.lengths[f.next] = hs;
            f.next = (f.next + 1) % f.lengths.len();
        } else {
            self.dark_fixed_point = Some(DarkFixedPoint {
                state: before,
                lengths: [hs; 4],
                next: 1,
            });
        }
    }

    /// One substep from `t0` to `t1` (§6, §7), with the optics at its start, midpoint
    /// and end, or `None` where they are certainly dark (every stage then has
    /// I_eff = 0 and f_bio = 0, which is what the optics would give). The event-located
    /// rule can ask for stage times inside the substep; their optics are computed here.
    fn substep_with(&mut self, t0: f64, t1: f64, optics: Option<&[Optics]>) {
        let hs = t1 - t0;
        let d = &self.derived;
        let inputs = &self.inputs;
        let memo = &mut self.memo;
        let (day, sky) = (&self.day, &self.params.sky);
        let dni_ext = (d.source == SkySource::Input).then(|| external_dni(inputs.dni_in));
        let tracker = d.mount == MountType::Tracker;
        let diffuse = d.diffuse_factor * inputs.dhi_in;
        let light = |o: &Optics| Light {
            beam: o.beam(dni_ext),
            diffuse,
        };

        // §7: a substep's exposure counts from the condition at its start, which is the
        // first stage the rule asks for.
        let mut i_eff_start = None;
        let rates_at = |t: f64, beta: f64| -> Rates {
            let (i, f) = match optics {
                Some(stages) => match stages.iter().find(|o| o.t == t) {
                    Some(o) => memo.eval(o, light(o), beta, d),
                    None => {
                        let o = optics_at(day, d, sky, t);
                        memo.eval(&o, light(&o), beta, d)
                    }
                },
                None => (0.0, 0.0),
            };
            i_eff_start.get_or_insert(i);
            rates(d, inputs.bio_scale, i, f)
        };

        let y0 = self.state.augmented();
        let (y, t_moving) = if tracker {
            let input = SubstepInput {
                u: inputs.u_cmd,
                tau_ext: inputs.tau_ext,
                beta_min: d.beta_min,
                beta_max: d.beta_max,
            };
            let out = d.stiction.substep(&d.mech, &y0, t0, t1, &input, rates_at);
            (out.y, out.t_moving)
        } else {
            // Fixed mount: no dynamics, only the biological energy and the dose integrate.
            (dynamics::held_rk4(&y0, t0, t1, rates_at), 0.0)
        };

        let s = &mut self.state;
        // §7: awake from the condition at the substep's start (ω before the substep).
        let active = tracker && (inputs.u_cmd != 0.0 || y0[dynamics::OMEGA] != 0.0);
        s.count_awake(d, active, t0, hs);
        s.set_augmented(&y);
        s.count_exposure(d, i_eff_start.unwrap_or(0.0), hs);
        s.t_moving += t_moving;
    }
}

impl State {
    /// `[β, ω, E_bio, E_drive, H_over]`, what one RK4 substep advances.
    fn augmented(&self) -> Augmented5 {
        Vector5::new(self.beta, self.omega, self.e_bio, self.e_drive, self.h_over)
    }

    fn set_augmented(&mut self, y: &Augmented5) {
        self.beta = y[dynamics::BETA];
        self.omega = y[dynamics::OMEGA];
        self.e_bio = y[dynamics::E_BIO];
        self.e_drive = y[dynamics::E_DRIVE];
        self.h_over = y[dynamics::H_OVER];
    }

    /// §7, `mech.standby_mode = 3`: a substep starting at `t0` is awake when it is
    /// `active` (u_cmd ≠ 0 or ω ≠ 0 there) or less than `mech.sleep_delay` after the last
    /// active start (startTime before any); counted like t_over from the condition at its start. A tracker only
    /// (the fixed mount has no electronics). Later pieces of the same substep start at
    /// rest or with the same held u_cmd, so the substep start decides alone.
    #[inline]
    fn count_awake(&mut self, d: &Derived, active: bool, t0: f64, hs: f64) {
        if d.standby_mode != StandbyMode::SleepWhenIdle || d.mount != MountType::Tracker {
            return;
        }
        if active {
            self.last_active = t0;
        }
        if active || t0 - self.last_active < d.sleep_delay {
            self.t_awake += hs;
        }
    }

    /// §7: a substep of length `hs` counts as over-saturated (and beyond the band) when
    /// the condition holds at its start, where I_eff was `i_eff`.
    fn count_exposure(&mut self, d: &Derived, i_eff: f64, hs: f64) {
        if i_eff > d.bio.i_sat {
            self.t_over += hs;
        }
        if i_eff > d.i_band {
            self.t_over_band += hs;
        }
    }
}

/// The rates a stage contributes (§6, §7): P_bio for E_bio and `max(0, I_eff − I_sat)`
/// for the dose H_over, from I_eff and f_bio at that stage.
#[inline]
fn rates(d: &Derived, bio_scale: f64, i_eff: f64, f_bio: f64) -> Rates {
    Rates {
        p_bio: d.bio.power(bio_scale, f_bio),
        dose: (i_eff - d.bio.i_sat).max(0.0),
    }
}
