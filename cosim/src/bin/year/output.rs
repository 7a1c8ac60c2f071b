//! The year master's JSON: the run's settings, the per-day figures and the weeks.

use serde_json::{Map, Value, json};

use crate::{DAY, DayAcc, PLANT_TOTALS, THERMAL_TOTALS, Totals, Year};

/// The trajectory columns of a recorded week, in the order of its rows.
const TRAJ: [&str; 10] = [
    "time", "beta", "mode", "u_cmd", "I_eff", "I_av", "dni", "dhi", "T", "f_T",
];

/// The whole output (`wall_s`: the run's wall time).
pub fn json(y: &Year, wall_s: f64) -> String {
    let a = y.a;
    let (site, elevation) = y.site;
    json!({
        "config": a.config,
        "long_steps": y.long_steps,
        "long_step_s": y.long_s,
        "days": a.days,
        "start_day": a.start_day,
        "standby_mode": if a.tracker() { a.standby_mode } else { 0 },
        "diffuse": !a.no_diffuse,
        "thermal": y.therm.is_some(),
        "P_standby": y.p_standby,
        "steps": y.n_steps,
        "wall_s": wall_s,
        "site": {
            "latitude": site[0],
            "longitude": site[1],
            "utc_offset": site[2],
            "elevation": elevation,
        },
        "daily": daily(y),
        "weeks": y.weeks.iter().map(|(d, rows)| week(*d, rows)).collect::<Vec<_>>(),
    })
    .to_string()
}

fn daily(y: &Year) -> Map<String, Value> {
    let days = &y.days.daily;
    let col = |f: &dyn Fn(&(Totals, DayAcc)) -> f64| -> Value {
        days.iter().map(f).collect::<Vec<_>>().into()
    };
    let mut m = Map::new();
    for (i, n) in PLANT_TOTALS.iter().enumerate() {
        m.insert((*n).into(), col(&|d| d.0.plant[i]));
    }
    m.insert("switches".into(), col(&|d| f64::from(d.0.switches)));
    m.insert("mode2_time".into(), col(&|d| d.1.mode2_s));
    m.insert("I_eff_peak".into(), col(&|d| d.1.i_eff_peak));
    m.insert("H_dni".into(), col(&|d| d.1.h_dni));
    m.insert("H_dhi".into(), col(&|d| d.1.h_dhi));
    m.insert("H_beam_av".into(), col(&|d| d.1.h_beam_av));
    m.insert("xi_max".into(), col(&|d| d.1.xi_max));
    if y.therm.is_some() {
        for (i, n) in THERMAL_TOTALS.iter().enumerate() {
            m.insert((*n).into(), col(&|d| d.0.thermal[i]));
        }
        m.insert("T_peak".into(), col(&|d| d.1.t_peak));
        m.insert("f_T_mean".into(), col(&|d| d.1.f_t_sum / DAY as f64));
    }
    m
}

fn week(start_day: u64, rows: &[[f64; 10]]) -> Value {
    let mut m = Map::new();
    m.insert("start_day".into(), start_day.into());
    for (j, n) in TRAJ.iter().enumerate() {
        let col: Vec<f64> = rows.iter().map(|r| r[j]).collect();
        m.insert((*n).into(), col.into());
    }
    m.into()
}
