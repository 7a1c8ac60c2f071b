//! Tests of the composed plant: the paper's Baseline A, energy bookkeeping, time
//! slicing, robustness by day and night, validation.

use super::optics::Dark;
use super::*;

fn fixed() -> Plant {
    let mut p = Plant::new({
        let mut p = PlantParams::default();
        p.mount.kind = MountType::Fixed as i32;
        p
    });
    p.initialize(28_800.0);
    p
}

/// Step from the current time to `stop` in steps of `dt` (times computed from the
/// step index, as FMPy does).
fn run_to(p: &mut Plant, stop: f64, dt: f64) {
    let t0 = p.time();
    let n = ((stop - t0) / dt).round() as i64;
    for i in 0..n {
        let t = t0 + i as f64 * dt;
        let t1 = if i + 1 == n {
            stop
        } else {
            t0 + (i + 1) as f64 * dt
        };
        p.do_step(t, t1 - t);
    }
}

#[test]
fn baseline_a_design_day() {
    let mut p = fixed();
    run_to(&mut p, 64_800.0, 0.1);
    let o = p.outputs();
    let e_net_kj = o.e_net / 1000.0;
    let t_over_h = o.t_over / 3600.0;
    eprintln!(
        "Baseline A: E_net = {e_net_kj:.2} kJ ({:?} J), t_over = {t_over_h:.4} h ({} s)",
        o.e_net, o.t_over
    );
    assert!(
        (e_net_kj - 1393.7).abs() <= 0.005 * 1393.7,
        "E_net = {e_net_kj} kJ"
    );
    assert!((t_over_h - 4.24).abs() <= 0.05, "t_over = {t_over_h} h");
}

fn tracker() -> Plant {
    let mut p = Plant::default();
    p.initialize(28_800.0);
    p
}

/// A sampled P controller toward the (clamped) zenith, like Mode I of MODEL.md §8
/// without the filter and integral: enough to make the axis stick and slip.
fn track(o: &PlantOutputs) -> f64 {
    let target = clamp(o.sun_zenith, o.beta_min, o.beta_max);
    clamp(1.25 * (target - o.beta), -1.4, 1.4)
}

/// Run from the current time to `stop` in steps of `dt`, updating `u_cmd` from the
/// outputs every `ts` seconds (at the communication point that starts a sample), and
/// calling `each` after every step.
fn run_controlled(p: &mut Plant, stop: f64, dt: f64, ts: f64, mut each: impl FnMut(&Plant)) {
    let t0 = p.time();
    // The last step may be shorter (0.37 s does not divide the day).
    let n = ((stop - t0) / dt - 1e-9).ceil() as i64;
    let per = (ts / dt).round() as i64;
    for i in 0..n {
        let t = t0 + i as f64 * dt;
        if i % per == 0 {
            p.inputs.u_cmd = track(p.outputs());
        }
        let t1 = if i + 1 == n {
            stop
        } else {
            t0 + (i + 1) as f64 * dt
        };
        p.do_step(t, t1 - t);
        each(p);
    }
}

/// Every output and calculated parameter as a list, for comparisons; read through the
/// variable table, so a new output is compared without being listed here.
fn fields(o: &PlantOutputs) -> Vec<(&'static str, f64)> {
    use fmu_export::{Access, Causality, FmuModel};
    thread_local! {
        static TEMPLATE: Plant = Plant::default();
    }
    let mut p = TEMPLATE.with(Plant::clone);
    p.outputs = o.clone();
    Plant::variables()
        .iter()
        .filter(|v| {
            matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            )
        })
        .map(|v| match v.access {
            Access::Real { get, .. } => (v.name, get(&p)),
            Access::Integer { get, .. } => (v.name, f64::from(get(&p))),
            Access::Boolean { get, .. } => (v.name, f64::from(u8::from(get(&p)))),
            Access::String { .. } => unreachable!("{} is a String; the plant has none", v.name),
        })
        .collect()
}

fn assert_all_finite(p: &Plant) {
    for (name, x) in fields(p.outputs()) {
        assert!(x.is_finite(), "{name} = {x} at t = {}", p.time());
    }
}

fn assert_close(a: &PlantOutputs, b: &PlantOutputs, rel: f64, what: &str) {
    for ((name, x), (_, y)) in fields(a).into_iter().zip(fields(b)) {
        assert!(
            (x - y).abs() <= rel * x.abs().max(y.abs()).max(1.0),
            "{what}: {name} {x} vs {y}"
        );
    }
}

#[test]
fn standby_energy_over_ten_hours() {
    // 3.5 W · 36 000 s = 126 000 J = 126.0 kJ; u = 0 leaves the axis stuck, so no
    // drive energy.
    let mut p = tracker();
    run_to(&mut p, 64_800.0, 1.0);
    let o = p.outputs();
    assert!((o.e_standby - 126_000.0).abs() < 1e-6, "{}", o.e_standby);
    assert_eq!((o.e_drive, o.t_moving, o.p_standby), (0.0, 0.0, 3.5));
    assert!((o.e_net - (o.e_bio - 126_000.0)).abs() < 1e-6);
    assert!((o.p_net - (o.p_bio - 3.5)).abs() < 1e-12);
}

#[test]
fn fixed_mount_has_no_actuator() {
    let mut p = fixed();
    p.inputs.u_cmd = 1.4; // ignored
    run_to(&mut p, 43_200.0, 1.0);
    let o = p.outputs();
    assert_eq!((o.beta, o.omega, o.at_limit), (23.5, 0.0, false));
    // s(23.5°) = 2 · 300 · sin(11.75°) = 122.18 mm: where the actuator would stand.
    assert!((o.s_actuator - 122.18).abs() < 0.01, "{}", o.s_actuator);
    assert_eq!(
        (o.p_drive, o.p_standby, o.e_drive, o.e_standby, o.t_moving),
        (0.0, 0.0, 0.0, 0.0, 0.0)
    );
    assert!(o.e_bio > 0.0 && o.e_net == o.e_bio);
}

#[test]
fn below_breakaway_the_tracker_stays_put() {
    // K_v · u = 100 · 0.6 = 60 N·m ≤ τ_s = 65 N·m.
    let mut p = tracker();
    let beta = p.outputs().beta;
    p.inputs.u_cmd = 0.6;
    run_to(&mut p, 29_400.0, 0.1);
    let o = p.outputs();
    assert_eq!(
        (o.beta, o.omega, o.t_moving, o.e_drive),
        (beta, 0.0, 0.0, 0.0)
    );
    // 0.7 → 70 N·m > 65 N·m: it moves.
    p.inputs.u_cmd = 0.7;
    run_to(&mut p, 29_410.0, 0.1);
    assert!(p.outputs().beta < beta + 10.0 && p.outputs().beta != beta);
}

#[test]
fn hard_stop_holds_in_the_plant() {
    let mut p = tracker();
    p.inputs.u_cmd = 1.4;
    run_to(&mut p, 28_800.0 + 300.0, 0.1);
    let o = p.outputs().clone();
    assert!(o.at_limit);
    assert_eq!((o.beta, o.omega, o.p_drive), (o.beta_max, 0.0, 0.0));
    assert!((o.s_actuator - 280.0).abs() < 1e-9, "{}", o.s_actuator);
    // Pushing on: nothing moves and no drive energy is spent.
    run_to(&mut p, 28_800.0 + 600.0, 0.1);
    assert_eq!(
        (p.outputs().beta, p.outputs().e_drive),
        (o.beta_max, o.e_drive)
    );
    // A command back in releases it.
    p.inputs.u_cmd = -1.4;
    run_to(&mut p, 28_800.0 + 610.0, 0.1);
    assert!(!p.outputs().at_limit && p.outputs().beta < o.beta_max);
}

#[test]
fn aligned_tracker_sees_xi_dni() {
    // Dual-axis sanity: with β = θ_z the incidence is 0, so I_eff = ξ · DNI.
    for clock in [32_400.0, 36_000.0, 43_200.0, 50_400.0, 54_000.0] {
        let mut p = Plant::default();
        p.initialize(clock);
        let o = p.outputs();
        assert!(
            o.sun_zenith < o.beta_max,
            "θ_z = {} at {clock}",
            o.sun_zenith
        );
        assert!((o.beta - o.sun_zenith).abs() < 1e-12);
        assert!(
            (o.i_eff - o.xi * o.dni).abs() < 1e-9 * o.i_eff.max(1.0),
            "{clock}"
        );
        assert!((o.i_av - o.i_eff).abs() < 1e-9 * o.i_eff.max(1.0));
        assert!(o.i_eff > 0.0);
    }
    // 07:30: θ_z ≈ 61.6° is beyond the limit; the aligned start clamps to β_max and
    // the incidence is θ_z − β_max. (At 08:00, θ_z = 54.9° is just inside.)
    let mut p = Plant::default();
    p.initialize(27_000.0);
    let o = p.outputs();
    assert!(o.sun_zenith > o.beta_max && o.beta == o.beta_max && o.at_limit);
    let expect = o.xi * o.dni * (o.sun_zenith - o.beta_max).to_radians().cos();
    assert!((o.i_eff - expect).abs() < 1e-9);
}

#[test]
fn not_aligned_start_uses_beta_start() {
    let mut p = Plant::new({
        let mut p = PlantParams::default();
        p.mech.start_aligned = false;
        p.mech.beta_start = -12.5;
        p
    });
    p.initialize(28_800.0);
    assert_eq!(p.outputs().beta, -12.5);
    assert!(p.validate().is_empty());
    p.params.mech.beta_start = 60.0;
    let problems = p.validate();
    assert_eq!(problems.len(), 1);
    assert_eq!(problems[0].variable, "mech.beta_start");
}

#[test]
fn step_size_invariance_0p1_vs_1s() {
    // The controller samples every 1 s in both runs, so the held input is the same;
    // both slicings are multiples of h, so the substeps are the same.
    let stop = 28_800.0 + 7_200.0;
    let mut fine = tracker();
    let mut at_seconds = Vec::new();
    let mut i = 0;
    run_controlled(&mut fine, stop, 0.1, 1.0, |p| {
        i += 1;
        if i % 10 == 0 {
            at_seconds.push(p.outputs().clone());
        }
    });
    let mut coarse = tracker();
    let mut k = 0;
    run_controlled(&mut coarse, stop, 1.0, 1.0, |p| {
        assert_close(
            p.outputs(),
            &at_seconds[k],
            1e-9,
            &format!("t = {}", p.time()),
        );
        k += 1;
    });
    assert_eq!(k, 7_200);
    let o = coarse.outputs();
    // The run did stick and slip, and met the over-saturation condition.
    assert!(
        o.t_moving > 10.0 && o.e_drive > 0.0 && o.t_over > 0.0,
        "{o:?}"
    );
    eprintln!(
        "2 h tracking: t_moving = {} s, E_drive = {} J",
        o.t_moving, o.e_drive
    );
}

#[test]
fn accumulated_master_time_snaps_to_the_grid() {
    // A master that sums t += 0.1 drifts by round-off; the substeps still land on the
    // grid start + k·h, so the result is bit-identical to exact times.
    let mut exact = tracker();
    let mut summed = tracker();
    exact.inputs.u_cmd = 1.0;
    summed.inputs.u_cmd = 1.0;
    let mut t = 28_800.0;
    for i in 0..20_000 {
        let te = 28_800.0 + f64::from(i) * 0.1;
        exact.do_step(te, 28_800.0 + f64::from(i + 1) * 0.1 - te);
        summed.do_step(t, 0.1);
        t += 0.1;
        if i % 600 == 0 {
            exact.inputs.u_cmd = -exact.inputs.u_cmd;
            summed.inputs.u_cmd = -summed.inputs.u_cmd;
        }
    }
    assert_eq!(fields(exact.outputs()), fields(summed.outputs()));
}

#[test]
fn odd_step_0p37s_works() {
    // Constant command: 0.37 s slices cut substeps (0.37 = 3·0.1 + 0.07, next step
    // completes the partial one), so the result is close to, not identical with, the
    // aligned run; compared every 3.7 s (a common multiple).
    let mut a = tracker();
    let mut b = tracker();
    for p in [&mut a, &mut b] {
        p.inputs.u_cmd = -0.8;
    }
    let mut t = 28_800.0;
    for block in 0..100 {
        for j in 0..37 {
            let ta = 28_800.0 + f64::from(block * 37 + j) * 0.1;
            a.do_step(ta, 28_800.0 + f64::from(block * 37 + j + 1) * 0.1 - ta);
        }
        for j in 0..10 {
            let tb = 28_800.0 + f64::from(block * 10 + j) * 0.37;
            b.do_step(tb, 28_800.0 + f64::from(block * 10 + j + 1) * 0.37 - tb);
        }
        t += 3.7;
        assert!((a.time() - t).abs() < 1e-6 && (b.time() - t).abs() < 1e-6);
        assert_all_finite(&b);
        let (oa, ob) = (a.outputs(), b.outputs());
        // Measured: the break-away transient leaves 4e-7 deg and 3e-6 J between the two.
        assert!(
            (oa.beta - ob.beta).abs() < 1e-5,
            "β {} vs {}",
            oa.beta,
            ob.beta
        );
        assert!((oa.e_drive - ob.e_drive).abs() < 1e-4 + 1e-6 * oa.e_drive.abs());
        assert!((oa.e_net - ob.e_net).abs() < 1e-4 + 1e-9 * oa.e_net.abs());
        assert!((oa.t_moving - ob.t_moving).abs() < 0.1 + 1e-9);
        assert_eq!(oa.at_limit, ob.at_limit);
    }
    // Closed loop at 0.37 s (the controller now samples at the communication points):
    // a different but sane day.
    let mut c = tracker();
    run_controlled(&mut c, 64_800.0, 0.37, 0.37, assert_all_finite);
    let mut d = tracker();
    run_controlled(&mut d, 64_800.0, 1.0, 1.0, |_| {});
    let (oc, od) = (c.outputs(), d.outputs());
    assert!(
        (oc.e_bio - od.e_bio).abs() < 0.01 * od.e_bio,
        "{} vs {}",
        oc.e_bio,
        od.e_bio
    );
    assert!((c.time() - 64_800.0).abs() < 1e-6);
}

#[test]
fn full_day_and_three_days_are_finite() {
    // From midnight, with tracking commands through the night (the target clamps to the
    // limit when the sun is down).
    let mut p = Plant::default();
    p.initialize(0.0);
    let mut night_seen = false;
    run_controlled(&mut p, 86_400.0, 1.0, 1.0, |p| {
        assert_all_finite(p);
        let o = p.outputs();
        if o.sun_altitude < 0.0 {
            night_seen = true;
            assert_eq!((o.dni, o.xi, o.i_eff, o.p_bio), (0.0, 0.0, 0.0, 0.0));
        }
        assert!(o.beta >= o.beta_min && o.beta <= o.beta_max);
    });
    assert!(night_seen);
    assert!((p.outputs().e_standby - 3.5 * 86_400.0).abs() < 1e-6);

    let mut q = Plant::new({
        let mut p = PlantParams::default();
        p.sensor.noise_sigma = 50.0;
        p
    });
    q.initialize(0.0);
    let mut e_prev = 0.0;
    run_controlled(&mut q, 3.0 * 86_400.0, 5.0, 5.0, |p| {
        assert_all_finite(p);
        assert!(p.outputs().e_bio >= e_prev);
        e_prev = p.outputs().e_bio;
    });
    // Three similar days: E_bio close to 3 × one day's.
    let ratio = q.outputs().e_bio / p.outputs().e_bio;
    assert!((ratio - 3.0).abs() < 0.1, "{ratio}");
}

#[test]
fn multi_day_rollover_matches_the_next_day() {
    // Day 172 at t = 86 400 + 36 000 is day 173 at 10:00.
    let mut a = Plant::default();
    a.initialize(86_400.0 + 36_000.0);
    let mut b = Plant::new({
        let mut p = PlantParams::default();
        p.site.day_of_year = 173;
        p
    });
    b.initialize(36_000.0);
    let (oa, ob) = (a.outputs(), b.outputs());
    assert_eq!(
        (oa.sun_zenith, oa.sun_azimuth, oa.dni, oa.i_eff),
        (ob.sun_zenith, ob.sun_azimuth, ob.dni, ob.i_eff)
    );
    // And stepping across midnight picks the new day up.
    let mut c = Plant::default();
    c.initialize(86_000.0);
    run_to(&mut c, 86_400.0 + 36_000.0, 10.0);
    assert_eq!(c.outputs().sun_zenith, oa.sun_zenith);
    // Day 366 → 367 (no wrap; the formulas are periodic): finite.
    let mut d = Plant::new({
        let mut p = PlantParams::default();
        p.site.day_of_year = 366;
        p
    });
    d.initialize(86_400.0 + 43_200.0);
    assert_all_finite(&d);
}

#[test]
fn sensor_noise_only_in_its_window_and_slicing_independent() {
    let params = {
        let mut p = PlantParams::default();
        p.sensor.noise_sigma = 50.0;
        p
    };
    let mut fine = Plant::new(params.clone());
    fine.initialize(43_000.0);
    let mut coarse = Plant::new(params);
    coarse.initialize(43_000.0);
    let mut noisy = 0;
    for s in 0..2_400 {
        let t = 43_000.0 + f64::from(s);
        for j in 0..10 {
            let tf = t + f64::from(j) * 0.1;
            fine.do_step(tf, t + f64::from(j + 1) * 0.1 - tf);
        }
        coarse.do_step(t, 1.0);
        let (of, oc) = (fine.outputs(), coarse.outputs());
        assert_eq!(of.i_av, oc.i_av);
        let clean = oc.xi * oc.dni;
        let t1 = t + 1.0;
        if (43_200.0..45_000.0).contains(&t1) {
            noisy += usize::from(oc.i_av != clean);
            assert!((oc.i_av - clean).abs() < 6.0 * 50.0);
        } else {
            assert_eq!(oc.i_av, clean, "noise outside the window at {t1}");
        }
    }
    assert!(noisy > 1_790, "{noisy}");
    // The noise is on the sensor only: the plant's energy does not see it.
    let mut clean = Plant::default();
    clean.initialize(43_000.0);
    run_to(&mut clean, 45_400.0, 1.0);
    assert_eq!(clean.outputs().e_bio, coarse.outputs().e_bio);
}

#[test]
fn external_dni_input() {
    let mut p = Plant::new({
        let mut p = PlantParams::default();
        p.sky.source = SkySource::Input as i32;
        p
    });
    p.inputs.dni_in = 800.0;
    p.initialize(43_200.0);
    assert_eq!(p.outputs().dni, 800.0);
    assert!((p.outputs().i_av - p.outputs().xi * 800.0).abs() < 1e-9);
    p.inputs.dni_in = -5.0; // treated as 0
    p.do_step(43_200.0, 1.0);
    let o = p.outputs();
    assert_eq!((o.dni, o.i_av, o.i_eff, o.p_bio), (0.0, 0.0, 0.0, 0.0));
    // The new input holds over the whole step, including its first stage.
    let e = o.e_bio;
    p.inputs.dni_in = 0.0;
    p.do_step(43_201.0, 1.0);
    assert_eq!(p.outputs().e_bio, e);
}

#[test]
fn bio_scale_scales_biology_only() {
    let mut a = fixed();
    let mut b = fixed();
    b.inputs.bio_scale = 0.5;
    run_to(&mut a, 36_000.0, 1.0);
    run_to(&mut b, 36_000.0, 1.0);
    assert!((b.outputs().e_bio - 0.5 * a.outputs().e_bio).abs() < 1e-9 * a.outputs().e_bio);
    assert_eq!(a.outputs().t_over, b.outputs().t_over);
}

#[test]
fn restored_state_continues_identically() {
    let mut p = tracker();
    run_controlled(&mut p, 30_000.0, 1.0, 1.0, |_| {});
    let mut q = p.clone();
    // What deserialization does: the caches are skipped and rebuilt on demand.
    q.day = Day::default();
    q.memo = StageMemo::default();
    q.end_optics = None;
    run_controlled(&mut p, 31_000.0, 1.0, 1.0, |_| {});
    run_controlled(&mut q, 31_000.0, 1.0, 1.0, |_| {});
    assert_eq!(fields(p.outputs()), fields(q.outputs()));
    assert_eq!(p.state, q.state);
}

#[test]
fn initialize_is_idempotent() {
    let mut p = tracker();
    let first = p.outputs().clone();
    p.inputs.u_cmd = 1.0;
    run_to(&mut p, 29_000.0, 1.0);
    p.inputs.u_cmd = 0.0;
    p.initialize(28_800.0);
    assert_eq!(p.outputs(), &first);
    assert_eq!(p.time(), 28_800.0);
}

#[test]
fn defaults_validate() {
    assert!(PlantParams::default().linkage().is_defined());
    assert_eq!(Plant::default().validate(), vec![]);
    assert_eq!(fixed().validate(), vec![]);
}

#[test]
fn validation_reports_every_problem() {
    let p = Plant::new({
        let mut p = PlantParams::default();
        p.site.latitude = 95.0;
        p.site.day_of_year = 400;
        p.sky.source = 3;
        p.array.p = 40.0;
        p.linkage.l = 100.0;
        p.mount.kind = 0;
        p.mech.tau_s = 30.0;
        p.mech.eta_drive = 0.0;
        p.mech.h = 0.0;
        p.sensor.noise_period = 0.0;
        p.sensor.noise_stop = 40_000.0;
        p
    });
    let problems = p.validate();
    let names: Vec<&str> = problems.iter().map(|q| q.variable).collect();
    for n in [
        "site.latitude",
        "site.day_of_year",
        "sky.source",
        "array.P",
        "linkage.stroke",
        "mount.type",
        "mech.tau_s",
        "mech.eta_drive",
        "mech.h",
        "sensor.noise_period",
        "sensor.noise_stop",
    ] {
        assert!(names.contains(&n), "{n} not reported: {problems:#?}");
    }
    let p_problem = problems.iter().find(|q| q.variable == "array.P").unwrap();
    assert_eq!(p_problem.value, "40");
    assert!(p_problem.reason.contains("array.D = 50"));
    // A linkage that the eccentricity makes undefined, a NaN, an RK4-unstable h.
    let q = {
        let mut p = PlantParams::default();
        p.linkage.e = 30.0;
        p.linkage.stroke = 590.0;
        p.bio.i_sat = f64::NAN;
        p.mech.h = 0.5;
        p
    };
    let problems = Plant::new(q).validate();
    let names: Vec<&str> = problems.iter().map(|q| q.variable).collect();
    assert_eq!(names, vec!["bio.I_sat", "linkage.e", "mech.h"]);
}

#[test]
fn invalid_parameters_still_initialize_finite() {
    let bad = [
        {
            let mut p = PlantParams::default();
            p.array.p = 0.0;
            p.array.d = 0.0;
            p
        },
        {
            let mut p = PlantParams::default();
            p.linkage.l = 0.0;
            p
        },
        {
            let mut p = PlantParams::default();
            p.linkage.l = -5.0;
            p.linkage.beta_hw = -10.0;
            p
        },
        {
            let mut p = PlantParams::default();
            p.mech.j = 0.0;
            p.mech.h = 0.0;
            p
        },
        {
            let mut p = PlantParams::default();
            p.bio.i_sat = 0.0;
            p
        },
        {
            let mut p = PlantParams::default();
            p.site.latitude = f64::NAN;
            p
        },
        {
            let mut p = PlantParams::default();
            p.sky.i_peak = f64::INFINITY;
            p
        },
        {
            let mut p = PlantParams::default();
            p.mech.eta_drive = 0.0;
            p.mech.omega_s = 0.0;
            p
        },
        {
            let mut p = PlantParams::default();
            p.mount.kind = 7;
            p.sky.source = -1;
            p
        },
        {
            let mut p = PlantParams::default();
            p.mount.kind = MountType::Fixed as i32;
            p.mount.fixed_tilt = f64::NAN;
            p
        },
        {
            let mut p = PlantParams::default();
            p.mech.start_aligned = false;
            p.mech.beta_start = f64::NAN;
            p
        },
        {
            let mut p = PlantParams::default();
            p.sensor.noise_sigma = 50.0;
            p.sensor.noise_period = 0.0;
            p
        },
    ];
    for (i, params) in bad.into_iter().enumerate() {
        let mut p = Plant::new(params);
        for t in [0.0, 28_800.0, 43_200.0] {
            p.initialize(t);
            assert_all_finite(&p);
        }
        assert!(!p.validate().is_empty(), "case {i} accepted");
        // Stepping an invalid set cannot happen through FMI (fmi2ExitInitializationMode
        // refuses it), but must neither panic nor hang. Its outputs are not sanitised:
        // after a step a non-finite value is reported by the export layer, not hidden.
        p.inputs.u_cmd = 1.0;
        p.do_step(43_200.0, 1.0);
    }
}

#[test]
fn tiny_and_off_grid_steps_integrate_everything() {
    // Steps far below h, off the grid: every sliver is integrated (nothing skipped),
    // and the result agrees with one aligned step over the same interval.
    let mut a = fixed();
    a.initialize(43_200.0);
    a.do_step(43_200.0, 43_200.03 - 43_200.0);
    let ti = |i: i32| 43_200.03 + f64::from(i) * 1e-8;
    for i in 0..1000 {
        a.do_step(ti(i), ti(i + 1) - ti(i));
    }
    a.do_step(ti(1000), 43_201.0 - ti(1000));
    let mut b = fixed();
    b.initialize(43_200.0);
    b.do_step(43_200.0, 1.0);
    assert!((a.time() - 43_201.0).abs() < 1e-9);
    let (ea, eb) = (a.outputs().e_bio, b.outputs().e_bio);
    assert!((ea - eb).abs() < 1e-9 * eb, "{ea} vs {eb}");
    assert!((a.outputs().t_over - b.outputs().t_over).abs() < 1e-9);
}

// ---------------------------------------------------------------------------------
// The fast paths of `Plant::do_step` against the plain path, bit for bit: blocks of
// stage optics computed together, the certified dark window (no optics at night or
// below the canyon cut-off), and the skipped dark substeps once the state is a fixed
// point. `plain = true` steps one substep at a time with its own three stage optics.

/// What the fast copy did, to show the fast paths were taken.
#[derive(Default, Debug)]
struct FastPathsSeen {
    steps: usize,
    /// Steps that ended in a dark or beamless block (no optics cached at the end).
    dark: usize,
    /// Steps that ended with a dark fixed point (later dark substeps skipped).
    fixed_point: usize,
}

/// Step a fast and a plain copy of a plant with the same inputs from `start` to `stop`
/// in steps of `dt` (the last one shorter if `dt` does not divide), with
/// `inputs(t, outputs)` set before each step; every output and the whole state must
/// agree bit for bit after every step.
fn fast_equals_plain(
    what: &str,
    params: PlantParams,
    start: f64,
    stop: f64,
    dt: f64,
    inputs: impl Fn(f64, &PlantOutputs) -> PlantInputs,
) -> FastPathsSeen {
    let mut fast = Plant::new(params);
    fast.initialize(start);
    let mut plain = fast.clone();
    let bits = state_bits;
    assert_eq!(bits(&fast), bits(&plain), "{what}: after initialisation");
    let mut seen = FastPathsSeen::default();
    let n = ((stop - start) / dt - 1e-9).ceil() as i64;
    for i in 0..n {
        let t = start + i as f64 * dt;
        let t1 = if i + 1 == n {
            stop
        } else {
            start + (i + 1) as f64 * dt
        };
        let u = inputs(t, fast.outputs());
        fast.inputs = u.clone();
        plain.inputs = u;
        fast.do_step(t, t1 - t);
        plain.do_step_plain(t, t1 - t);
        if bits(&fast) != bits(&plain) {
            let diff: Vec<_> = fields(fast.outputs())
                .into_iter()
                .zip(fields(plain.outputs()))
                .filter(|((_, a), (_, b))| a.to_bits() != b.to_bits())
                .collect();
            panic!("{what}: fast and plain differ after the step to t = {t1}: {diff:?}");
        }
        seen.steps += 1;
        seen.dark += usize::from(fast.end_optics.is_none());
        seen.fixed_point += usize::from(fast.dark_fixed_point.is_some());
    }
    seen
}

/// P tracking toward the clamped zenith, refreshed at every step.
fn tracking(_: f64, o: &PlantOutputs) -> PlantInputs {
    PlantInputs {
        u_cmd: track(o),
        ..PlantInputs::default()
    }
}

#[test]
fn fast_paths_equal_plain_under_rule_1() {
    fast_paths_equal_plain_over_day_and_night(1);
}

#[test]
fn fast_paths_equal_plain_under_rule_2() {
    fast_paths_equal_plain_over_day_and_night(2);
}

/// The fast paths against the plain one under stick-slip rule `stiction` (§6).
fn fast_paths_equal_plain_over_day_and_night(stiction: i32) {
    let base = {
        let mut p = PlantParams::default();
        p.mech.stiction = stiction;
        p
    };
    // (The windows are short because the plain copy is slow in a debug build.)
    // Stick-slip tracking at 1 s: the sun sinks below the canyon cut-off (35.9 deg,
    // 15:57), the axis drives to its limit and parks; midnight; sunrise and the
    // cut-off (08:06) the next morning.
    let hours = |h: f64| h * 3600.0;
    for (from, to) in [(15.0, 17.0), (23.5, 24.5), (7.5, 8.5)] {
        let seen = fast_equals_plain(
            &format!("tracker {from} h to {to} h, 1 s"),
            base.clone(),
            hours(from),
            hours(to),
            1.0,
            tracking,
        );
        // Each window has dark steps, the parked axis a fixed point, and lit ones.
        assert!(
            seen.dark > 1000 && seen.fixed_point > 900,
            "rule {stiction}, {from}: {seen:?}"
        );
        if from != 23.5 {
            assert!(
                seen.dark < seen.steps - 900,
                "rule {stiction}, {from}: {seen:?}"
            );
        }
    }
    // A whole day and night, noon to noon, at 10 s.
    let seen = fast_equals_plain(
        "tracker noon to noon, 10 s",
        base.clone(),
        hours(12.0),
        hours(36.0),
        10.0,
        tracking,
    );
    assert!(seen.fixed_point > seen.steps / 2, "{seen:?}");
    // Off-grid communication points (short substeps) across the cut-off.
    fast_equals_plain(
        "tracker 0.37 s around the cut-off",
        base.clone(),
        hours(15.75),
        hours(16.25),
        0.37,
        tracking,
    );
    // Long steps with a held command: the dark window left in the middle of a step.
    for u in [0.0, 0.3, 1.2] {
        fast_equals_plain(
            &format!("tracker 1800 s, u = {u}"),
            base.clone(),
            hours(7.0),
            hours(8.5),
            1_800.0,
            |_, _| PlantInputs {
                u_cmd: u,
                ..PlantInputs::default()
            },
        );
    }
    fast_equals_plain(
        "tracker 7.3 s across midnight",
        base.clone(),
        hours(23.8),
        hours(24.2),
        7.3,
        tracking,
    );
}

#[test]
fn fast_paths_equal_plain_in_other_configurations() {
    let d = PlantParams::default;
    let hours = |h: f64| h * 3600.0;
    let fixed = {
        let mut p = d();
        p.mount.kind = MountType::Fixed as i32;
        p
    };
    let seen = fast_equals_plain(
        "fixed mount, 10 s",
        fixed,
        hours(15.5),
        hours(17.0),
        10.0,
        tracking,
    );
    assert!(
        seen.fixed_point > 0 && seen.dark > 0 && seen.dark < seen.steps,
        "{seen:?}"
    );
    // Measured DNI: zero at night and in a cloudy half hour (dark whatever the sun).
    let external = {
        let mut p = d();
        p.sky.source = SkySource::Input as i32;
        p
    };
    let seen = fast_equals_plain(
        "external DNI, 2 s",
        external,
        hours(11.0),
        hours(12.0),
        2.0,
        |t, o| {
            let dni = if (hours(11.25)..hours(11.75)).contains(&t) {
                0.0
            } else {
                850.0
            };
            PlantInputs {
                dni_in: dni,
                ..tracking(t, o)
            }
        },
    );
    assert!(seen.dark > 800 && seen.dark < seen.steps, "{seen:?}");
    // Signed zeros: a negative bio_scale makes the dark P_bio −0. An outward torque
    // beyond τ_s slips against the hard stop: not stuck, yet a fixed point. A command
    // that changes sign at night breaks the fixed point again.
    let seen = fast_equals_plain(
        "bio_scale < 0, tau_ext, night commands, 5 s",
        d(),
        hours(20.0),
        hours(22.0),
        5.0,
        |t, o| PlantInputs {
            u_cmd: if (t / 1_000.0) as i64 % 3 == 0 {
                -0.9
            } else {
                track(o)
            },
            tau_ext: if (t / 700.0) as i64 % 2 == 0 {
                80.0
            } else {
                -20.0
            },
            bio_scale: -0.5,
            ..PlantInputs::default()
        },
    );
    assert!(seen.fixed_point > 100, "{seen:?}");
    for (what, params, from, to) in [
        // Solar noon at midnight: the lit interval spans the day boundary.
        (
            "clock 12 h off its meridian",
            {
                let mut p = d();
                p.site.utc_offset = -4.0;
                p
            },
            23.5,
            24.5,
        ),
        // The sun never clears the cut-off: dark all day.
        (
            "62 N in December",
            {
                let mut p = d();
                p.site.latitude = 62.0;
                p.site.day_of_year = 355;
                p
            },
            11.0,
            13.0,
        ),
        // A sun circling at constant altitude.
        (
            "89.9 N in June",
            {
                let mut p = d();
                p.site.latitude = 89.9;
                p
            },
            11.0,
            12.0,
        ),
        // Polar night with a normalised DNI: scale 0.
        (
            "80 S in June",
            {
                let mut p = d();
                p.site.latitude = -80.0;
                p
            },
            11.0,
            13.0,
        ),
        // Year end: day 365 to 366 in the dark, noise on.
        (
            "day 365 to 366, noise on",
            {
                let mut p = d();
                p.site.day_of_year = 365;
                p.sensor.noise_sigma = 50.0;
                p.sensor.noise_start = 0.0;
                p.sensor.noise_stop = 3.0 * 86_400.0;
                p
            },
            23.5,
            24.5,
        ),
        // Raw Meinel and a wide pitch (low cut-off altitude, 14 deg).
        (
            "raw Meinel, P = 200 mm",
            {
                let mut p = d();
                p.sky.i_peak = 0.0;
                p.array.p = 200.0;
                p
            },
            17.0,
            18.5,
        ),
    ] {
        fast_equals_plain(what, params, hours(from), hours(to), 5.0, tracking);
    }
}

#[test]
fn dark_window_bounds() {
    // Design site, 21 June: the sun clears the canyon cut-off altitude
    // atan(50/69) = 35.925 deg a little under 4 h either side of solar noon (12:01.5
    // clock). The dark window must end within its 1 s margin of the first lit instant.
    let mut p = tracker();
    p.day_clock(43_200.0);
    let Dark::Outside { noon, half } = p.day.dark else {
        panic!("{:?}", p.day.dark)
    };
    assert!((noon - (12.0 + 1.5 / 60.0) * 3600.0).abs() < 1e-6, "{noon}");
    // Find the cut-off crossing by bisection on the plain optics.
    let (mut lo, mut hi) = (noon - 6.0 * 3600.0, noon);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if p.optics(mid).xi > 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let first_lit = noon - hi;
    assert!(
        half > first_lit && half < first_lit + 1.01,
        "{half} vs {first_lit}"
    );
    assert!(p.day.dark(0.0, noon - half) && !p.day.dark(0.0, noon - half + 0.01));
    assert!(p.day.dark(noon + half, 86_399.9) && !p.day.dark(noon + half - 0.01, 86_399.9));
    // Never across midnight: the next day's sun applies at t = 86 400.
    assert!(!p.day.dark(86_000.0, 86_400.0));
}

// ---------------------------------------------------------------- caches and inputs

/// Every output and state value of `p`, as bits.
fn state_bits(p: &Plant) -> Vec<u64> {
    fields(p.outputs())
        .into_iter()
        .map(|(_, x)| x.to_bits())
        .chain(p.state.bits())
        .collect()
}

/// For every input of the variable table: change it at every communication step
/// (between its start value and another legal value) and check that a plant whose
/// caches are warm steps exactly like a copy whose caches were just cleared. A cache
/// whose key misses an input that feeds the cached quantity fails this.
#[test]
fn warm_caches_equal_cold_caches_whatever_input_changes() {
    use fmu_export::{Access, Causality, FmuModel, VarType};
    let inputs: Vec<_> = Plant::variables()
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .collect();
    assert!(
        inputs.iter().any(|v| v.name == "dhi_in"),
        "dhi_in is an input"
    );
    for source in [SkySource::ClearSky, SkySource::Input] {
        for v in &inputs {
            let (Access::Real { set: Some(set), .. }, VarType::Real { start, max, .. }) =
                (v.access, v.ty)
            else {
                panic!("{}: inputs are Real", v.name);
            };
            let a = start.unwrap();
            let b = match v.name {
                "u_cmd" => 0.8,
                "tau_ext" => 90.0,
                _ => (a + 300.0).min(max.unwrap_or(f64::INFINITY)),
            };
            let mut p = Plant::new({
                let mut p = PlantParams::default();
                p.sky.source = source as i32;
                p
            });
            // 06:10–06:12 (sunrise, the dark window's edge) and 10:00–10:02 (lit).
            for start_time in [22_200.0, 36_000.0] {
                p.initialize(start_time);
                p.inputs = PlantInputs::default();
                p.inputs.dni_in = 700.0;
                let mut t = start_time;
                for k in 0..120 {
                    set(&mut p, if k % 2 == 0 { b } else { a });
                    let mut cold = p.clone();
                    cold.clear_caches();
                    p.do_step(t, 1.0);
                    cold.do_step(t, 1.0);
                    assert_eq!(
                        state_bits(&p),
                        state_bits(&cold),
                        "{} changing at t = {t} ({source:?}): a cache missed it",
                        v.name
                    );
                    t += 1.0;
                }
            }
        }
    }
}

// ---------------------------------------------------------------- exposure (§7)

#[test]
fn dose_of_a_fixed_mount_day_is_the_integral_of_the_excess() {
    // H_over integrates max(0, I_eff − I_sat) with the RK4 state; Simpson's rule on the
    // plant's own I_eff output at every substep point must give the same integral.
    let mut p = Plant::new({
        let mut p = PlantParams::default();
        p.mount.kind = MountType::Fixed as i32;
        p
    });
    let (start, stop, h) = (28_800.0, 64_800.0, 0.05);
    p.initialize(start);
    let i_sat = p.params.bio.i_sat;
    let excess = |p: &Plant| (p.outputs().i_eff - i_sat).max(0.0);
    let n = ((stop - start) / h).round() as usize;
    let mut simpson = excess(&p);
    for k in 1..=n {
        let t = start + (k - 1) as f64 * h;
        p.do_step(t, start + k as f64 * h - t);
        let w = if k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        simpson += w * excess(&p);
    }
    simpson *= h / 3.0;
    let o = p.outputs();
    assert!(o.h_over > 3e6, "{}", o.h_over);
    let rel = (o.h_over - simpson).abs() / simpson;
    assert!(
        rel < 1e-6,
        "H_over {} vs quadrature {simpson}: {rel:e}",
        o.h_over
    );
    assert!(o.t_over_band <= o.t_over && o.t_over_band > 0.0, "{o:?}");
}

#[test]
fn banded_exposure_never_exceeds_the_knife_edge_count() {
    for stiction in [1, 2] {
        let mut p = Plant::new({
            let mut p = PlantParams::default();
            p.mech.stiction = stiction;
            p
        });
        let mut t = 28_800.0;
        while t < 64_800.0 {
            // Defocus to the tilt that holds I_eff near I_sat, crudely.
            let o = p.outputs().clone();
            p.inputs.u_cmd = (o.sun_zenith - 30.0 - o.beta).clamp(-1.4, 1.4);
            p.do_step(t, 1.0);
            let o = p.outputs();
            assert!(o.t_over_band <= o.t_over, "rule {stiction}, t = {t}: {o:?}");
            t += 1.0;
        }
        assert!(p.outputs().h_over > 0.0);
    }
}

#[test]
fn the_same_calendar_day_gives_the_same_sun_ten_years_on() {
    // §1: the day number wraps every 365 days.
    let mut p = Plant::default();
    p.initialize(43_200.0);
    let year_0 = p.outputs().sun_zenith;
    p.initialize(10.0 * 365.0 * 86_400.0 + 43_200.0);
    let year_10 = p.outputs().sun_zenith;
    assert!((year_0 - year_10).abs() < 1e-9, "{year_0} vs {year_10}");
    // One day later is a different day.
    p.initialize(10.0 * 365.0 * 86_400.0 + 86_400.0 + 43_200.0);
    assert!((p.outputs().sun_zenith - year_0).abs() > 1e-4);
}

// ---------------------------------------------------------------- diffuse light (§3)

/// FNV-1a over the bits of every output after every step of a plant-alone day: a tracker
/// driven by a simple defocusing law, the fixed mount, and the tracker with sensor noise,
/// with every input and parameter at its default.
fn default_day_fingerprint() -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut feed = |p: &Plant| {
        // Outputs added since the pinned version are not part of it.
        for (_, x) in fields(p.outputs())
            .into_iter()
            .filter(|(n, _)| !matches!(*n, "I_dif_av" | "t_awake"))
        {
            for b in x.to_bits().to_le_bytes() {
                hash = (hash ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
    };
    for variant in 0..3 {
        let mut p = Plant::new({
            let mut p = PlantParams::default();
            if variant == 1 {
                p.mount.kind = MountType::Fixed as i32;
            }
            if variant == 2 {
                p.sensor.noise_sigma = 50.0;
            }
            p
        });
        let mut t = 28_800.0;
        while t < 64_800.0 {
            let o = p.outputs().clone();
            let target = if o.i_av > 470.0 {
                o.sun_zenith - 30.0
            } else {
                o.sun_zenith
            };
            p.inputs.u_cmd = (target - o.beta).clamp(-1.4, 1.4);
            p.do_step(t, 1.0);
            feed(&p);
            t += 1.0;
        }
    }
    hash
}

#[test]
fn new_inputs_at_their_defaults_change_no_bit() {
    // The fingerprint of the version before diffuse light, glass transmittance,
    // extraction efficiency and the standby mode existed (computed with that version's
    // code): with all of them at their defaults every output is bit-identical.
    assert_eq!(default_day_fingerprint(), PRE_DIFFUSE_FINGERPRINT);
}

/// Computed on this project's platform (Debian 12, x86-64) with the version before. The
/// optimised and the debug build differ in some last bits (the optimiser evaluates a
/// few libm calls on constant arguments at compile time), so each has its own.
const PRE_DIFFUSE_FINGERPRINT: u64 = if cfg!(debug_assertions) {
    0xd546_8393_e59d_ff0d
} else {
    0x1d42_65fe_1caa_680d
};

#[test]
fn fixed_mount_under_diffuse_light_only() {
    // dni 0, dhi 200 W/m²: I_eff = dhi (1 + cos β_f) / 2 on the fixed plane (§3), at
    // any time of day, the sun's position notwithstanding.
    let mut p = Plant::new({
        let mut p = PlantParams::default();
        p.mount.kind = MountType::Fixed as i32;
        p.sky.source = SkySource::Input as i32;
        p
    });
    p.inputs.dhi_in = 200.0;
    let expect = 200.0 * (1.0 + 23.5f64.to_radians().cos()) / 2.0;
    let mut t = 28_800.0;
    for _ in 0..30 {
        p.do_step(t, 600.0);
        t += 600.0;
        let o = p.outputs();
        assert!(
            (o.i_eff - expect).abs() < 1e-9,
            "t = {t}: {} vs {expect}",
            o.i_eff
        );
        // The sun-facing sensor sees I_dif(θ_z), and so does I_av.
        let sensor = 200.0 * (1.0 + o.sun_zenith.to_radians().cos()) / 2.0;
        assert!((o.i_dif_av - sensor).abs() < 1e-9 && (o.i_av - sensor).abs() < 1e-9);
    }
    assert!(p.outputs().e_bio > 0.0);
}

#[test]
fn diffuse_light_reaches_the_array_where_the_beam_is_shaded() {
    // 07:00 on the design day: the sun is below the canyon cut-off (ξ = 0, the dark
    // window of the fast path), but diffuse light still feeds the biology; the fast
    // path must not skip it (and must equal the plain path).
    let params = {
        let mut p = PlantParams::default();
        p.sky.diffuse_factor = 0.8;
        p.array.glass_transmittance = 0.9;
        p.bio.eta_ext = 0.82;
        p
    };
    let seen = fast_equals_plain(
        "diffuse at dawn",
        params,
        6.5 * 3600.0,
        7.5 * 3600.0,
        1.0,
        |t, _| PlantInputs {
            dhi_in: 60.0 + (t / 600.0).sin() * 20.0,
            u_cmd: 0.2,
            ..PlantInputs::default()
        },
    );
    assert!(seen.steps > 3000);
    let mut p = Plant::default();
    p.initialize(25_200.0);
    p.inputs.dhi_in = 80.0;
    p.do_step(25_200.0, 600.0);
    let o = p.outputs();
    assert_eq!(o.xi, 0.0);
    // The aperture is tilted by |β|: I_dif(β) = dhi (1 + cos β) / 2.
    let expect = 80.0 * (1.0 + o.beta.to_radians().cos()) / 2.0;
    assert!((o.i_eff - expect).abs() < 1e-9 && o.p_bio > 0.0, "{o:?}");
}

#[test]
fn fast_paths_equal_plain_under_diffuse_light_without_a_beam() {
    // Blocks without a beam but with diffuse light skip the sun and, at rest, compute
    // one I_eff for all their stages: measured DNI 0 under a cloud (tracker moving and
    // parked, fixed mount), and a clear-sky afternoon below the canyon cut-off.
    let hours = |h: f64| h * 3600.0;
    let external = |kind: MountType| {
        let mut p = PlantParams::default();
        p.sky.source = SkySource::Input as i32;
        p.mount.kind = kind as i32;
        p.sky.diffuse_factor = 0.9;
        p
    };
    let cloud = |t: f64| (hours(11.2)..hours(11.6)).contains(&t);
    for kind in [MountType::Tracker, MountType::Fixed] {
        let seen = fast_equals_plain(
            &format!("{kind:?}, a cloud, 1 s"),
            external(kind),
            hours(11.0),
            hours(11.8),
            1.0,
            |t, o| PlantInputs {
                dni_in: if cloud(t) { 0.0 } else { 820.0 },
                dhi_in: 90.0 + (t / 300.0).sin() * 30.0,
                // Tracking, then a held command (parked on a stop) under the cloud.
                u_cmd: if t < hours(11.4) { track(o) } else { 0.0 },
                ..PlantInputs::default()
            },
        );
        assert!(
            seen.dark > 1300 && seen.dark < seen.steps - 700,
            "{kind:?}: {seen:?}"
        );
    }
    let seen = fast_equals_plain(
        "clear sky below the cut-off, diffuse, 2 s",
        PlantParams::default(),
        hours(15.8),
        hours(17.0),
        2.0,
        |t, o| PlantInputs {
            dhi_in: 40.0 + (t / 500.0).cos() * 10.0,
            ..tracking(t, o)
        },
    );
    assert!(seen.dark > 1500 && seen.dark < seen.steps, "{seen:?}");
}

#[test]
fn standby_only_while_the_sun_is_up() {
    // 24 h from midnight: mode 1 draws 3.5 W all day (302.4 kJ), mode 2 only between
    // sunrise and sunset (the design day has about 13.3 h of daylight at 23.5 N).
    let run = |mode: i32| {
        let mut p = Plant::new({
            let mut p = PlantParams::default();
            p.mech.standby_mode = mode;
            p
        });
        p.initialize(0.0);
        let mut t = 0.0;
        while t < 86_400.0 {
            p.do_step(t, 60.0);
            t += 60.0;
        }
        p.outputs().clone()
    };
    let (whole, sun_up) = (run(1), run(2));
    assert!(
        (whole.e_standby - 302_400.0).abs() < 1e-6,
        "{}",
        whole.e_standby
    );
    let daylight_h = sun_up.e_standby / 3.5 / 3600.0;
    assert!((13.0..13.7).contains(&daylight_h), "{daylight_h} h");
    assert_eq!(sun_up.p_standby, 0.0, "midnight: asleep");
    assert_eq!(sun_up.e_bio.to_bits(), whole.e_bio.to_bits());
}

#[test]
fn sun_up_standby_does_not_depend_on_how_time_is_sliced() {
    // mech.standby_mode = 2 over two days from 23:00 in 1 s steps (blocks of five
    // substeps, sunrise and sunset inside some) and 0.3 s steps (blocks of three, one
    // across each midnight), against one substep per step: the same bits of E_standby
    // and t_awake, and daylight counted at all.
    let run = |dt: f64| {
        let mut p = Plant::new({
            let mut p = PlantParams::default();
            p.mech.standby_mode = StandbyMode::SunUp as i32;
            p
        });
        p.initialize(82_800.0);
        let steps = (2.0 * 86_400.0 / dt).round() as i64;
        for k in 0..steps {
            p.do_step(82_800.0 + k as f64 * dt, dt);
        }
        (p.outputs().e_standby, p.outputs().t_awake)
    };
    let (fine, one, three) = (run(0.1), run(1.0), run(0.3));
    assert!(fine.1 > 80_000.0, "{fine:?}");
    for other in [one, three] {
        assert_eq!(fine.0.to_bits(), other.0.to_bits(), "{fine:?} {other:?}");
        assert_eq!(fine.1.to_bits(), other.1.to_bits(), "{fine:?} {other:?}");
    }
}

// ---------------------------------------------------------------- sleep when idle (§7)

fn sleeper() -> PlantParams {
    let mut p = PlantParams::default();
    p.mech.standby_mode = StandbyMode::SleepWhenIdle as i32;
    p
}

/// E_standby of standby mode 3 from the awake time: P_standby·t_awake + P_sleep·(run −
/// t_awake).
fn sleep_account(p: &Plant) -> f64 {
    let (o, m) = (p.outputs(), &p.params.mech);
    m.p_standby * o.t_awake + m.p_sleep * ((p.time() - p.start_time()) - o.t_awake)
}

#[test]
fn an_idle_tracker_sleeps_after_the_delay() {
    // Aligned at rest, never commanded: awake for the 300 s after startTime only.
    let mut p = Plant::new(sleeper());
    p.initialize(36_000.0);
    run_to(&mut p, 37_000.0, 1.0);
    let o = p.outputs();
    assert!((o.t_awake - 300.0).abs() < 1e-9, "t_awake = {}", o.t_awake);
    assert_eq!(o.e_standby, sleep_account(&p));
    assert!((o.e_standby - (3.5 * 300.0 + 0.35 * 700.0)).abs() < 1e-6);
    assert_eq!(
        (o.p_standby, o.t_moving),
        (0.35, 0.0),
        "asleep, never moved"
    );
    // The same under the other modes: the run, and sun-up time (all of it at 10:00).
    for (mode, awake) in [(1, 1000.0), (2, 1000.0)] {
        let mut q = Plant::new({
            let mut q = sleeper();
            q.mech.standby_mode = mode;
            q
        });
        q.initialize(36_000.0);
        run_to(&mut q, 37_000.0, 1.0);
        assert!((q.outputs().t_awake - awake).abs() < 1e-9, "mode {mode}");
        assert_eq!(q.outputs().e_bio.to_bits(), o.e_bio.to_bits());
    }
    // The fixed mount has no electronics.
    let mut f = Plant::new({
        let mut f = sleeper();
        f.mount.kind = MountType::Fixed as i32;
        f
    });
    f.initialize(36_000.0);
    run_to(&mut f, 37_000.0, 1.0);
    assert_eq!((f.outputs().t_awake, f.outputs().e_standby), (0.0, 0.0));
}

#[test]
fn a_command_wakes_the_tracker_until_the_delay_after_the_axis_stops() {
    let mut p = Plant::new({
        let mut p = sleeper();
        p.mech.start_aligned = false;
        p.mech.beta_start = -50.0;
        p
    });
    p.initialize(36_000.0);
    // K_v·u beyond τ_s: breaks away, and 100 s at about 1 deg/s stay inside the limits.
    p.inputs.u_cmd = 1.0;
    run_to(&mut p, 36_100.0, 1.0);
    assert!(p.outputs().omega != 0.0);
    p.inputs.u_cmd = 0.0;
    // Find where friction stops the axis, at 0.1 s steps.
    let mut stopped = None;
    while p.time() < 38_000.0 {
        let t = p.time();
        p.do_step(t, 0.1);
        if stopped.is_none() && p.outputs().omega == 0.0 {
            stopped = Some(p.time());
        }
    }
    let stop = stopped.expect("friction stops the axis") - 36_000.0;
    assert!(stop > 100.0 && stop < 105.0, "stopped after {stop} s");
    let o = p.outputs();
    // Awake from the start through the last moving substep (which starts 0.1 s before
    // the axis is seen at rest) and 300 s after it.
    let expected = stop - 0.1 + 300.0;
    assert!(
        (o.t_awake - expected).abs() < 0.1 + 1e-9,
        "t_awake {} vs {expected}",
        o.t_awake
    );
    assert_eq!(o.e_standby, sleep_account(&p));
    assert_eq!(o.e_net, o.e_bio - o.e_drive - o.e_standby);
}

#[test]
fn a_restored_state_continues_a_sleep_identically() {
    let mut p = Plant::new(sleeper());
    p.initialize(36_000.0);
    p.inputs.u_cmd = 1.0;
    run_to(&mut p, 36_050.0, 1.0);
    p.inputs.u_cmd = 0.0;
    run_to(&mut p, 36_500.0, 1.0);
    // Mid-delay (awake, idle) and mid-sleep.
    for until in [36_500.0, 36_700.0] {
        run_to(&mut p, until, 1.0);
        let bytes = postcard::to_stdvec(&p).unwrap();
        let mut q: Plant = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(state_bits(&p), state_bits(&q));
        let mut r = p.clone();
        run_to(&mut r, 37_500.0, 1.0);
        run_to(&mut q, 37_500.0, 1.0);
        assert_eq!(state_bits(&r), state_bits(&q), "restored at {until}");
        assert!(r.outputs().p_standby == 0.35 && r.outputs().t_awake < 400.0);
    }
}

#[test]
fn fast_paths_equal_plain_when_sleeping() {
    let hours = |h: f64| h * 3600.0;
    // Moves, rests, sleeps; through the evening cut-off into the night, at 1 s and 7.3 s.
    for dt in [1.0, 7.3] {
        let seen = fast_equals_plain(
            &format!("sleep when idle, {dt} s"),
            sleeper(),
            hours(15.5),
            hours(17.0),
            dt,
            |t, o| PlantInputs {
                // Commands in bursts, idle between them.
                u_cmd: if (t / 600.0) as i64 % 3 == 0 {
                    track(o)
                } else {
                    0.0
                },
                ..PlantInputs::default()
            },
        );
        assert!(seen.fixed_point > 0 && seen.dark > 0, "{seen:?}");
    }
}
