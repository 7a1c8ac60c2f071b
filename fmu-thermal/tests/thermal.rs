//! BpvThermal against independent computations: the steady state against a root
//! found here by bisection, the transient against the analytic first-order response,
//! f_T against its formula written out here, cooling, the substep grid's invariance to
//! the master's slicing, the t_above_T_max and T_peak rules, validation and state
//! round-trips.

use fmu_thermal::physics::f_t;
use fmu_thermal::{StepFailure, Thermal, ThermalParams};

const SIGMA: f64 = 5.670_374_419e-8;

/// C·dT/dt written out from MODEL.md §12, independently of the crate.
fn net_heat(p: &ThermalParams, t: f64, i_eff: f64, t_amb: f64, wind: f64) -> f64 {
    let a_s = p.tubes as f64 * std::f64::consts::PI * p.d / 1000.0 * p.l_tube;
    let q_sun = p.absorptance * p.area * i_eff;
    let q_conv = (5.7 + 3.8 * wind) * a_s * (t - t_amb);
    let t_sky = 0.0552 * (t_amb + 273.15_f64).powf(1.5);
    let q_rad = p.emissivity * SIGMA * p.f_sky * a_s * ((t + 273.15).powi(4) - t_sky.powi(4));
    let q_cool = if p.cool_enabled {
        (p.cool_k * (t - p.cool_t_set)).clamp(0.0, p.cool_q_max)
    } else {
        0.0
    };
    q_sun - q_conv - q_rad - q_cool
}

/// The root of `g` in [lo, hi] by bisection (g(lo) > 0 > g(hi)), to 1e-12 K.
fn bisect(g: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    assert!(g(lo) > 0.0 && g(hi) < 0.0);
    while hi - lo > 1e-12 {
        let m = 0.5 * (lo + hi);
        if g(m) > 0.0 { lo = m } else { hi = m }
    }
    0.5 * (lo + hi)
}

/// A model with `params` and inputs, initialised at `start`.
fn model(params: ThermalParams, i_eff: f64, t_amb: f64, wind: f64, start: f64) -> Thermal {
    let mut m = Thermal::new(params);
    m.inputs.i_eff = i_eff;
    m.inputs.t_amb = t_amb;
    m.inputs.wind_speed = wind;
    m.initialize(start);
    m
}

/// Step from the current time to `stop` in steps of `dt`.
fn run(m: &mut Thermal, dt: f64, stop: f64) {
    while m.time() < stop - 1e-9 {
        let t = m.time();
        m.do_step(t, dt.min(stop - t)).unwrap();
    }
}

#[test]
fn steady_state_balances_the_heat_flows() {
    let (i_eff, t_amb, wind) = (800.0, 30.0, 2.0);
    for cool in [false, true] {
        let p = ThermalParams {
            cool_enabled: cool,
            h: 10.0,
            ..ThermalParams::default()
        };
        assert!(p.h <= p.h_stable());
        let mut m = model(p.clone(), i_eff, t_amb, wind, 0.0);
        // τ = C / (h_c A_s + radiation + cooling) is under 4000 s: 40 τ leaves e^-40.
        run(&mut m, 600.0, 160_000.0);
        let root = bisect(|t| net_heat(&p, t, i_eff, t_amb, wind), t_amb - 20.0, 150.0);
        let o = m.outputs();
        assert!(
            (o.temp - root).abs() < 1e-6,
            "cooling {cool}: T {} vs root {root}",
            o.temp
        );
        // The outputs are the flows at that temperature, and they balance.
        let residual = o.q_sun - o.q_conv - o.q_rad - o.q_cool;
        assert!(
            residual.abs() < 1e-6 * o.q_sun,
            "cooling {cool}: residual {residual} W"
        );
        if cool {
            assert!(o.q_cool > 0.0 && o.q_cool < p.cool_q_max);
            assert!((o.p_cool - o.q_cool / p.cool_cop).abs() < 1e-9);
            // E_cool integrates P_cool: constant now, so it grows by P_cool·Δt.
            let e0 = o.e_cool;
            run(&mut m, 600.0, 160_000.0 + 3600.0);
            let de = m.outputs().e_cool - e0;
            assert!(
                (de - o.p_cool * 3600.0).abs() < 1e-9 * de,
                "{de} vs {}",
                o.p_cool * 3600.0
            );
        } else {
            assert_eq!((o.q_cool, o.p_cool, o.e_cool), (0.0, 0.0, 0.0));
            assert!(root > 40.0, "the uncooled culture runs hot: {root}");
        }
    }
}

#[test]
fn transient_without_radiation_is_first_order() {
    // F_sky = 0 switches the sky exchange off (validation allows it), so the balance
    // is linear: T → T_eq = t_amb + Q_sun/(h_c A_s) with τ = C/(h_c A_s).
    let p = ThermalParams {
        f_sky: 0.0,
        ..ThermalParams::default()
    };
    assert!(fmu_thermal::validate(&p).is_empty());
    let (t_amb, wind, start) = (20.0, 1.5, 28_800.0);
    let mut m = model(p.clone(), 0.0, t_amb, wind, start);
    run(&mut m, 60.0, start + 3600.0);
    assert_eq!(
        m.outputs().temp,
        t_amb,
        "at rest at ambient before the step"
    );
    let t0 = m.time();
    m.inputs.i_eff = 750.0;
    let a_s = 77.0 * std::f64::consts::PI * 0.05 * 1.5;
    let ha = (5.7 + 3.8 * wind) * a_s;
    let tau = p.c / ha;
    let rise = 0.8 * 8.0 * 750.0 / ha;
    let mut worst: f64 = 0.0;
    for k in 1..=40 {
        run(&mut m, 7.0, t0 + k as f64 * 900.0);
        let el = m.time() - t0;
        let want = rise * (1.0 - (-el / tau).exp());
        let got = m.outputs().temp - t_amb;
        worst = worst.max(((got - want) / want).abs());
    }
    assert!(worst < 1e-6, "relative deviation {worst:e}");
}

/// f_T written out from MODEL.md §12.
fn ctmi(t: f64, tmin: f64, topt: f64, tmax: f64) -> f64 {
    if t <= tmin || t >= tmax {
        return 0.0;
    }
    (t - tmax) * (t - tmin).powi(2)
        / ((topt - tmin) * ((topt - tmin) * (t - topt) - (topt - tmax) * (topt + tmin - 2.0 * t)))
}

#[test]
fn temperature_factor() {
    for (tmin, topt, tmax) in [
        (5.0, 30.0, 42.0),
        (0.0, 25.0, 40.0),
        (10.0, 35.0, 45.0),
        (5.0, 23.5, 42.0),
    ] {
        assert!((f_t(topt, tmin, topt, tmax) - 1.0).abs() < 1e-15);
        for t in [tmin - 10.0, tmin, tmax, tmax + 0.001, 1e3, f64::NAN] {
            assert_eq!(f_t(t, tmin, topt, tmax), 0.0, "{t}");
        }
        let n = 10_000;
        let mut prev = 0.0;
        for i in 1..n {
            let t = tmin + (tmax - tmin) * i as f64 / n as f64;
            let f = f_t(t, tmin, topt, tmax);
            assert!((f - ctmi(t, tmin, topt, tmax)).abs() <= 1e-14, "{t}");
            assert!((0.0..=1.0 + 1e-15).contains(&f), "{t}: {f}");
            // Continuous: a step of (tmax − tmin)/n changes it by little.
            assert!((f - prev).abs() < 5e-3, "jump at {t}: {prev} → {f}");
            prev = f;
        }
        // … and into 0 at both ends.
        assert!(prev < 5e-3);
        // (quadratically, or linearly where T_opt = (T_min + T_max)/2).
        assert!(f_t(tmin + 1e-9, tmin, topt, tmax) < 1e-8);
        assert!(f_t(tmax - 1e-9, tmin, topt, tmax) < 1e-6);
    }
    // The defaults at a few temperatures, by hand: f_T(20) = (20−42)(15)² /
    // (25·[25·(−10) − (−12)(35 − 40)]) = −4950 / (25 · −310) = 0.63871.
    assert!((f_t(20.0, 5.0, 30.0, 42.0) - 4950.0 / 7750.0).abs() < 1e-15);
    assert!((f_t(36.0, 5.0, 30.0, 42.0) - ctmi(36.0, 5.0, 30.0, 42.0)).abs() < 1e-15);
}

#[test]
fn cardinal_temperatures_that_give_a_pole_are_refused() {
    // T_opt below (T_min + T_max)/2: the denominator changes sign inside (T_min, T_opt).
    let (tmin, topt, tmax) = (5.0, 15.0, 42.0);
    let den = |t: f64| (topt - tmin) * (t - topt) - (topt - tmax) * (topt + tmin - 2.0 * t);
    assert!(den(tmin + 1e-6) > 0.0 && den(topt) < 0.0);
    let p = ThermalParams {
        t_min: tmin,
        t_opt: topt,
        t_max: tmax,
        ..ThermalParams::default()
    };
    let v = fmu_thermal::validate(&p);
    assert_eq!(v.len(), 1, "{v:?}");
    assert_eq!((v[0].variable, v[0].value.as_str()), ("T_opt", "15"));
    assert!(v[0].reason.contains("23.5"), "{}", v[0]);
}

#[test]
fn cooling_holds_the_culture_near_its_set_point() {
    // A bright, hot, calm day: uncooled the culture passes T_max; cooled, it stays
    // within Q_sun/K of T_set (the proportional band), because Q_max suffices.
    let day = |m: &mut Thermal, t: f64| {
        let s = ((t - 21_600.0) / 43_200.0 * std::f64::consts::PI)
            .sin()
            .max(0.0);
        m.inputs.i_eff = 900.0 * s;
        m.inputs.t_amb = 28.0 + 6.0 * s;
    };
    let simulate = |cool: bool| {
        let p = ThermalParams {
            cool_enabled: cool,
            ..ThermalParams::default()
        };
        let mut m = model(p, 0.0, 28.0, 0.5, 0.0);
        let mut t_high: f64 = f64::MIN;
        // E_cool by the trapezoidal rule over the 60 s outputs, to compare with the
        // RK4 integral.
        let mut e_trap = 0.0;
        while m.time() < 86_400.0 {
            let t = m.time();
            day(&mut m, t);
            let p0 = m.outputs().p_cool;
            m.do_step(t, 60.0).unwrap();
            e_trap += 30.0 * (p0 + m.outputs().p_cool);
            t_high = t_high.max(m.outputs().temp);
        }
        (m.outputs(), t_high, e_trap)
    };
    let (hot, hot_high, _) = simulate(false);
    assert!(hot_high > 42.0, "uncooled peak {hot_high}");
    assert!(hot.t_above_t_max > 0.0);
    let (cool, cool_high, e_trap) = simulate(true);
    let band = 0.8 * 8.0 * 900.0 / 2000.0;
    assert!(
        cool_high > 32.0 && cool_high < 32.0 + band,
        "cooled peak {cool_high}"
    );
    assert!(cool.q_cool < 5000.0);
    assert_eq!(cool.t_above_t_max, 0.0);
    assert!(cool.e_cool > 1e6, "{}", cool.e_cool);
    let rel = (cool.e_cool - e_trap).abs() / cool.e_cool;
    assert!(rel < 1e-3, "E_cool {} vs trapezoid {e_trap}", cool.e_cool);
}

#[test]
fn slicing_does_not_change_the_trajectory() {
    // Inputs change every 60 s; the masters below hold them alike.
    let input = |t: f64| {
        let minute = (t / 60.0).floor();
        (
            600.0 + 300.0 * (minute * 0.37).sin(),
            25.0 + 5.0 * (minute * 0.11).cos(),
            1.0 + (minute * 0.05).sin().abs(),
        )
    };
    let trajectory = |h: f64, dt: f64, cool: bool| {
        let p = ThermalParams {
            h,
            cool_enabled: cool,
            cool_t_set: 30.0,
            ..ThermalParams::default()
        };
        let start = 28_800.0;
        let mut m = model(p, 0.0, 25.0, 1.0, start);
        let mut out = Vec::new();
        for k in 0..600 {
            let t_minute = start + 60.0 * k as f64;
            (m.inputs.i_eff, m.inputs.t_amb, m.inputs.wind_speed) = input(t_minute - start);
            run(&mut m, dt, t_minute + 60.0);
            out.push(m.outputs());
        }
        out
    };
    for cool in [false, true] {
        for h in [1.0, 0.25, 0.5, 7.5] {
            let a = trajectory(h, 60.0, cool);
            // Steps that are multiples of h: the same substeps, the same bits.
            for dt in [1.0, 2.0, 30.0] {
                if (dt / h).fract() != 0.0 {
                    continue;
                }
                let b = trajectory(h, dt, cool);
                let diff = a.iter().zip(&b).position(|(x, y)| x != y);
                assert_eq!(
                    diff, None,
                    "h {h}, cooling {cool}: {dt} s and 60 s steps differ"
                );
            }
            // Steps that are not multiples of h split substeps: the same but for
            // round-off and RK4's truncation error, which is tiny where the balance is
            // smooth. (With cooling, a substep that crosses T_set meets the kink of
            // max(0, K·(T − T_set)), where RK4 loses its order, so differently split
            // substeps differ by more there: only the smooth case is compared.)
            if cool {
                continue;
            }
            for dt in [0.7, 1.0] {
                let c = trajectory(h, dt, cool);
                for (x, y) in a.iter().zip(&c) {
                    assert!(
                        (x.temp - y.temp).abs() < 1e-9,
                        "h {h}, dt {dt}, cooling {cool}: {} vs {}",
                        x.temp,
                        y.temp
                    );
                    assert!((x.e_cool - y.e_cool).abs() <= 1e-9 * x.e_cool.max(1.0));
                    assert_eq!(x.t_above_t_max, y.t_above_t_max);
                }
            }
        }
    }
}

#[test]
fn time_above_t_max_and_the_peak() {
    // Linear heating (no sky exchange) from 20 °C towards T_eq > T_max: T crosses
    // T_max at t_c = τ ln((T_eq − T0)/(T_eq − T_max)). With h = 1 s, the substeps
    // counted are those starting at or after the crossing: t_above_T_max at time t is
    // t − ceil(t_c) (to the substep just before the crossing, within RK4's error).
    let p = ThermalParams {
        f_sky: 0.0,
        start_at_ambient: false,
        t_start: 20.0,
        ..ThermalParams::default()
    };
    let (i_eff, t_amb, wind) = (1000.0, 30.0, 1.0);
    let ha = (5.7 + 3.8 * wind) * p.surface();
    let t_eq = t_amb + 0.8 * 8.0 * i_eff / ha;
    let t_c = p.c / ha * ((t_eq - 20.0) / (t_eq - p.t_max)).ln();
    assert!(
        t_c > 100.0 && t_c.fract() > 0.01 && t_c.fract() < 0.99,
        "{t_c}"
    );
    let mut m = model(p.clone(), i_eff, t_amb, wind, 0.0);
    assert_eq!(m.outputs().temp, 20.0);
    let mut peak_seen: f64 = 20.0;
    while m.time() < 20_000.0 {
        let t = m.time();
        m.do_step(t, 10.0).unwrap();
        peak_seen = peak_seen.max(m.outputs().temp);
    }
    let o = m.outputs();
    assert_eq!(o.t_above_t_max, 20_000.0 - t_c.ceil());
    // Heating is monotone: the peak is the last value.
    assert_eq!(o.t_peak, o.temp);
    assert_eq!(o.t_peak, peak_seen);
    // Now the sun goes: T falls, the peak stays, the clock of time above stops
    // once T is below T_max.
    m.inputs.i_eff = 0.0;
    run(&mut m, 10.0, 200_000.0);
    let o2 = m.outputs();
    assert_eq!(o2.t_peak, o.t_peak);
    assert!(o2.temp < p.t_max && o2.t_above_t_max > o.t_above_t_max);
    let frozen = o2.t_above_t_max;
    run(&mut m, 10.0, 210_000.0);
    assert_eq!(m.outputs().t_above_t_max, frozen);
}

#[test]
fn initial_state_and_outputs() {
    let m = model(ThermalParams::default(), 400.0, 17.5, 3.0, 100.0);
    let o = m.outputs();
    assert_eq!(
        (o.temp, o.t_peak, o.e_cool, o.t_above_t_max),
        (17.5, 17.5, 0.0, 0.0)
    );
    assert_eq!(o.f_t, f_t(17.5, 5.0, 30.0, 42.0));
    assert!((o.q_sun - 0.8 * 8.0 * 400.0).abs() < 1e-9);
    assert_eq!(o.q_conv, 0.0);
    // Sky colder than the air: the culture loses heat by radiation.
    assert!(o.q_rad > 0.0);
    assert_eq!(m.time(), 100.0);
    let p = ThermalParams {
        start_at_ambient: false,
        t_start: 12.0,
        ..ThermalParams::default()
    };
    assert_eq!(model(p, 0.0, 30.0, 1.0, 0.0).outputs().temp, 12.0);
    // An input set after the step shows in the flows at once (direct feedthrough).
    let mut m = model(ThermalParams::default(), 0.0, 25.0, 1.0, 0.0);
    m.inputs.i_eff = 500.0;
    assert!((m.outputs().q_sun - 3200.0).abs() < 1e-9);
}

#[test]
fn inputs_out_of_range_are_refused_and_nothing_moves() {
    let mut m = model(ThermalParams::default(), 0.0, 25.0, 1.0, 0.0);
    let before = m.clone();
    m.inputs.wind_speed = -1.0;
    m.inputs.i_eff = f64::NAN;
    match m.do_step(0.0, 1.0) {
        Err(StepFailure::Input(p)) => {
            let names: Vec<_> = p.iter().map(|p| (p.variable, p.value.as_str())).collect();
            assert_eq!(names, vec![("I_eff", "NaN"), ("wind_speed", "-1")]);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(m.time(), 0.0);
    assert_eq!(m.outputs().temp, before.outputs().temp);
}

#[test]
fn a_state_beyond_the_validated_stiffness_is_reported() {
    // h at the validated bound, then a culture hotter than the bound's 100 °C with
    // the strongest wind: the substep would be unstable, and says so.
    let mut p = ThermalParams {
        start_at_ambient: false,
        t_start: 150.0,
        c: 1e4,
        ..ThermalParams::default()
    };
    p.h = p.h_stable();
    assert!(
        fmu_thermal::validate(&p).is_empty(),
        "{:?}",
        fmu_thermal::validate(&p)
    );
    let mut m = model(p, 0.0, 25.0, 100.0, 0.0);
    match m.do_step(0.0, 10.0) {
        Err(StepFailure::Numerical {
            message,
            last_successful_time,
        }) => {
            assert_eq!(last_successful_time, 0.0);
            assert!(
                message.contains("reduce h") && message.contains("T = 150"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
    assert_eq!((m.time(), m.outputs().temp), (0.0, 150.0));
}

#[test]
fn validation_reports_every_problem_with_its_value() {
    assert!(fmu_thermal::validate(&ThermalParams::default()).is_empty());
    let p = ThermalParams {
        c: 0.0,
        absorptance: 1.5,
        emissivity: 0.0,
        f_sky: -0.1,
        area: f64::NAN,
        tubes: 0,
        d: -50.0,
        l_tube: f64::INFINITY,
        t_min: 30.0,
        t_opt: 30.0,
        cool_k: -1.0,
        cool_q_max: -5.0,
        cool_cop: 0.0,
        h: 1e-4,
        ..ThermalParams::default()
    };
    let got: Vec<_> = fmu_thermal::validate(&p)
        .iter()
        .map(|p| (p.variable, p.value.clone()))
        .collect();
    let want: Vec<(&str, String)> = [
        ("C", "0"),
        ("absorptance", "1.5"),
        ("emissivity", "0"),
        ("F_sky", "-0.1"),
        ("area", "NaN"),
        ("tubes", "0"),
        ("D", "-50"),
        ("L_tube", "inf"),
        ("cool.K", "-1"),
        ("cool.Q_max", "-5"),
        ("cool.COP", "0"),
        ("h", "0.0001"),
        // Each variable's own checks first, then the relations between them.
        ("T_opt", "30"),
    ]
    .iter()
    .map(|(a, b)| (*a, b.to_string()))
    .collect();
    assert_eq!(got, want);
    // Temperatures out of range, and T_opt not below T_max.
    let p = ThermalParams {
        t_start: 500.0,
        t_max: 29.0,
        cool_t_set: f64::NAN,
        ..ThermalParams::default()
    };
    let got: Vec<_> = fmu_thermal::validate(&p)
        .iter()
        .map(|p| p.variable)
        .collect();
    assert_eq!(got, vec!["T_start", "cool.T_set", "T_opt"]);
    // The RK4 bound: a small heat capacity makes h = 1 s too long.
    let p = ThermalParams {
        c: 2000.0,
        ..ThermalParams::default()
    };
    let h_max = p.h_stable();
    assert!(h_max < 1.0, "{h_max}");
    let v = fmu_thermal::validate(&p);
    assert_eq!(v.len(), 1);
    assert_eq!((v[0].variable, v[0].value.as_str()), ("h", "1"));
    assert!(v[0].reason.contains(&format!("{h_max:.4}")), "{}", v[0]);
    // At the bound itself the set is accepted.
    let p = ThermalParams { h: h_max, ..p };
    assert!(fmu_thermal::validate(&p).is_empty());
}

#[test]
fn state_round_trips_through_clone_and_serde() {
    let p = ThermalParams {
        cool_enabled: true,
        ..ThermalParams::default()
    };
    let mut m = model(p, 850.0, 31.0, 0.7, 28_800.0);
    run(&mut m, 60.0, 28_800.0 + 7200.0);
    let bytes = postcard::to_allocvec(&m).unwrap();
    let mut restored: Thermal = postcard::from_bytes(&bytes).unwrap();
    let mut cloned = m.clone();
    assert_eq!(restored, m);
    for x in [&mut m, &mut restored, &mut cloned] {
        run(x, 60.0, 28_800.0 + 14_400.0);
    }
    assert_eq!(restored.outputs(), m.outputs());
    assert_eq!(cloned.outputs(), m.outputs());
    assert!(m.outputs().e_cool > 0.0);
}

#[test]
fn rejected_parameters_do_not_panic() {
    // validate refuses these; stepping them anyway must not panic.
    for h in [0.0, -1.0, f64::NAN, 1e-300, f64::INFINITY] {
        let p = ThermalParams {
            h,
            ..ThermalParams::default()
        };
        assert!(!fmu_thermal::validate(&p).is_empty());
        let mut m = model(p, 500.0, 25.0, 1.0, 0.0);
        let _ = m.do_step(0.0, 1e-298);
        let _ = m.do_step(m.time(), 1.0);
        let _ = m.outputs();
    }
}

/// FMI.md item 36: a change of an input that an initial unknown does not list leaves it
/// unchanged in Initialization Mode (with and without starting at ambient, cooling on),
/// and each listed input shows.
#[test]
fn initial_unknowns_depend_only_on_the_inputs_they_list() {
    use fmu_export::FmuModel;
    use fmu_export::harness::{Harness, real_output_vrs};
    use fmu_thermal::Thermal;
    use fmu_thermal::fmu::vr;
    let inputs = [(vr::I_EFF, 700.0), (vr::T_AMB, 38.0), (vr::WIND_SPEED, 6.0)];
    let vrs = real_output_vrs::<Thermal>();
    let mut seen = std::collections::BTreeSet::new();
    for ambient in [true, false] {
        let initial = |change: Option<(u32, f64)>| {
            let mut h = Harness::<Thermal>::new("deps");
            assert_eq!(h.setup(43_200.0, None), 0);
            assert_eq!(h.enter_init(), 0);
            assert_eq!(
                h.set_boolean(&[vr::START_AT_AMBIENT, vr::COOL_ENABLED], &[ambient, true]),
                0
            );
            assert_eq!(h.set_real(&[vr::T_START, vr::COOL_T_SET], &[33.0, 30.0]), 0);
            if let Some((v, x)) = change {
                assert_eq!(h.set_real(&[v], &[x]), 0);
            }
            let (st, values) = h.get_real(&vrs);
            assert_eq!(st, 0, "{:?}", h.log());
            values
        };
        let base = initial(None);
        for (input, x) in inputs {
            let changed = initial(Some((input, x)));
            for ((&u, a), b) in vrs.iter().zip(&base).zip(&changed) {
                let listed = Thermal::initial_input_dependencies(u).expect("declared");
                if a.to_bits() != b.to_bits() {
                    assert!(
                        listed.contains(&input),
                        "vr {u} changed with input {input}, unlisted"
                    );
                    seen.insert((u, input));
                }
            }
        }
    }
    for &u in &vrs {
        for &input in Thermal::initial_input_dependencies(u).unwrap() {
            assert!(
                seen.contains(&(u, input)),
                "vr {u} lists input {input} idly"
            );
        }
    }
}
