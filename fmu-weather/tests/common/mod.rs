//! Fixture writers shared by the integration tests: small TMY3, EPW and CSV files in
//! a per-test temporary folder, std only.
#![allow(dead_code)]

use std::path::PathBuf;

use fmu_weather::{HOURS, Sample};

/// A fresh folder for one test's files.
pub fn temp_dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fmu-weather-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Write `text` to `dir/name`; returns the path.
pub fn write(dir: &std::path::Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A deterministic, varied row for hour k (0-based): values with one decimal, as the
/// files print them.
pub fn row(k: usize) -> Sample {
    let hour = k % 24;
    let sun = if (6..18).contains(&hour) {
        ((hour as f64 - 5.5) * (18.5 - hour as f64)).round()
    } else {
        0.0
    };
    Sample {
        dni: sun * 17.0,
        dhi: sun * 3.0,
        ghi: sun * 12.0,
        t_amb: ((k % 300) as f64 * 0.1 - 10.0 * 10.0).round() / 10.0 + 15.0,
        wind_speed: (k % 13) as f64 * 0.5,
        wind_dir: ((k * 37) % 361) as f64,
    }
}

/// Month, day, hour-ending of row k.
pub fn stamp(k: usize) -> (usize, usize, usize) {
    const DAYS: [usize; 12] = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
    let mut d = k / 24;
    let mut m = 0;
    while d >= DAYS[m] {
        d -= DAYS[m];
        m += 1;
    }
    (m + 1, d + 1, k % 24 + 1)
}

/// TMY3 text with `n` rows from `f`. The columns are a subset of the real file's in
/// another order, plus flags, so the reader must find them by name.
pub fn tmy3(n: usize, f: impl Fn(usize) -> Sample) -> String {
    let mut s =
        String::from("723170,\"GREENSBORO, PIEDMONT TRIAD INT\",NC,-5.0,36.100,-79.950,273\n");
    s += "Date (MM/DD/YYYY),Time (HH:MM),GHI (W/m^2),GHI source,DNI (W/m^2),DHI (W/m^2),\
          Wdir (degrees),Dry-bulb (C),Dry-bulb source,Wspd (m/s)\n";
    for k in 0..n {
        let (m, d, h) = stamp(k % HOURS);
        let r = f(k);
        s += &format!(
            "{m:02}/{d:02}/1988,{h:02}:00,{},1,{},{},{},{},A,{}\n",
            r.ghi, r.dni, r.dhi, r.wind_dir, r.t_amb, r.wind_speed
        );
    }
    s
}

/// EPW text with `n` rows from `f` (35 fields, the used ones at pvlib's positions).
pub fn epw(n: usize, f: impl Fn(usize) -> Sample) -> String {
    let mut s = String::from(
        "LOCATION,Sample City,ST,USA,TMY3,722000,-33.950,151.183,10.0,6\n\
         DESIGN CONDITIONS,0\n\
         TYPICAL/EXTREME PERIODS,0\n\
         GROUND TEMPERATURES,0\n\
         HOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0\n\
         COMMENTS 1,written by the fmu-weather tests\n\
         COMMENTS 2,\n\
         DATA PERIODS,1,1,Data,Sunday, 1/ 1,12/31\n",
    );
    for k in 0..n {
        let (m, d, h) = stamp(k % HOURS);
        let r = f(k);
        // 1 year … 6 flags, 7 dry bulb, 8 dew, 9 RH, 10 pressure, 11 etr, 12 etrn,
        // 13 IR, 14 ghi, 15 dni, 16 dhi, 17-20 illuminances, 21 wind dir, 22 speed,
        // 23-35 the rest.
        s += &format!(
            "1999,{m},{d},{h},60,?9?9?9?9E0?9?9?9,{},5.0,80,101300,0,0,300,{},{},{},0,0,0,0,{},{},\
             5,3,20.0,77777,9,999999999,1.5,0.1,0,88,0.2,0.0,1.0\n",
            r.t_amb, r.ghi, r.dni, r.dhi, r.wind_dir, r.wind_speed
        );
    }
    s
}

/// The weather crate's path for a temp-dir file, as it prints it.
pub fn shown(p: &std::path::Path) -> String {
    p.display().to_string()
}
