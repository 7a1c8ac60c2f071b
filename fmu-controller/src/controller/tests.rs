//! Tests of the control law (MODEL.md §8) on the plain-Rust controller.

use super::*;

/// SplitMix64: small, seeded, deterministic; enough for property loops and noise.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

fn controller(params: ControllerParams) -> Controller {
    Controller::new(params, 0.0)
}

/// Set the inputs and take one sample by stepping exactly one Ts.
fn sample_with(c: &mut Controller, i_av: f64, beta: f64, sun_zenith: f64) {
    c.inputs = ControllerInputs {
        i_av,
        beta,
        sun_zenith,
        i_dif: 0.0,
    };
    let t = c.next_sample_time();
    let n = c.do_step(t, c.params.ts).unwrap();
    assert_eq!(n, 1);
}

/// Parameters with the filter off, so I_f = I_av and the hysteresis is tested directly.
fn unfiltered() -> ControllerParams {
    ControllerParams {
        tau_f: 0.0,
        ..ControllerParams::default()
    }
}

// ---------------------------------------------------------------- before any sample

#[test]
fn outputs_before_the_first_sample_are_neutral() {
    let mut c = Controller::new(ControllerParams::default(), 28800.0);
    c.inputs = ControllerInputs {
        i_av: 800.0,
        beta: 12.0,
        sun_zenith: 40.0,
        i_dif: 0.0,
    };
    c.initialize(28800.0);
    assert_eq!(c.u_cmd(), 0.0);
    assert_eq!(c.mode(), Mode::Tracking);
    assert_eq!(c.switches(), 0);
    assert_eq!((c.beta_ref(), c.i_filt(), c.error()), (0.0, 0.0, 0.0));
    assert_eq!(c.next_sample_time(), 28800.0);
}

#[test]
fn initialize_resets_everything_and_is_idempotent() {
    let fresh = Controller::new(ControllerParams::default(), 100.0);
    let mut c = fresh.clone();
    for k in 0..50 {
        sample_with(&mut c, 900.0, k as f64 * 0.1, 30.0);
    }
    assert_ne!(c, fresh);
    c.inputs = fresh.inputs.clone();
    c.initialize(100.0);
    c.initialize(100.0);
    assert_eq!(c, fresh);
}

#[test]
fn invalid_parameters_never_panic_and_stay_finite() {
    let bad = ControllerParams {
        strategy: Strategy::DualMode as i32,
        i_sat: -10.0,
        di_hys: -5.0,
        k_p: -1.0,
        k_i: 1e300,
        k_d: -3.0,
        ts: 0.0,
        tau_f: -1.0,
        omega_max: -2.0,
        beta_min: 60.0,
        beta_max: 50.0,
        beta_hw: -1.0,
        deadband: f64::NAN,
    };
    let mut c = controller(bad.clone());
    assert!(c.do_step(0.0, 1.0).is_err());
    // With a valid grid but everything else wrong, samples still give finite outputs.
    c.params.ts = 1.0;
    c.initialize(0.0);
    for k in 0..20 {
        sample_with(&mut c, k as f64 * 100.0 - 500.0, 10.0, 30.0);
        assert!(c.u_cmd().is_finite() && c.beta_ref().is_finite() && c.i_filt().is_finite());
    }
    assert!(matches!(
        c.do_step(c.next_sample_time(), f64::INFINITY),
        Err(StepProblem::InvalidStep { .. })
    ));
}

// ---------------------------------------------------------------- 2. filter

#[test]
fn filter_first_sample_initialises() {
    let mut c = controller(ControllerParams::default());
    sample_with(&mut c, 321.0, 0.0, 20.0);
    assert_eq!(c.i_filt(), 321.0);
}

#[test]
fn filter_step_response_follows_the_closed_form() {
    for (ts, tau_f) in [(1.0, 15.0), (0.5, 15.0), (1.0, 3.0)] {
        let mut c = controller(ControllerParams {
            ts,
            tau_f,
            ..ControllerParams::default()
        });
        sample_with(&mut c, 0.0, 0.0, 0.0);
        for n in 1..=100 {
            sample_with(&mut c, 600.0, 0.0, 0.0);
            let expected = 600.0 * (1.0 - (-(n as f64) * ts / tau_f).exp());
            assert!(
                (c.i_filt() - expected).abs() < 1e-9,
                "Ts {ts}, tau_f {tau_f}, n {n}: {} vs {expected}",
                c.i_filt()
            );
        }
    }
}

#[test]
fn filter_time_constant_zero_is_no_filter() {
    let mut c = controller(unfiltered());
    for v in [100.0, 700.0, 3.0, 450.0] {
        sample_with(&mut c, v, 0.0, 0.0);
        assert_eq!(c.i_filt(), v);
    }
}

// ---------------------------------------------------------------- 3. hysteresis

#[test]
fn no_switch_inside_the_band_even_at_its_edges() {
    let mut c = controller(unfiltered());
    // I_sat + ΔI = 470 itself does not switch (strict inequality).
    for v in [300.0, 431.0, 450.0, 469.9, 470.0, 440.0] {
        sample_with(&mut c, v, 0.0, 30.0);
        assert_eq!(c.mode(), Mode::Tracking, "I_f = {v}");
    }
    assert_eq!(c.switches(), 0);
}

#[test]
fn exactly_one_switch_up_and_one_back() {
    let mut c = controller(unfiltered());
    let mut modes = Vec::new();
    // Up through the band, across 470, and back down through it, across 430.
    let profile: Vec<f64> = (0..=60)
        .map(|i| 400.0 + 2.0 * i as f64)
        .chain((0..=60).map(|i| 520.0 - 2.0 * i as f64))
        .collect();
    for &v in &profile {
        sample_with(&mut c, v, 0.0, 30.0);
        modes.push((v, c.mode()));
    }
    assert_eq!(c.switches(), 2);
    for (v, m) in modes.iter().take(61) {
        let want = if *v > 470.0 {
            Mode::Defocusing
        } else {
            Mode::Tracking
        };
        assert_eq!(*m, want, "rising, I_f = {v}");
    }
    for (v, m) in modes.iter().skip(61) {
        let want = if *v < 430.0 {
            Mode::Tracking
        } else {
            Mode::Defocusing
        };
        assert_eq!(*m, want, "falling, I_f = {v}");
    }
}

#[test]
fn noise_inside_the_band_never_switches() {
    for start_high in [false, true] {
        let mut c = controller(unfiltered());
        if start_high {
            sample_with(&mut c, 500.0, 0.0, 30.0);
            assert_eq!(c.mode(), Mode::Defocusing);
        }
        let (mode, switches) = (c.mode(), c.switches());
        let mut rng = Rng(7);
        for _ in 0..10_000 {
            sample_with(&mut c, 450.0 + rng.range(-19.99, 19.99), 0.0, 30.0);
            assert_eq!(c.mode(), mode);
        }
        assert_eq!(c.switches(), switches);
    }
}

#[test]
fn filtered_noise_around_a_clear_crossing_switches_once() {
    // Paper 2.4.5 in miniature: σ = 50 W/m² on a signal that crosses the band once;
    // the 15 s filter and the ±20 W/m² band together give exactly one switch.
    let mut c = controller(ControllerParams::default());
    let mut rng = Rng(42);
    for k in 0..600 {
        let clean = if k < 300 { 380.0 } else { 520.0 };
        // Sum of 12 uniforms − 6: approximately standard normal. The first sample is
        // clean: it initialises the filter, so noise there would pass unfiltered.
        let z: f64 = (0..12).map(|_| rng.unit()).sum::<f64>() - 6.0;
        let z = if k == 0 { 0.0 } else { z };
        sample_with(&mut c, clean + 50.0 * z, 0.0, 30.0);
    }
    assert_eq!(c.switches(), 1);
    assert_eq!(c.mode(), Mode::Defocusing);
}

#[test]
fn tracking_strategy_never_switches() {
    let mut c = controller(ControllerParams {
        strategy: Strategy::Tracking as i32,
        ..unfiltered()
    });
    for i in 0..=200 {
        let v = 1000.0 - (i as f64 - 100.0).abs() * 10.0; // 0 → 1000 → 0
        let zenith = 60.0 - 0.3 * i as f64;
        sample_with(&mut c, v, 0.0, zenith);
        assert_eq!(c.mode(), Mode::Tracking);
        assert_eq!(c.beta_ref(), zenith.clamp(-55.636, 55.636));
    }
    assert_eq!(c.switches(), 0);
}

// ---------------------------------------------------------------- 4. target tilt

#[test]
fn mode_one_targets_the_zenith_clamped() {
    let mut c = controller(unfiltered());
    for zenith in [0.0, 23.5, -40.0, 55.0, 56.0, 80.0, -70.0] {
        sample_with(&mut c, 300.0, 0.0, zenith);
        assert_eq!(c.mode(), Mode::Tracking);
        assert_eq!(c.beta_ref(), zenith.clamp(-55.636, 55.636));
    }
}

#[test]
fn mode_two_targets_zenith_minus_theta_star_clamped() {
    let mut c = controller(unfiltered());
    sample_with(&mut c, 900.0, 0.0, 30.0);
    assert_eq!(c.mode(), Mode::Defocusing);
    // acos(450/900) = 60°.
    assert!((c.beta_ref() - (30.0 - 60.0)).abs() < 1e-12);
    for (i_f, zenith) in [
        (600.0, 10.0),
        (1000.0, 45.0),
        (480.0, -20.0),
        (2000.0, 10.0),
    ] {
        sample_with(&mut c, i_f, 0.0, zenith);
        let theta_star = (450.0_f64 / i_f).acos().to_degrees();
        let want = (zenith - theta_star).clamp(-55.636, 55.636);
        assert!(
            (c.beta_ref() - want).abs() < 1e-12,
            "I_f {i_f}, θz {zenith}"
        );
    }
    // 10° − acos(0.225) = −67°: clamped to beta_min.
    assert_eq!(c.beta_ref(), -55.636);
    // Inside the band but not above I_sat: Mode II persists, β_ref = θ_z.
    sample_with(&mut c, 440.0, 0.0, 30.0);
    assert_eq!(c.mode(), Mode::Defocusing);
    assert_eq!(c.beta_ref(), 30.0);
}

// ---------------------------------------------------------------- 5. PID

fn unsaturated() -> ControllerParams {
    ControllerParams {
        omega_max: 1e3,
        beta_hw: 90.0,
        beta_min: -90.0,
        beta_max: 90.0,
        ..unfiltered()
    }
}

#[test]
fn pid_law_and_no_derivative_kick() {
    let p = unsaturated();
    let (kp, ki, kd) = (p.k_p, p.k_i, p.k_d);
    let mut c = controller(p);
    // First sample: β_prev = β, so no derivative term.
    sample_with(&mut c, 0.0, 10.0, 20.0);
    let mut integral = 10.0;
    assert!((c.u_cmd() - (kp * 10.0 + ki * integral)).abs() < 1e-12);
    // A step of β_ref with β unchanged: the derivative acts on β only, so no kick.
    sample_with(&mut c, 0.0, 10.0, 40.0);
    integral += 30.0;
    assert!((c.u_cmd() - (kp * 30.0 + ki * integral)).abs() < 1e-12);
    assert_eq!(c.error(), 30.0);
    // β moves by 2°: −K_d·Δβ/Ts.
    sample_with(&mut c, 0.0, 12.0, 40.0);
    integral += 28.0;
    let want = kp * 28.0 + ki * integral - kd * 2.0;
    assert!((c.u_cmd() - want).abs() < 1e-12);
}

#[test]
fn integral_freezes_while_saturated_in_the_error_direction_and_resumes() {
    let mut c = controller(ControllerParams {
        beta_hw: 90.0,
        beta_min: -90.0,
        beta_max: 90.0,
        ..unfiltered()
    });
    // e = 40°: K_p·e = 50 deg/s ≫ ω_max, same sign: the integral must not grow.
    for _ in 0..30 {
        sample_with(&mut c, 0.0, 0.0, 40.0);
        assert_eq!(c.state.integral, 0.0);
        assert_eq!(c.u_cmd(), 1.4);
    }
    // Negative side too.
    for _ in 0..5 {
        sample_with(&mut c, 0.0, 0.0, -40.0);
        assert_eq!(c.state.integral, 0.0);
        assert_eq!(c.u_cmd(), -1.4);
    }
    // Close to the target: unsaturated, the integral accumulates e·Ts again.
    sample_with(&mut c, 0.0, -39.5, -40.0);
    sample_with(&mut c, 0.0, -39.5, -40.0);
    assert!((c.state.integral - 2.0 * -0.5).abs() < 1e-12);
    assert!(c.u_cmd().abs() < 1.4);
}

#[test]
fn integral_updates_when_saturated_against_the_error() {
    // e > 0 but a fast rise of β drives u below −ω_max: sign(e) ≠ sign(u), keep the update.
    let mut c = controller(ControllerParams {
        k_d: 10.0,
        ..unsaturated()
    });
    c.params.omega_max = 1.4;
    sample_with(&mut c, 0.0, 0.0, 1.0);
    let before = c.state.integral; // 1.0 (unsaturated: u = 1.25 + 0.05)
    sample_with(&mut c, 0.0, 0.9, 1.0); // e = 0.1, derivative −9 deg/s
    assert!(c.u_cmd() == -1.4);
    assert!((c.state.integral - (before + 0.1)).abs() < 1e-12);
}

#[test]
fn anti_windup_saturates_the_u_computed_with_the_update() {
    // As written in §8: when the update is discarded, u is not recomputed; the value
    // computed with the update is saturated. With K_p·e just below ω_max and
    // K_i·(e·Ts) pushing it over, the output is ω_max and the integral stays 0.
    let mut c = controller(ControllerParams {
        k_p: 1.0,
        k_i: 1.0,
        k_d: 0.0,
        ..unsaturated()
    });
    c.params.omega_max = 1.4;
    sample_with(&mut c, 0.0, 0.0, 1.0); // K_p e = 1.0, with integral 2.0 > 1.4
    assert_eq!(c.state.integral, 0.0);
    assert_eq!(c.u_cmd(), 1.4);
}

// ---------------------------------------------------------------- 6. dead zone

#[test]
fn dead_zone_stops_at_beta_hw() {
    let mut c = controller(ControllerParams {
        beta_min: -70.0,
        beta_max: 70.0,
        ..unfiltered()
    });
    sample_with(&mut c, 0.0, 69.5, 90.0);
    assert!((c.u_cmd() - 0.5).abs() < 1e-12);
    // A fresh start, so the 139° jump of β does not bring in the derivative.
    c.initialize(0.0);
    sample_with(&mut c, 0.0, -69.9, -90.0);
    assert!((c.u_cmd() + 0.1).abs() < 1e-12);
}

#[test]
fn output_bounded_by_slew_rate_and_dead_zone_property() {
    let mut rng = Rng(2024);
    for _ in 0..300 {
        let beta_hw = rng.range(5.0, 90.0);
        let lo = rng.range(-beta_hw, beta_hw);
        let params = ControllerParams {
            strategy: 1 + (rng.next_u64() % 3) as i32,
            i_sat: rng.range(50.0, 900.0),
            di_hys: rng.range(0.0, 60.0),
            k_p: rng.range(0.0, 5.0),
            k_i: rng.range(0.0, 1.0),
            k_d: rng.range(0.0, 2.0),
            ts: rng.range(0.05, 5.0),
            tau_f: rng.range(0.0, 30.0),
            omega_max: rng.range(0.01, 5.0),
            beta_min: lo,
            beta_max: rng.range(lo, beta_hw),
            beta_hw,
            deadband: if rng.unit() < 0.5 {
                0.0
            } else {
                rng.range(0.0, 5.0)
            },
        };
        let mut c = controller(params);
        assert!(c.validate().is_empty(), "{:?}", c.validate());
        for _ in 0..100 {
            // Mostly inside the dead zone, sometimes outside it (a bad encoder reading).
            let beta = rng.range(-1.1 * beta_hw, 1.1 * beta_hw);
            sample_with(
                &mut c,
                rng.range(-100.0, 1400.0),
                beta,
                rng.range(-10.0, 180.0),
            );
            let (u, p) = (c.u_cmd(), &c.params);
            assert!(u.is_finite() && c.beta_ref().is_finite() && c.i_filt().is_finite());
            assert!(u.abs() <= p.omega_max, "u {u} beyond ±{}", p.omega_max);
            assert!(c.beta_ref() >= p.beta_min && c.beta_ref() <= p.beta_max);
            let next = beta + u * p.ts;
            if beta.abs() <= beta_hw {
                assert!(next.abs() <= beta_hw + 1e-9, "β {beta} + u·Ts = {next}");
            } else {
                // Outside: never pushed further out.
                assert!(u * beta <= 0.0, "β {beta}, u {u}");
            }
        }
    }
}

// ---------------------------------------------------------------- sampling

/// Inputs as functions of time that are constant on [5j, 5j + 5): every step size
/// below divides 5 s, so every run sees the same input at each sample.
fn inputs_at(t: f64) -> ControllerInputs {
    let j = ((t - 28800.0) / 5.0 + 1e-6).floor();
    ControllerInputs {
        i_av: 300.0 + 8.0 * j,
        beta: 20.0 + 0.7 * j,
        sun_zenith: 40.0 - 0.5 * j,
        i_dif: 0.0,
    }
}

type Record = Vec<(u64, f64, f64, i32, f64, f64, u32)>;

fn run(h: f64, accumulate: bool) -> Record {
    let t0 = 28800.0;
    let mut c = Controller::new(ControllerParams::default(), t0);
    let mut rec = Vec::new();
    let n = (200.0 / h).round() as u64;
    let mut t = t0;
    for i in 0..n {
        if !accumulate {
            t = t0 + i as f64 * h;
        }
        c.inputs = inputs_at(t);
        c.do_step_observed(t, h, |k, c| {
            rec.push((
                k,
                c.sample_time(k),
                c.u_cmd(),
                c.mode().value(),
                c.beta_ref(),
                c.i_filt(),
                c.switches(),
            ))
        })
        .unwrap();
        t += h;
    }
    rec
}

#[test]
fn step_size_does_not_change_the_sample_sequence() {
    let reference = run(1.0, false);
    assert_eq!(reference.len(), 200);
    assert!(reference.iter().enumerate().all(|(i, r)| r.0 == i as u64));
    // The inputs cross I_sat + ΔI, so this also covers a mode switch.
    assert_eq!(reference.last().unwrap().6, 1);
    for (h, accumulate) in [(0.1, false), (0.1, true), (2.5, false), (2.5, true)] {
        assert_eq!(
            run(h, accumulate),
            reference,
            "h = {h}, accumulated {accumulate}"
        );
    }
}

#[test]
fn samples_at_the_start_of_the_containing_step_and_holds() {
    let mut c = controller(ControllerParams::default());
    // Steps of 0.3 s: sample k falls in the step [0.3i, 0.3i + 0.3) that contains it.
    let mut taken = Vec::new();
    for i in 0..21 {
        let t = 0.3 * i as f64;
        c.inputs.sun_zenith = t; // a different input at every step
        let u_before = c.u_cmd();
        let n = c.do_step(t, 0.3).unwrap();
        if n == 0 {
            assert_eq!(c.u_cmd(), u_before, "held between samples");
        }
        taken.push(n);
    }
    // Samples 0, 1, ..., 6 lie in the steps starting at 0, 0.9, 1.8, 3.0, 3.9, 4.8, 6.0
    // (3 and 6 on a step boundary up to round-off: taken at the step that starts there).
    let with_sample: Vec<usize> = (0..21).filter(|&i| taken[i] == 1).collect();
    assert_eq!(with_sample, vec![0, 3, 6, 10, 13, 16, 20]);
    assert!(taken.iter().all(|&n| n <= 1));
}

#[test]
fn long_steps_take_every_due_sample() {
    let mut c = controller(ControllerParams::default());
    let counts: Vec<u64> = (0..4)
        .map(|i| c.do_step(2.5 * i as f64, 2.5).unwrap())
        .collect();
    // [0, 2.5): 0, 1, 2; [2.5, 5): 3, 4; [5, 7.5): 5, 6, 7; [7.5, 10): 8, 9.
    assert_eq!(counts, vec![3, 2, 3, 2]);
    assert_eq!(c.state.next_k, 10);
}

#[test]
fn round_off_near_a_sample_neither_skips_nor_doubles() {
    let mut c = controller(ControllerParams::default());
    // The master's clock lands a hair before and after sample instants.
    let points = [0.0, 0.999_999_9, 2.000_000_1, 2.999_999_95, 4.0];
    let mut counts = Vec::new();
    for w in points.windows(2) {
        counts.push(c.do_step(w[0], w[1] - w[0]).unwrap());
    }
    // [0, ~1): 0; [~1, ~2): 1; [~2, ~3): 2; [~3, 4): 3.
    assert_eq!(counts, vec![1, 1, 1, 1]);
}

#[test]
fn tunable_change_takes_effect_at_the_next_sample() {
    let mut c = controller(ControllerParams {
        omega_max: 100.0,
        ..unfiltered()
    });
    c.inputs = ControllerInputs {
        i_av: 0.0,
        beta: 0.0,
        sun_zenith: 10.0,
        i_dif: 0.0,
    };
    c.do_step(0.0, 0.5).unwrap(); // samples at 0
    let u0 = c.u_cmd();
    assert!((u0 - (1.25 * 10.0 + 0.05 * 10.0)).abs() < 1e-12);
    c.params.k_p = 2.0;
    c.params.omega_max = 3.0;
    c.do_step(0.5, 0.5).unwrap(); // no sample in [0.5, 1)
    assert_eq!(c.u_cmd(), u0);
    c.do_step(1.0, 0.5).unwrap(); // sample at 1 uses the new K_p and ω_max
    assert_eq!(c.u_cmd(), 3.0);
    c.params.omega_max = 100.0;
    c.do_step(1.5, 0.5).unwrap();
    assert_eq!(c.u_cmd(), 3.0);
    c.do_step(2.0, 0.5).unwrap();
    // Integral: 10 (k = 0) + 0 (k = 1, discarded: saturated) + 10 (k = 2).
    assert!((c.u_cmd() - (2.0 * 10.0 + 0.05 * 20.0)).abs() < 1e-12);
    // I_sat moves the switching threshold at the next sample too.
    c.inputs.i_av = 400.0;
    c.do_step(2.5, 0.5).unwrap();
    c.do_step(3.0, 0.5).unwrap();
    assert_eq!(c.mode(), Mode::Tracking);
    c.params.i_sat = 300.0;
    c.do_step(3.5, 0.5).unwrap();
    assert_eq!(c.mode(), Mode::Tracking);
    c.do_step(4.0, 0.5).unwrap();
    assert_eq!(c.mode(), Mode::Defocusing);
}

#[test]
fn a_copy_continues_identically() {
    // The FMU state is the whole value: a clone taken mid-run must reproduce the rest.
    let mut a = Controller::new(ControllerParams::default(), 28800.0);
    for i in 0..30 {
        a.inputs = inputs_at(28800.0 + i as f64);
        a.do_step(28800.0 + i as f64, 1.0).unwrap();
    }
    let mut b = a.clone();
    for i in 30..100 {
        for c in [&mut a, &mut b] {
            c.inputs = inputs_at(28800.0 + i as f64);
            c.do_step(28800.0 + i as f64, 1.0).unwrap();
        }
        assert_eq!(a, b);
    }
}

// ---------------------------------------------------------------- validation

#[test]
fn defaults_are_valid() {
    assert!(Controller::default().validate().is_empty());
    let p = ControllerParams::default();
    assert_eq!(p.strategy(), Strategy::DualMode);
    assert_eq!(
        (p.i_sat, p.di_hys, p.k_p, p.k_i, p.k_d),
        (450.0, 20.0, 1.25, 0.05, 0.10)
    );
    assert_eq!((p.ts, p.tau_f, p.omega_max), (1.0, 15.0, 1.4));
    assert_eq!((p.beta_min, p.beta_max, p.beta_hw), (-55.636, 55.636, 70.0));
}

#[test]
fn validation_reports_every_problem_with_name_and_value() {
    let c = controller(ControllerParams {
        strategy: 4,
        i_sat: 0.0,
        di_hys: -1.0,
        k_p: -0.5,
        k_i: f64::NAN,
        k_d: -2.0,
        ts: 0.0,
        tau_f: -3.0,
        omega_max: -1.4,
        beta_min: 10.0,
        beta_max: 5.0,
        beta_hw: 95.0,
        deadband: -1.0,
    });
    let problems = c.validate();
    let found: Vec<(&str, &str)> = problems
        .iter()
        .map(|p| (p.variable, p.value.as_str()))
        .collect();
    for want in [
        ("strategy", "4"),
        ("deadband", "-1"),
        ("I_sat", "0"),
        ("dI_hys", "-1"),
        ("K_p", "-0.5"),
        ("K_i", "NaN"),
        ("K_d", "-2"),
        ("Ts", "0"),
        ("tau_f", "-3"),
        ("omega_max", "-1.4"),
        ("beta_min", "10"),
        ("beta_hw", "95"),
    ] {
        assert!(found.contains(&want), "{want:?} not in {problems:#?}");
    }
    let order = problems.iter().find(|p| p.variable == "beta_min").unwrap();
    assert!(order.reason.contains("beta_max = 5"), "{}", order.reason);
    assert!(problems.iter().all(|p| !p.reason.is_empty()));
}

#[test]
fn target_clamp_must_lie_inside_the_dead_zone() {
    let c = controller(ControllerParams {
        beta_hw: 50.0,
        ..ControllerParams::default()
    });
    let problems = c.validate();
    assert_eq!(problems.len(), 2, "{problems:#?}");
    assert!(
        problems
            .iter()
            .any(|p| p.variable == "beta_min" && p.value == "-55.636")
    );
    assert!(
        problems
            .iter()
            .any(|p| p.variable == "beta_max" && p.value == "55.636")
    );
    assert!(problems[0].reason.contains("beta_hw = ±50"));
    // An invalid strategy is one problem; a valid one clears it.
    let mut c = Controller::default();
    c.params.strategy = 0;
    assert_eq!(c.validate().len(), 1);
    c.params.strategy = 2;
    assert_eq!(c.params.strategy(), Strategy::Tracking);
    assert!(c.validate().is_empty());
}

// ---------------------------------------------------------------- performance

/// `cargo test --release -p fmu-controller -- --ignored --nocapture cost_per_sample`
#[test]
#[ignore = "timing; run in release"]
fn cost_per_sample() {
    let mut c = Controller::new(ControllerParams::default(), 0.0);
    let n = 10_000_000u64;
    let start = std::time::Instant::now();
    for i in 0..n {
        // Alternate across the band so both modes (and acos) are exercised.
        c.inputs.i_av = if (i / 1000) % 2 == 0 { 900.0 } else { 100.0 };
        c.inputs.beta = (i % 100) as f64 * 0.1;
        c.inputs.sun_zenith = 30.0;
        c.do_step(i as f64, 1.0).unwrap();
    }
    let ns = start.elapsed().as_nanos() as f64 / n as f64;
    println!("{ns:.1} ns per sample (do_step with one sample)");
    std::hint::black_box(&c);
}

// ---------------------------------------------------------------- diffuse input (§8)

#[test]
fn mode_ii_target_attenuates_only_the_beam_share() {
    // In Mode II with I_f = 800 W/m² of which I_dif = 150 W/m² diffuse, the beam share
    // b = 650 must be cut to I_sat − I_dif = 300: θ* = acos(300 / 650).
    let run = |i_dif: f64| {
        let mut c = controller(unfiltered());
        c.inputs = ControllerInputs {
            i_av: 800.0,
            beta: 30.0,
            sun_zenith: 40.0,
            i_dif,
        };
        let t = c.next_sample_time();
        c.do_step(t, c.params.ts).unwrap();
        (c.mode(), c.beta_ref())
    };
    let (mode, beta_ref) = run(150.0);
    assert_eq!(mode, Mode::Defocusing);
    let expect = 40.0 - (300.0f64 / 650.0).acos().to_degrees();
    assert!((beta_ref - expect).abs() < 1e-12, "{beta_ref} vs {expect}");
    // I_dif = 0 is eq. 13 bit for bit.
    let (_, clear) = run(0.0);
    assert_eq!(
        clear.to_bits(),
        (40.0 - (450.0f64 / 800.0).acos().to_degrees()).to_bits()
    );
    // Diffuse alone above I_sat: the beam is turned away entirely, θ* = 90°.
    let (_, away) = run(500.0);
    assert_eq!(away, 40.0 - 90.0);
    // No beam share at all (I_dif ≥ I_f): nothing to attenuate, the target is the sun.
    let (_, sun) = run(800.0);
    assert_eq!(sun, 40.0);
}

// ------------------------------------------------- strategy 3 (§8.2) and deadband (§8.3)

/// I_eff on a tracker tilt β (§3) from beam B = ξ·DNI and sky D_h.
fn i_eff_at(beam: f64, d_h: f64, theta_z: f64, beta: f64) -> f64 {
    beam * (theta_z - beta).to_radians().cos().max(0.0)
        + d_h * (1.0 + beta.to_radians().cos()) / 2.0
}

#[test]
fn optimum_is_the_brute_force_maximum_of_the_optics() {
    let mut rng = Rng(22);
    for _ in 0..500 {
        let (beam, d_h, theta_z) = (
            rng.range(0.0, 1000.0),
            rng.range(0.0, 400.0),
            rng.range(0.0, 89.0),
        );
        // What the plant's sensor shows: beam plus the diffuse on a sun-facing plane.
        let i_dif = d_h * (1.0 + theta_z.to_radians().cos()) / 2.0;
        let o = Optimum::of(beam + i_dif, i_dif, theta_z);
        let best = (0..=18_000)
            .map(|k| -90.0 + k as f64 * 0.01)
            .map(|b| i_eff_at(beam, d_h, theta_z, b))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            (o.i_max - best).abs() < 1e-6 * best.max(1.0),
            "{o:?} vs {best}"
        );
        let at_opt = i_eff_at(beam, d_h, theta_z, o.beta_opt);
        assert!(
            (at_opt - o.i_max).abs() < 1e-9 * best.max(1.0),
            "{o:?}: {at_opt}"
        );
        assert!(o.beta_opt >= -1e-9 && o.beta_opt <= theta_z + 1e-9, "{o:?}");
    }
    // No beam: stow flat. No light: the paper's target.
    assert_eq!(Optimum::of(100.0, 100.0, 40.0).beta_opt, 0.0);
    assert_eq!(Optimum::of(0.0, 0.0, 40.0).beta_opt, 40.0);
}

fn strategy(n: i32) -> ControllerParams {
    ControllerParams {
        strategy: n,
        ..ControllerParams::default()
    }
}

/// Run a controller over `n` samples of a clear-sky-like day without diffuse light.
fn clear_run(params: ControllerParams) -> Vec<(f64, i32, f64, u32)> {
    let mut c = controller(params);
    let mut beta = 30.0;
    (0..36_000)
        .map(|k| {
            let t = k as f64;
            let theta_z = 80.0 - 70.0 * (std::f64::consts::PI * t / 36_000.0).sin();
            let i_av = 1000.0 * theta_z.to_radians().cos().max(0.0);
            c.inputs = ControllerInputs {
                i_av,
                beta,
                sun_zenith: theta_z,
                i_dif: 0.0,
            };
            c.do_step(t, 1.0).unwrap();
            beta += 0.5 * c.u_cmd();
            (c.u_cmd(), c.mode().value(), c.beta_ref(), c.switches())
        })
        .collect()
}

#[test]
fn strategy_three_without_diffuse_light_is_strategy_one() {
    let (one, three) = (clear_run(strategy(1)), clear_run(strategy(3)));
    assert!(one.last().unwrap().3 >= 2, "the run must switch");
    for (k, (a, b)) in one.iter().zip(&three).enumerate() {
        assert_eq!((a.1, a.3), (b.1, b.3), "mode/switches at sample {k}");
        assert!((a.0 - b.0).abs() <= 1e-9, "u at {k}: {} vs {}", a.0, b.0);
        assert!(
            (a.2 - b.2).abs() <= 1e-9,
            "beta_ref at {k}: {} vs {}",
            a.2,
            b.2
        );
    }
}

#[test]
fn strategy_three_defocuses_to_exactly_i_sat_with_diffuse_light() {
    let (beam, d_h, theta_z): (f64, f64, f64) = (600.0, 250.0, 60.0);
    let i_dif = d_h * (1.0 + theta_z.to_radians().cos()) / 2.0;
    for (s, exact) in [(3, true), (1, false)] {
        let mut c = controller(ControllerParams {
            tau_f: 0.0,
            ..strategy(s)
        });
        c.inputs = ControllerInputs {
            i_av: beam + i_dif,
            beta: 0.0,
            sun_zenith: theta_z,
            i_dif,
        };
        c.do_step(0.0, 1.0).unwrap();
        assert_eq!(c.mode(), Mode::Defocusing);
        let got = i_eff_at(beam, d_h, theta_z, c.beta_ref());
        if exact {
            assert!((got - 450.0).abs() < 1e-9, "strategy 3 gives {got}");
            assert!(c.beta_ref() < theta_z, "toward the horizontal");
        } else {
            assert!((got - 450.0).abs() > 5.0, "strategy 1 gives {got}");
        }
    }
}

#[test]
fn strategy_three_stows_flat_under_overcast() {
    let mut c = controller(strategy(3));
    for k in 0..10 {
        c.inputs = ControllerInputs {
            i_av: 120.0,
            beta: 20.0,
            sun_zenith: 50.0,
            i_dif: 120.0,
        };
        c.do_step(k as f64, 1.0).unwrap();
        assert_eq!(c.beta_ref(), 0.0);
        assert_eq!(c.beta_opt(), 0.0);
        assert!(c.u_cmd() < 0.0, "moves toward flat");
    }
}

#[test]
fn deadband_holds_the_axis_and_freezes_the_integral() {
    let mut c = controller(ControllerParams {
        deadband: 2.0,
        omega_max: 100.0,
        ..unfiltered()
    });
    sample_with(&mut c, 300.0, 39.0, 40.0);
    assert_eq!(c.u_cmd(), 0.0, "|e| = 1 < 2: held");
    assert_eq!(c.state.integral, 0.0);
    assert_eq!(c.error(), 1.0);
    sample_with(&mut c, 300.0, 37.5, 40.0);
    assert!(c.u_cmd() > 0.0, "|e| = 2.5: moves");
    assert_eq!(c.state.integral, 2.5);
    // The derivative starts from the held β: no kick from the held samples.
    let mut d = controller(ControllerParams {
        deadband: 2.0,
        ..unfiltered()
    });
    sample_with(&mut d, 300.0, 39.0, 40.0);
    sample_with(&mut d, 300.0, 39.0, 43.0);
    assert_eq!(d.u_cmd(), 1.4, "P + I saturated, no derivative term");
    let mut e = controller(ControllerParams {
        deadband: 2.0,
        omega_max: 100.0,
        ..unfiltered()
    });
    sample_with(&mut e, 300.0, 39.0, 40.0);
    sample_with(&mut e, 300.0, 39.0, 43.0);
    let expected = 1.25 * 4.0 + 0.05 * 4.0;
    assert!((e.u_cmd() - expected).abs() < 1e-12, "{}", e.u_cmd());
}

/// FNV-1a over the bits of every sample's u_cmd, mode, beta_ref and switches of
/// [`clear_run`].
fn fingerprint(run: &[(f64, i32, f64, u32)]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &(u, mode, beta_ref, switches) in run {
        let words = [
            u.to_bits(),
            mode as u64,
            beta_ref.to_bits(),
            u64::from(switches),
        ];
        for b in words.iter().flat_map(|w| w.to_le_bytes()) {
            hash = (hash ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    hash
}

#[test]
fn deadband_zero_changes_nothing() {
    // Pinned with the controller before strategy 3 and the deadband existed (computed
    // with that version's code): the default PID gives the same bits at every sample.
    let run = clear_run(ControllerParams::default());
    assert_eq!(run.last().unwrap().3, 2, "two switches");
    assert_eq!(fingerprint(&run), PRE_DEADBAND_FINGERPRINT);
}

const PRE_DEADBAND_FINGERPRINT: u64 = 8_467_165_606_710_575_419;

#[test]
fn strategy_three_reads_the_filters_residue_after_dark_as_no_light() {
    let mut c = controller(strategy(3));
    // Dusk under a diffuse sky, then hours of darkness with the sun below the horizon.
    for k in 0..20_000 {
        let lit = k < 100;
        c.inputs = ControllerInputs {
            i_av: if lit { 80.0 } else { 0.0 },
            beta: 0.0,
            sun_zenith: 100.0,
            i_dif: if lit { 80.0 } else { 0.0 },
        };
        c.do_step(k as f64, 1.0).unwrap();
    }
    // The filters never reach 0 (a subnormal times a rounds back to itself) ...
    assert!(
        c.state.i_df > 0.0 && c.state.i_df < 1e-300,
        "{}",
        c.state.i_df
    );
    // ... yet that is darkness: the Mode I target, clamped, as strategy 1 has it.
    assert_eq!(c.beta_opt(), 100.0);
    assert_eq!(c.beta_ref(), 55.636);
}
