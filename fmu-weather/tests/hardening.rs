//! BpvWeather under abuse: files that are not files or are too big,
//! impossible values, mostly missing columns, content quoted in messages, the values a
//! master reads in Initialization Mode, resource locations, shared and crafted states,
//! and look-ups in an uneven table.

mod common;

use std::sync::mpsc;
use std::time::{Duration, Instant};

use common::{epw, row, shown, temp_dir, tmy3, write};
use fmu_export::FmuModel;
use fmu_export::harness::Harness;
use fmu_weather::fmu::vr;
use fmu_weather::{BpvWeather, Format, HOURS, MAX_FILE_BYTES, Weather, WeatherError};

const OK: u32 = 0;
const WARNING: u32 = 1;
const ERROR: u32 = 3;

/// `Weather::load` in a thread, given `secs` to answer.
fn load_within(path: &std::path::Path, secs: u64) -> Result<Weather, WeatherError> {
    let (tx, rx) = mpsc::channel();
    let p = path.to_path_buf();
    let shown = path.display().to_string();
    std::thread::spawn(move || {
        let _ = tx.send(Weather::load(&p, Format::Auto).map(|(w, _)| w));
    });
    rx.recv_timeout(Duration::from_secs(secs))
        .unwrap_or_else(|_| panic!("reading {shown} did not return within {secs} s"))
}

#[test]
fn a_fifo_is_refused_at_once_not_waited_on() {
    let dir = temp_dir("fifo");
    let fifo = dir.join("w.csv");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("mkfifo not available: skipped");
        return;
    }
    let e = load_within(&fifo, 5).unwrap_err();
    assert!(e.message.contains("not a regular file"), "{e}");
}

#[test]
fn devices_and_directories_are_refused() {
    for (p, want) in [
        ("/dev/zero", "not a regular file"),
        ("/dev/urandom", "not a regular file"),
        ("/tmp", "a directory"),
    ] {
        if !std::path::Path::new(p).exists() {
            continue;
        }
        let e = load_within(std::path::Path::new(p), 5).unwrap_err();
        assert!(e.message.contains(want), "{p}: {e}");
    }
}

#[test]
fn a_file_beyond_the_cap_is_refused_without_reading_it() {
    let dir = temp_dir("huge");
    let p = dir.join("huge.csv");
    // Sparse: no disk space, but 1 GiB to whoever reads it.
    let f = std::fs::File::create(&p).unwrap();
    f.set_len(1 << 30).unwrap();
    let t0 = Instant::now();
    let e = load_within(&p, 10).unwrap_err();
    assert!(e.message.contains("larger than 64 MiB"), "{e}");
    assert!(t0.elapsed() < Duration::from_secs(2), "{:?}", t0.elapsed());
    f.set_len(MAX_FILE_BYTES + 1).unwrap();
    assert!(load_within(&p, 10).unwrap_err().message.contains("larger"));
}

#[test]
fn a_file_of_newlines_is_refused_as_empty() {
    let dir = temp_dir("newlines");
    let p = write(&dir, "n.csv", &"\n".repeat(8 << 20));
    let e = load_within(&p, 20).unwrap_err();
    assert!(e.message.contains("format not recognised"), "{e}");
    let e = Weather::load(&p, Format::Csv).unwrap_err();
    assert!(e.message.contains("the file is empty"), "{e}");
}

/// The error for `text` written to `name` and read as `format`.
fn error(dir: &std::path::Path, name: &str, text: &str, format: Format) -> WeatherError {
    let p = write(dir, name, text);
    let Err(e) = Weather::load(&p, format) else {
        panic!("{name} read without an error")
    };
    assert_eq!(e.file, shown(&p), "{e}");
    e
}

#[test]
fn impossible_values_are_errors_naming_line_and_field() {
    let dir = temp_dir("bounds");
    type Edit = fn(&mut fmu_weather::Sample);
    let cases: [(Edit, &str, &str, &str); 6] = [
        (|r| r.dni = -500.0, "DNI (W/m^2)", "field 15 (dni)", "dni"),
        (|r| r.dni = 1e308, "DNI (W/m^2)", "field 15 (dni)", "dni"),
        (
            |r| {
                r.dhi = 2000.0;
                r.ghi = 745.0
            },
            "DHI (W/m^2)",
            "field 16 (dhi)",
            "dhi",
        ),
        (
            |r| {
                r.dhi = 900.0;
                r.ghi = 745.0
            },
            "DHI (W/m^2)",
            "field 16 (dhi)",
            "dhi",
        ),
        (
            |r| r.wind_speed = -50.0,
            "Wspd (m/s)",
            "field 22 (wind_speed)",
            "wind_speed",
        ),
        (
            |r| r.t_amb = 100_000.0,
            "Dry-bulb (C)",
            "field 7 (temp_air)",
            "t_amb",
        ),
    ];
    for (edit, tmy3_field, epw_field, csv_field) in cases {
        let k = 4000;
        let f = |i: usize| {
            let mut r = row(i);
            if i == k {
                edit(&mut r);
            }
            r
        };
        let e = error(&dir, "b.tmy3.csv", &tmy3(HOURS, f), Format::Tmy3);
        assert_eq!(
            (e.line, e.field.as_deref()),
            (Some(3 + k), Some(tmy3_field))
        );
        assert!(e.message.contains("physical range") || e.message.contains("exceeds ghi"));
        let e = error(&dir, "b.epw", &epw(HOURS, f), Format::Epw);
        assert_eq!((e.line, e.field.as_deref()), (Some(9 + k), Some(epw_field)));
        let r = f(k);
        let csv = format!(
            "time,dni,dhi,ghi,t_amb,wind_speed\n0,1,1,1,1,1\n60,{},{},{},{},{}\n",
            r.dni, r.dhi, r.ghi, r.t_amb, r.wind_speed
        );
        let e = error(&dir, "b.csv", &csv, Format::Csv);
        assert_eq!(
            (e.line, e.field.as_deref()),
            (Some(3), Some(csv_field)),
            "{e}"
        );
    }
}

#[test]
fn a_time_zone_far_from_the_longitude_is_a_warning() {
    let dir = temp_dir("tz");
    // Greensboro (79.95 W) with the sign of its UTC-5 lost.
    let text = tmy3(HOURS, row).replacen(",-5.0,", ",5.0,", 1);
    let p = write(&dir, "tz.csv", &text);
    let (w, _) = Weather::load(&p, Format::Tmy3).unwrap();
    assert_eq!(w.notes().len(), 1, "{:?}", w.notes());
    assert!(w.notes()[0].contains("UTC+5"), "{:?}", w.notes());
    let p = write(&dir, "ok.csv", &tmy3(HOURS, row));
    assert!(
        Weather::load(&p, Format::Tmy3)
            .unwrap()
            .0
            .notes()
            .is_empty()
    );
    // Through the FMU with logging off: delivered, and the call says fmi2Warning.
    let mut h = Harness::<BpvWeather>::try_instantiate("weather", None, 1, false).unwrap();
    let file = shown(&dir.join("tz.csv"));
    assert_eq!(h.set_strings(&[vr::FILE], &[&file]), OK);
    assert_eq!(h.setup(0.0, None), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.exit_init(), WARNING);
    assert!(h.last_message().unwrap().contains("time zone"));
}

#[test]
fn a_mostly_missing_column_is_an_error_not_an_invented_year() {
    let dir = temp_dir("gaps");
    let with_missing = |missing: fn(usize) -> bool| {
        tmy3(HOURS, move |k| {
            let mut r = row(k);
            if missing(k) {
                r.t_amb = -9900.0;
            }
            r
        })
    };
    // 8759 of 8760 missing.
    let e = error(&dir, "a.csv", &with_missing(|k| k != 0), Format::Tmy3);
    assert_eq!(e.field.as_deref(), Some("Dry-bulb (C)"), "{e}");
    assert!(e.message.contains("8759 consecutive"), "{e}");
    // 25 hours in a row: more than a day.
    let e = error(
        &dir,
        "b.csv",
        &with_missing(|k| (100..125).contains(&k)),
        Format::Tmy3,
    );
    assert_eq!(e.line, Some(3 + 100), "{e}");
    assert!(e.message.contains("25 consecutive"), "{e}");
    // Short gaps, but 11 % of the column.
    let e = error(&dir, "c.csv", &with_missing(|k| k % 9 == 0), Format::Tmy3);
    assert!(
        e.message.contains("974 of 8760") && e.message.contains("10 %"),
        "{e}"
    );
    // A day's gap is filled, with its warning.
    let p = write(&dir, "d.csv", &with_missing(|k| (100..124).contains(&k)));
    let (_, warnings) = Weather::load(&p, Format::Tmy3).unwrap();
    assert_eq!(warnings.len(), 1);
    assert_eq!(warnings[0].count, 24);
}

#[test]
fn file_content_in_messages_is_a_short_sanitised_excerpt() {
    let dir = temp_dir("leak");
    let secret = format!("AWS_SECRET_ACCESS_KEY={}\0HOME=/root\0", "k".repeat(200));
    for format in [Format::Epw, Format::Csv, Format::Tmy3] {
        let e = error(&dir, "environ", &secret, format);
        let text = e.to_string();
        assert!(!text.contains(&"k".repeat(50)), "{format:?}: {text}");
        assert!(
            !text.contains('\0') && !text.contains("HOME"),
            "{format:?}: {text}"
        );
    }
    // A 20 MiB header field gives a short message.
    let big = format!("LOCATION{},x\n", "y".repeat(20 << 20));
    let e = error(&dir, "big.epw", &big, Format::Epw);
    assert!(e.to_string().len() < 1000, "{} bytes", e.to_string().len());
}

#[test]
fn the_export_layer_caps_every_message() {
    // A `file` of 100 kB is quoted whole by the message; the log gets 4 kB of it.
    let mut h = Harness::<BpvWeather>::new("weather");
    let file = format!("/{}", "d".repeat(100_000));
    assert_eq!(h.set_strings(&[vr::FILE], &[&file]), OK);
    assert_eq!(h.setup(0.0, None), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.exit_init(), ERROR);
    let longest = h.log().iter().map(|r| r.message.len()).max().unwrap();
    assert!(longest < 4200, "{longest} bytes");
    assert!(
        h.log()
            .iter()
            .any(|r| r.message.contains("more bytes not shown"))
    );
}

#[test]
fn initialization_mode_reads_the_files_site_and_first_values() {
    let dir = temp_dir("init-mode");
    let p = write(&dir, "w.csv", &tmy3(HOURS, row));
    let mut h = Harness::<BpvWeather>::new("weather");
    assert_eq!(h.set_strings(&[vr::FILE], &[&shown(&p)]), OK);
    assert_eq!(h.setup(1800.0, None), OK);
    assert_eq!(h.enter_init(), OK);
    let site = [
        vr::SITE_LATITUDE,
        vr::SITE_LONGITUDE,
        vr::SITE_UTC_OFFSET,
        vr::SITE_ELEVATION,
    ];
    assert_eq!(h.get_real(&site), (OK, vec![36.1, -79.95, -5.0, 273.0]));
    // 1800 s is row 1's midpoint.
    let r = row(0);
    assert_eq!(
        h.get_real(&[vr::DNI, vr::T_AMB, vr::WIND_SPEED]),
        (OK, vec![r.dni, r.t_amb, r.wind_speed])
    );
    // Reading a parameter back needs no file; the same values after exit.
    assert_eq!(h.exit_init(), OK);
    assert_eq!(h.get_real(&site).1, vec![36.1, -79.95, -5.0, 273.0]);
}

#[test]
fn initialization_mode_get_of_an_unreadable_file_is_an_error_naming_it() {
    let mut h = Harness::<BpvWeather>::new("weather");
    assert_eq!(h.set_strings(&[vr::FILE], &["/no/such/w.epw"]), OK);
    assert_eq!(h.setup(0.0, None), OK);
    assert_eq!(h.enter_init(), OK);
    // The parameter itself reads back fine.
    assert_eq!(
        h.get_strings(&[vr::FILE]),
        (OK, vec![Some("/no/such/w.epw".to_owned())])
    );
    let (st, _) = h.get_real(&[vr::SITE_LATITUDE]);
    assert_eq!(st, ERROR);
    let m = h.last_message().unwrap();
    assert!(
        m.contains("/no/such/w.epw") && m.contains("no such file"),
        "{m}"
    );
}

#[test]
fn resource_locations_that_are_not_folders_say_why() {
    for (loc, want) in [
        ("http://example.org/fmu/resources", "scheme 'http:'"),
        ("file://server/share/resources", "remote host 'server'"),
        ("file:///r%zz", "malformed percent-escape"),
    ] {
        let mut h = Harness::<BpvWeather>::with_resources("weather", loc);
        assert_eq!(h.set_strings(&[vr::FILE], &["w.csv"]), OK);
        assert_eq!(h.setup(0.0, None), OK);
        assert_eq!(h.enter_init(), OK);
        assert_eq!(h.exit_init(), ERROR);
        let m = h.last_message().unwrap();
        assert!(m.contains(want) && m.contains("'w.csv'"), "{loc}: {m}");
        assert!(!m.contains("fmuResourceLocation missing"), "{m}");
    }
}

#[test]
fn a_file_uri_as_the_file_value_is_read() {
    let dir = temp_dir("file-uri");
    let p = write(&dir, "a b.csv", &tmy3(HOURS, row));
    let uri = format!("file://{}", shown(&p).replace(' ', "%20"));
    let mut h = Harness::<BpvWeather>::with_resources("weather", "file:///elsewhere");
    assert_eq!(h.set_strings(&[vr::FILE], &[&uri]), OK);
    h.init(0.0, None);
    assert_eq!(h.get_real(&[vr::SITE_LATITUDE]), (OK, vec![36.1]));
}

#[test]
fn states_share_the_weather_table() {
    let dir = temp_dir("shared");
    let p = write(&dir, "w.csv", &tmy3(HOURS, row));
    let mut m = BpvWeather::default();
    m.params.file = shown(&p);
    m.load(Err("no resources")).unwrap();
    let copy = m.clone();
    let (a, b) = (m.weather.as_ref().unwrap(), copy.weather.as_ref().unwrap());
    assert!(std::sync::Arc::ptr_eq(&a.0, &b.0));
    // A second load with the same file reads nothing again.
    m.load(Err("no resources")).unwrap();
    assert!(std::sync::Arc::ptr_eq(
        &m.weather.as_ref().unwrap().0,
        &copy.weather.as_ref().unwrap().0
    ));
}

#[test]
fn an_outlying_time_does_not_make_look_ups_linear() {
    // 200 000 evenly spaced rows and one far beyond: every row lands in the first
    // bucket, which a linear walk would cross for each look-up.
    let n = 200_000;
    let mut text = String::from("time,dni,dhi,ghi,t_amb,wind_speed\n");
    for k in 0..n {
        text += &format!("{k},{},1,{},1,1\n", k % 1000, k % 1000 + 1);
    }
    text += "1e9,0,0,0,0,0\n";
    let dir = temp_dir("outlier");
    let p = write(&dir, "o.csv", &text);
    let (w, _) = Weather::load(&p, Format::Csv).unwrap();
    let t0 = Instant::now();
    let mut sum = 0.0;
    for j in 0..20_000 {
        let t = (j * 9) as f64 + 0.5;
        let s = w.at(t).unwrap();
        let k = (j * 9) % 1000;
        let want = if k == 999 { 499.5 } else { k as f64 + 0.5 };
        assert_eq!(s.dni, want, "t = {t}");
        sum += s.dni;
    }
    assert!(sum > 0.0);
    assert!(t0.elapsed() < Duration::from_secs(1), "{:?}", t0.elapsed());
}
