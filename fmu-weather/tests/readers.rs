//! The readers on files written here: every format, detection, missing values,
//! interpolation at and between midpoints, the periodic wrap, and each bad input with
//! its message (file, line and field).

mod common;

use common::{epw, row, shown, temp_dir, tmy3, write};
use fmu_weather::{Format, HOURS, Sample, Weather, WeatherError, WeatherParams, YEAR};

fn load(
    p: &std::path::Path,
    f: Format,
) -> Result<(Weather, Vec<fmu_weather::Warning>), WeatherError> {
    Weather::load(p, f)
}

/// The error, with file, line and field checked against what is expected, and its
/// message (Display) containing all three.
fn expect_err(
    r: Result<(Weather, Vec<fmu_weather::Warning>), WeatherError>,
    file: &str,
    line: Option<usize>,
    field: Option<&str>,
) -> WeatherError {
    let Err(e) = r else {
        panic!("expected an error for {file}")
    };
    let text = e.to_string();
    assert_eq!(e.file, file, "{text}");
    assert_eq!(e.line, line, "{text}");
    assert_eq!(e.field.as_deref(), field, "{text}");
    assert!(text.contains(file), "{text}");
    if let Some(l) = line {
        assert!(text.contains(&format!("line {l}")), "{text}");
    }
    if let Some(f) = field {
        assert!(text.contains(&format!("field '{f}'")), "{text}");
    }
    e
}

fn assert_rows_at_midpoints(w: &Weather, f: impl Fn(usize) -> Sample) {
    for k in 0..HOURS {
        let t = (k as f64 + 0.5) * 3600.0;
        assert_eq!(w.at(t).unwrap(), f(k), "row {}", k + 1);
    }
}

#[test]
fn tmy3_reads_site_rows_and_midpoints() {
    let d = temp_dir("tmy3");
    let p = write(&d, "site.csv", &tmy3(HOURS, row));
    for fmt in [Format::Tmy3, Format::Auto] {
        let (w, warnings) = load(&p, fmt).unwrap();
        assert!(warnings.is_empty());
        assert_eq!(w.format(), Format::Tmy3);
        let s = w.site().unwrap();
        assert_eq!(
            (s.latitude, s.longitude, s.utc_offset, s.elevation),
            (36.1, -79.95, -5.0, 273.0)
        );
        assert_eq!(w.rows().len(), HOURS);
        assert_rows_at_midpoints(&w, row);
    }
}

#[test]
fn epw_reads_site_rows_and_midpoints() {
    let d = temp_dir("epw");
    let text = epw(HOURS, row);
    // The extension alone, and the content alone, both detect EPW.
    let p1 = write(&d, "site.epw", &text);
    let p2 = write(&d, "site.txt", &text);
    for (p, fmt) in [(&p1, Format::Epw), (&p1, Format::Auto), (&p2, Format::Auto)] {
        let (w, warnings) = load(p, fmt).unwrap();
        assert!(warnings.is_empty());
        assert_eq!(w.format(), Format::Epw);
        let s = w.site().unwrap();
        assert_eq!(
            (s.latitude, s.longitude, s.utc_offset, s.elevation),
            (-33.95, 151.183, 10.0, 6.0)
        );
        assert_rows_at_midpoints(&w, row);
    }
}

#[test]
fn between_midpoints_is_linear_and_the_year_wraps() {
    let d = temp_dir("linear");
    let (w, _) = load(&write(&d, "a.csv", &tmy3(HOURS, row)), Format::Auto).unwrap();
    let lerp = |a: f64, b: f64, x: f64| a + x * (b - a);
    for k in [0usize, 11, 12, 4000, HOURS - 2] {
        for frac in [0.1, 0.5, 0.9] {
            let t = (k as f64 + 0.5 + frac) * 3600.0;
            let (a, b) = (row(k), row(k + 1));
            let s = w.at(t).unwrap();
            for (got, want) in [
                (s.dni, lerp(a.dni, b.dni, frac)),
                (s.dhi, lerp(a.dhi, b.dhi, frac)),
                (s.ghi, lerp(a.ghi, b.ghi, frac)),
                (s.t_amb, lerp(a.t_amb, b.t_amb, frac)),
                (s.wind_speed, lerp(a.wind_speed, b.wind_speed, frac)),
            ] {
                assert!(
                    (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                    "k {k} {frac}: {got} vs {want}"
                );
            }
        }
    }
    // t < 1800 s: between the last row (midpoint −1800 s) and the first (1800 s).
    let (last, first) = (row(HOURS - 1), row(0));
    for t in [0.0, 900.0, 1799.0] {
        let x = (t + 1800.0) / 3600.0;
        let s = w.at(t).unwrap();
        assert!(
            (s.t_amb - lerp(last.t_amb, first.t_amb, x)).abs() < 1e-9,
            "{t}"
        );
        assert!(
            (s.wind_speed - lerp(last.wind_speed, first.wind_speed, x)).abs() < 1e-9,
            "{t}"
        );
    }
    // After the last midpoint, toward the first row of the next year.
    let s = w.at(YEAR - 900.0).unwrap();
    assert!((s.t_amb - lerp(last.t_amb, first.t_amb, 0.25)).abs() < 1e-9);
    // Multi-year runs repeat the year, exactly at midpoints.
    for k in [0usize, 100, HOURS - 1] {
        let t = (k as f64 + 0.5) * 3600.0;
        assert_eq!(w.at(t + 2.0 * YEAR).unwrap(), row(k));
        assert_eq!(w.at(t - YEAR).unwrap(), row(k));
    }
}

#[test]
fn wind_direction_turns_through_north() {
    let d = temp_dir("wdir");
    let f = |k: usize| Sample {
        wind_dir: if k.is_multiple_of(2) { 350.0 } else { 20.0 },
        ..row(k)
    };
    let (w, _) = load(&write(&d, "a.epw", &epw(HOURS, f)), Format::Auto).unwrap();
    // From 350° (row 1) to 20° (row 2): 30° clockwise through north.
    let at = |frac: f64| w.at((0.5 + frac) * 3600.0).unwrap().wind_dir;
    assert_eq!(at(0.0), 350.0);
    assert!((at(1.0 / 3.0) - 0.0).abs() < 1e-9 || (at(1.0 / 3.0) - 360.0).abs() < 1e-9);
    assert!((at(0.5) - 5.0).abs() < 1e-9, "{}", at(0.5));
    assert!((at(1.0 / 6.0) - 355.0).abs() < 1e-9);
}

#[test]
fn missing_values_are_filled_with_one_warning_per_column() {
    let d = temp_dir("missing");
    // TMY3: −9900 in DNI at three rows (two adjacent), in the dry bulb at one.
    let tm = |k: usize| {
        let mut r = row(k);
        if [10, 11, 500].contains(&k) {
            r.dni = -9900.0;
        }
        if k == 42 {
            r.t_amb = -9900.0;
        }
        r
    };
    let p = write(&d, "gaps.csv", &tmy3(HOURS, tm));
    let (w, warnings) = load(&p, Format::Auto).unwrap();
    let got: Vec<_> = warnings
        .iter()
        .map(|w| (w.column.as_str(), w.count))
        .collect();
    assert_eq!(got, vec![("DNI (W/m^2)", 3), ("Dry-bulb (C)", 1)]);
    assert!(
        warnings[0].to_string().contains(&shown(&p))
            && warnings[0].to_string().contains("3 missing values")
    );
    let rows = w.rows();
    let (a, b) = (row(9).dni, row(12).dni);
    assert!((rows[10].dni - (a + (b - a) / 3.0)).abs() < 1e-12);
    assert!((rows[11].dni - (a + 2.0 * (b - a) / 3.0)).abs() < 1e-12);
    assert!((rows[500].dni - 0.5 * (row(499).dni + row(501).dni)).abs() < 1e-12);
    assert!((rows[42].t_amb - 0.5 * (row(41).t_amb + row(43).t_amb)).abs() < 1e-12);
    assert_eq!(rows[43], row(43));

    // EPW: each field's own marker, one gap wrapping the year (a value beyond the
    // marker is impossible, not missing: tests/hardening.rs).
    let ep = |k: usize| {
        let mut r = row(k);
        if k == 0 || k == HOURS - 1 {
            r.ghi = 9999.0;
        }
        if k == 7 {
            r.dhi = 9999.0;
        }
        if k == 100 {
            r.t_amb = 99.9;
        }
        if k == 200 || k == 201 {
            r.wind_speed = 999.0;
            r.wind_dir = 999.0;
        }
        r
    };
    let p = write(&d, "gaps.epw", &epw(HOURS, ep));
    let (w, warnings) = load(&p, Format::Auto).unwrap();
    let got: Vec<_> = warnings
        .iter()
        .map(|w| (w.column.as_str(), w.count, w.marker.as_str()))
        .collect();
    assert_eq!(
        got,
        vec![
            ("field 16 (dhi)", 1, "9999"),
            ("field 14 (ghi)", 2, "9999"),
            ("field 7 (temp_air)", 1, "99.9"),
            ("field 22 (wind_speed)", 2, "999"),
            ("field 21 (wind_direction)", 2, "999"),
        ]
    );
    let rows = w.rows();
    // The gap {8759, 0} lies between rows 8758 and 1 round the year.
    let (a, b) = (row(HOURS - 2).ghi, row(1).ghi);
    assert!((rows[HOURS - 1].ghi - (a + (b - a) / 3.0)).abs() < 1e-12);
    assert!((rows[0].ghi - (a + 2.0 * (b - a) / 3.0)).abs() < 1e-12);
    assert!((rows[100].t_amb - 0.5 * (row(99).t_amb + row(101).t_amb)).abs() < 1e-12);
    for k in [200, 201] {
        assert!(rows[k].wind_speed < 999.0 && rows[k].wind_dir <= 360.0);
    }
    // Every value missing: nothing to interpolate from, an error.
    let all = |k: usize| Sample {
        dni: -9900.0,
        ..row(k)
    };
    let p = write(&d, "nodni.csv", &tmy3(HOURS, all));
    expect_err(
        load(&p, Format::Auto),
        &shown(&p),
        Some(3),
        Some("DNI (W/m^2)"),
    );
}

#[test]
fn plain_csv_interpolates_within_and_refuses_outside() {
    let d = temp_dir("csv");
    let text = "time,dni,dhi,ghi,t_amb,wind_speed\n0,0,0,0,10,1\n3600,800,100,700,20,3\n7200,400,50,350,15,2\n";
    let p = write(&d, "w.csv", text);
    let (w, warnings) = load(&p, Format::Auto).unwrap();
    assert!(warnings.is_empty() && w.site().is_none());
    assert_eq!(
        (w.format(), w.time_range()),
        (Format::Csv, Some((0.0, 7200.0)))
    );
    let s = w.at(3600.0).unwrap();
    assert_eq!(
        (s.dni, s.dhi, s.ghi, s.t_amb, s.wind_speed, s.wind_dir),
        (800.0, 100.0, 700.0, 20.0, 3.0, 0.0)
    );
    let s = w.at(900.0).unwrap();
    assert_eq!((s.dni, s.t_amb, s.wind_speed), (200.0, 12.5, 1.5));
    let s = w.at(5400.0).unwrap();
    assert_eq!((s.dni, s.ghi), (600.0, 525.0));
    for t in [-1.0, 7201.0, 1e9] {
        let e = w.at(t).unwrap_err();
        let m = e.to_string();
        assert!(m.contains(&shown(&p)) && m.contains("[0, 7200] s"), "{m}");
    }
    // Columns in any order, wind_dir optional, the user's site echoed.
    let text = "wind_dir,time,ghi,dhi,dni,wind_speed,t_amb\n350,0,1,2,3,4,5\n10,60,1,2,3,4,5\n";
    let p = write(&d, "v.csv", text);
    let params = WeatherParams {
        file: p.display().to_string(),
        format: 3,
        ..WeatherParams::default()
    };
    let (w, _) = params.load(Err("no resources")).unwrap();
    let s = w.at(30.0).unwrap();
    assert_eq!(
        (s.dni, s.dhi, s.ghi, s.t_amb, s.wind_speed),
        (3.0, 2.0, 1.0, 5.0, 4.0)
    );
    assert!((s.wind_dir - 0.0).abs() < 1e-12 || (s.wind_dir - 360.0).abs() < 1e-12);
    assert_eq!(params.site_of(&w), params.site);
}

#[test]
fn relative_paths_resolve_in_resources() {
    let d = temp_dir("resources");
    write(
        &d,
        "w.csv",
        "time,dni,dhi,ghi,t_amb,wind_speed\n0,1,1,1,1,1\n10,2,2,2,2,2\n",
    );
    let uri = format!("file://{}", d.display());
    let dir = fmu_export::resources::resources_dir(Some(uri.as_bytes())).unwrap();
    let params = WeatherParams {
        file: "w.csv".into(),
        ..WeatherParams::default()
    };
    let (w, _) = params.load(Ok(&dir)).unwrap();
    assert_eq!(w.at(5.0).unwrap().dni, 1.5);
    let empty = WeatherParams {
        file: String::new(),
        ..WeatherParams::default()
    };
    let e = empty.load(Ok(&dir)).unwrap_err();
    assert!(e.to_string().contains("'file' is empty"), "{e}");
}

#[test]
fn bad_files_name_file_line_and_field() {
    let d = temp_dir("bad");
    let f = |p: &std::path::Path| shown(p);

    // Missing file.
    let p = d.join("nope.epw");
    let e = expect_err(load(&p, Format::Auto), &f(&p), None, None);
    assert!(e.message.contains("no such file"));

    // TMY3: a short line, a non-number, a wrong date, too few and too many rows, a
    // missing column, a bad header number.
    let good = tmy3(HOURS, row);
    let mut lines: Vec<String> = good.lines().map(str::to_owned).collect();
    let edit = |i: usize, l: &mut Vec<String>, s: &str| l[i - 1] = s.to_owned();
    let mut short = lines.clone();
    edit(100, &mut short, "04/05/1988,01:00,0,1,0");
    let p = write(&d, "short.csv", &(short.join("\n") + "\n"));
    let e = expect_err(load(&p, Format::Auto), &f(&p), Some(100), None);
    assert!(e.message.contains("5 fields, expected 10"), "{e}");

    let mut nan = lines.clone();
    let mut cols: Vec<String> = nan[49].split(',').map(str::to_owned).collect();
    cols[4] = "x7".into(); // the DNI column of the fixture
    nan[49] = cols.join(",");
    let p = write(&d, "nan.csv", &(nan.join("\n") + "\n"));
    let e = expect_err(
        load(&p, Format::Auto),
        &f(&p),
        Some(50),
        Some("DNI (W/m^2)"),
    );
    assert!(e.message.contains("'x7'"), "{e}");

    let mut date = lines.clone();
    date[2 + 30] = date[2 + 30].replacen("01/02/1988", "01/03/1988", 1);
    let p = write(&d, "date.csv", &(date.join("\n") + "\n"));
    expect_err(
        load(&p, Format::Auto),
        &f(&p),
        Some(33),
        Some("Date (MM/DD/YYYY)"),
    );

    let mut hour = lines.clone();
    hour[2] = hour[2].replacen("01:00", "00:00", 1);
    let p = write(&d, "hour.csv", &(hour.join("\n") + "\n"));
    expect_err(
        load(&p, Format::Auto),
        &f(&p),
        Some(3),
        Some("Time (HH:MM)"),
    );

    let p = write(&d, "few.csv", &tmy3(HOURS - 1, row));
    let e = expect_err(load(&p, Format::Auto), &f(&p), Some(HOURS + 1), None);
    assert!(e.message.contains("8759 data rows"), "{e}");
    let p = write(&d, "many.csv", &tmy3(HOURS + 1, row));
    let e = expect_err(load(&p, Format::Auto), &f(&p), Some(HOURS + 3), None);
    assert!(e.message.contains("8761 data rows"), "{e}");

    let mut nocol = lines.clone();
    nocol[1] = nocol[1].replace("Wspd (m/s)", "Wind (m/s)");
    let p = write(&d, "nocol.csv", &(nocol.join("\n") + "\n"));
    expect_err(load(&p, Format::Tmy3), &f(&p), Some(2), Some("Wspd (m/s)"));

    edit(1, &mut lines, "723170,\"X\",NC,-5.0,136.100,-79.950,273");
    let p = write(&d, "lat.csv", &(lines.join("\n") + "\n"));
    let e = expect_err(load(&p, Format::Auto), &f(&p), Some(1), Some("latitude"));
    assert!(e.message.contains("136.1"), "{e}");

    // EPW: field count, a non-number, row count, header records.
    let good = epw(HOURS, row);
    let lines: Vec<String> = good.lines().map(str::to_owned).collect();
    let mut short = lines.clone();
    short[8 + 9] = short[8 + 9].rsplit_once(',').unwrap().0.to_owned();
    let p = write(&d, "short.epw", &(short.join("\n") + "\n"));
    let e = expect_err(load(&p, Format::Auto), &f(&p), Some(18), None);
    assert!(e.message.contains("34 fields, expected 35"), "{e}");

    let mut nan = lines.clone();
    let mut cols: Vec<String> = nan[8 + 99].split(',').map(str::to_owned).collect();
    cols[6] = "warm".into();
    nan[8 + 99] = cols.join(",");
    let p = write(&d, "nan.epw", &(nan.join("\n") + "\n"));
    expect_err(
        load(&p, Format::Auto),
        &f(&p),
        Some(108),
        Some("field 7 (temp_air)"),
    );

    let mut order = lines.clone();
    let mut cols: Vec<String> = order[8 + 5].split(',').map(str::to_owned).collect();
    cols[3] = "7".into();
    order[8 + 5] = cols.join(",");
    let p = write(&d, "order.epw", &(order.join("\n") + "\n"));
    expect_err(
        load(&p, Format::Auto),
        &f(&p),
        Some(14),
        Some("field 4 (hour)"),
    );

    let p = write(&d, "few.epw", &epw(100, row));
    let e = expect_err(load(&p, Format::Auto), &f(&p), Some(108), None);
    assert!(e.message.contains("100 data rows"), "{e}");

    let mut loc = lines.clone();
    loc[0] = "LOCATION,A,B,C,D,E,north,151.183,10.0,6".into();
    let p = write(&d, "loc.epw", &(loc.join("\n") + "\n"));
    expect_err(load(&p, Format::Auto), &f(&p), Some(1), Some("latitude"));

    let mut hdr = lines.clone();
    hdr.remove(6);
    let p = write(&d, "hdr.epw", &(hdr.join("\n") + "\n"));
    expect_err(
        load(&p, Format::Auto),
        &f(&p),
        Some(8),
        Some("DATA PERIODS"),
    );

    let p = write(
        &d,
        "notepw.epw",
        "time,dni,dhi,ghi,t_amb,wind_speed\n0,1,1,1,1,1\n",
    );
    expect_err(load(&p, Format::Auto), &f(&p), Some(1), Some("LOCATION"));

    // Plain CSV: time order, field count, a non-number, unknown and missing columns,
    // too few rows.
    let head = "time,dni,dhi,ghi,t_amb,wind_speed\n";
    let cases = [
        (
            "order.csv",
            format!("{head}0,1,1,1,1,1\n60,1,1,1,1,1\n60,1,1,1,1,1\n"),
            Some(4),
            Some("time"),
        ),
        (
            "back.csv",
            format!("{head}0,1,1,1,1,1\n60,1,1,1,1,1\n30,1,1,1,1,1\n"),
            Some(4),
            Some("time"),
        ),
        (
            "count.csv",
            format!("{head}0,1,1,1,1,1\n60,1,1,1,1\n"),
            Some(3),
            None,
        ),
        (
            "num.csv",
            format!("{head}0,1,1,1,1,1\n60,1,1,abc,1,1\n"),
            Some(3),
            Some("ghi"),
        ),
        (
            "unknown.csv",
            "time,dni,dhi,ghi,t_amb,wind_speed,rain\n0,1,1,1,1,1,0\n".into(),
            Some(1),
            Some("rain"),
        ),
        (
            "lack.csv",
            "time,dni,dhi,ghi,wind_speed\n0,1,1,1,1\n".into(),
            Some(1),
            Some("t_amb"),
        ),
        ("one.csv", format!("{head}0,1,1,1,1,1\n"), Some(2), None),
        (
            "blank.csv",
            format!("{head}0,1,1,1,1,1\n\n60,1,1,1,1,1\n"),
            Some(3),
            None,
        ),
    ];
    for (name, text, line, field) in cases {
        let p = write(&d, name, &text);
        expect_err(load(&p, Format::Csv), &f(&p), line, field);
    }

    // Nothing recognisable.
    let p = write(&d, "what.dat", "a,b,c\n1,2,3\n");
    let e = expect_err(load(&p, Format::Auto), &f(&p), Some(1), None);
    assert!(e.message.contains("format not recognised"), "{e}");
    // An empty file, whatever the format.
    let p = write(&d, "empty.csv", "");
    for fmt in [Format::Tmy3, Format::Epw, Format::Csv] {
        let e = expect_err(load(&p, fmt), &f(&p), None, None);
        assert!(e.message.contains("empty"), "{e}");
    }
}
