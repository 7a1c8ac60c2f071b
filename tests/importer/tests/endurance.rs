//! Long and parallel runs of the coupled FMUs through their shared libraries: a full
//! day and night, several days, across the end of the year, each finite, physically
//! bounded and deterministic bit for bit; and many instances stepped from several
//! threads at once equal to one pair alone (FMI.md items 19, 24).

mod common;

use common::*;

/// FNV-1a over 64-bit words.
#[derive(Clone, Copy)]
struct Hash(u64);

impl Hash {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
    fn add(&mut self, x: u64) {
        for b in x.to_le_bytes() {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x100_0000_01b3);
        }
    }
}

struct Step<'a> {
    t: f64,
    plant: &'a [f64],
    controller: &'a [f64],
    mode: i32,
    switches: i32,
}

/// A coupled run (Gauss–Seidel at 1 s, dual mode) from `start` to `stop`; `each` sees
/// every communication point; returns the hash of every output at every point, and
/// the hash after each whole day since `start`.
fn coupled(
    plant: &Lib,
    ctrl: &Lib,
    name: &str,
    (start, stop): (f64, f64),
    day_of_year: i32,
    mut each: impl FnMut(&Step),
) -> (u64, Vec<u64>) {
    let p = plant.instantiate_quiet(&format!("{name}-plant"));
    let c = ctrl.instantiate_quiet(&format!("{name}-controller"));
    assert_eq!(p.setup(start, Some(stop)), OK);
    assert_eq!(
        p.set_integer(&[plant.vr("site.day_of_year")], &[day_of_year]),
        OK
    );
    assert_eq!(p.enter_init(), OK);
    assert_eq!(p.exit_init(), OK);
    let (_, lim) = p.get_real(&[plant.vr("linkage.beta_min"), plant.vr("linkage.beta_max")]);
    assert_eq!(c.setup(start, Some(stop)), OK);
    assert_eq!(
        c.set_real(&[ctrl.vr("beta_min"), ctrl.vr("beta_max")], &lim),
        OK
    );
    assert_eq!(c.enter_init(), OK);
    assert_eq!(c.exit_init(), OK);
    let pv = ["I_av", "beta", "sun_zenith"].map(|n| plant.vr(n));
    let cv = ["I_av", "beta", "sun_zenith"].map(|n| ctrl.vr(n));
    let (pu, cu) = ([plant.vr("u_cmd")], [ctrl.vr("u_cmd")]);
    let ints = [ctrl.vr("mode"), ctrl.vr("switches")];
    let mut hash = Hash::new();
    let mut days = Vec::new();
    let n = ((stop - start) / 1.0).round() as u64;
    for k in 0..n {
        let t = start + k as f64;
        let (_, y) = p.get_real(&pv);
        assert_eq!(c.set_real(&cv, &y), OK);
        assert_eq!(c.do_step(t, 1.0), OK, "{:?}", c.errors());
        let (_, u) = c.get_real(&cu);
        assert_eq!(p.set_real(&pu, &u), OK);
        assert_eq!(p.do_step(t, 1.0), OK, "{:?}", p.errors());
        let (s1, po) = p.get_real(&plant.real_outputs);
        let (s2, co) = c.get_real(&ctrl.real_outputs);
        let (s3, m) = c.get_integer(&ints);
        assert_eq!((s1, s2, s3), (OK, OK, OK));
        for x in po.iter().chain(&co) {
            hash.add(x.to_bits());
        }
        hash.add(u64::from(m[0] as u32) << 32 | u64::from(m[1] as u32));
        each(&Step {
            t: t + 1.0,
            plant: &po,
            controller: &co,
            mode: m[0],
            switches: m[1],
        });
        if (k + 1) % 86400 == 0 {
            days.push(hash.0);
        }
    }
    assert_eq!(p.terminate(), OK);
    assert_eq!(c.terminate(), OK);
    (hash.0, days)
}

/// The physical bounds every communication point must respect; returns the daily
/// gain of E_bio.
fn checker(plant: &Lib, ctrl: &Lib, start: f64) -> impl FnMut(&Step) + use<> {
    let idx = |lib: &Lib, n: &str| {
        lib.real_output_names
            .iter()
            .position(|x| x == n)
            .unwrap_or_else(|| panic!("no output {n}"))
    };
    let [
        beta,
        alt,
        dni,
        i_av,
        i_eff,
        p_bio,
        p_sb,
        e_bio,
        e_drive,
        e_sb,
        e_net,
        f_bio,
    ] = [
        "beta",
        "sun_altitude",
        "dni",
        "I_av",
        "I_eff",
        "P_bio",
        "P_standby",
        "E_bio",
        "E_drive",
        "E_standby",
        "E_net",
        "f_bio",
    ]
    .map(|n| idx(plant, n));
    let u = idx(ctrl, "u_cmd");
    let mut prev: Option<Vec<f64>> = None;
    move |s: &Step| {
        let y = s.plant;
        assert!(
            y.iter().chain(s.controller).all(|x| x.is_finite()),
            "t = {}: {y:?}",
            s.t
        );
        assert!(
            (-55.64..=55.64).contains(&y[beta]),
            "t = {}: beta {}",
            s.t,
            y[beta]
        );
        assert!((0.0..=1.0).contains(&y[f_bio]));
        assert!(s.controller[u].abs() <= 1.4 + 1e-12);
        assert!(matches!(s.mode, 1 | 2) && s.switches >= 0);
        if y[alt] < -1.0 {
            // Night: no sun, no light, no biology; the standby power still flows.
            for k in [dni, i_av, i_eff, p_bio] {
                assert_eq!(y[k], 0.0, "t = {}: night but {k} = {}", s.t, y[k]);
            }
        }
        assert_eq!(y[p_sb], 3.5);
        let expect_sb = 3.5 * (s.t - start);
        assert!(
            (y[e_sb] - expect_sb).abs() <= 1e-9 * expect_sb,
            "t = {}",
            s.t
        );
        assert!((y[e_net] - (y[e_bio] - y[e_drive] - y[e_sb])).abs() <= 1e-6 * y[e_bio].max(1.0));
        if let Some(p) = &prev {
            assert!(
                y[e_bio] >= p[e_bio] && y[e_drive] >= p[e_drive],
                "t = {}",
                s.t
            );
        }
        prev = Some(y.to_vec());
    }
}

/// E_bio at the end of every whole day.
fn daily_e_bio(plant: &Lib) -> impl FnMut(&Step) -> Option<f64> + use<> {
    let k = plant
        .real_output_names
        .iter()
        .position(|x| x == "E_bio")
        .unwrap();
    move |s: &Step| ((s.t as u64).is_multiple_of(86400)).then(|| s.plant[k])
}

#[test]
fn day_and_night_and_three_days_are_finite_bounded_and_deterministic() {
    let plant = Lib::load("BpvPlant");
    let ctrl = Lib::load("BpvController");
    let started = std::time::Instant::now();
    let (one_day, three_days, again) = std::thread::scope(|s| {
        let one = s.spawn(|| {
            let mut check = checker(&plant, &ctrl, 0.0);
            coupled(&plant, &ctrl, "day", (0.0, 86400.0), 172, |st| check(st))
        });
        let three = s.spawn(|| {
            let mut check = checker(&plant, &ctrl, 0.0);
            let mut daily = daily_e_bio(&plant);
            let mut ends = vec![0.0];
            let r = coupled(&plant, &ctrl, "days", (0.0, 3.0 * 86400.0), 172, |st| {
                check(st);
                ends.extend(daily(st));
            });
            (r, ends)
        });
        let one = one.join().unwrap();
        let three = three.join().unwrap();
        let again = coupled(
            &plant,
            &ctrl,
            "days-again",
            (0.0, 3.0 * 86400.0),
            172,
            |_| {},
        );
        (one, three, again)
    });
    let ((hash3, days3), ends) = three_days;
    eprintln!(
        "day and night, then 3 days twice: {:.1} s; E_bio at midnights {ends:?}",
        started.elapsed().as_secs_f64()
    );
    assert_eq!(one_day.1.len(), 1);
    assert_eq!(days3.len(), 3);
    // Deterministic: the first day of the long run is the day-and-night run, and a
    // second long run is the first bit for bit.
    assert_eq!(
        days3[0], one_day.0,
        "the first of three days differs from one day"
    );
    assert_eq!(
        (hash3, &days3),
        (again.0, &again.1),
        "two 3-day runs differ"
    );
    // Around the solstice one day's biology is like the next's.
    let gains: Vec<f64> = ends.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(gains[0] > 1e6, "{gains:?}");
    for g in &gains[1..] {
        assert!(
            (g / gains[0] - 1.0).abs() < 0.02,
            "daily E_bio gains {gains:?}"
        );
    }
}

#[test]
fn two_days_across_the_end_of_the_year() {
    let plant = Lib::load("BpvPlant");
    let ctrl = Lib::load("BpvController");
    let mut check = checker(&plant, &ctrl, 0.0);
    let mut daily = daily_e_bio(&plant);
    let mut ends = vec![0.0];
    coupled(&plant, &ctrl, "new-year", (0.0, 2.0 * 86400.0), 366, |st| {
        check(st);
        ends.extend(daily(st));
    });
    let gains: Vec<f64> = ends.windows(2).map(|w| w[1] - w[0]).collect();
    eprintln!("days 366 and 1: daily E_bio gains {gains:?}");
    assert!(
        gains[0] > 1e5 && (gains[1] / gains[0] - 1.0).abs() < 0.05,
        "{gains:?}"
    );
}

#[test]
fn many_instances_on_several_threads_equal_one_pair_alone() {
    let plant = Lib::load("BpvPlant");
    let ctrl = Lib::load("BpvController");
    // Two hours around noon: the controller switches to Mode II on the way.
    let window = (39600.0, 46800.0);
    let (alone, _) = coupled(&plant, &ctrl, "alone", window, 172, |_| {});
    let mut switched = 0;
    coupled(&plant, &ctrl, "alone2", window, 172, |s| {
        switched = s.switches
    });
    assert!(switched > 0, "the window should include a mode switch");
    let hashes: Vec<u64> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..6)
            .map(|i| {
                let (plant, ctrl) = (&plant, &ctrl);
                s.spawn(move || {
                    // Two pairs per thread, 24 instances at once.
                    let a = coupled(plant, ctrl, &format!("thread{i}a"), window, 172, |_| {});
                    let b = coupled(plant, ctrl, &format!("thread{i}b"), window, 172, |_| {});
                    [a.0, b.0]
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert_eq!(hashes.len(), 12);
    assert!(
        hashes.iter().all(|&h| h == alone),
        "{hashes:x?} vs {alone:x}"
    );
}
