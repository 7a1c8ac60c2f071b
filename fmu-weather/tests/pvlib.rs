//! Against pvlib: its two bundled TMY3 files (row count, header site, annual sums
//! computed here independently, and every midpoint equal to what
//! `pvlib.iotools.read_tmy3` reads), and an EPW fixture read by `read_epw` (which
//! checks the field numbering). Skipped, saying so, when the project's `.venv` (made
//! by `make venv`, which `make test` runs first) is absent.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use fmu_weather::{Format, HOURS, Sample, Weather, YEAR};

/// The workspace's `.venv` and its pvlib data folder, if both exist.
fn venv() -> Option<(PathBuf, PathBuf)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()?
        .join(".venv");
    let lib = std::fs::read_dir(root.join("lib")).ok()?;
    for entry in lib.flatten() {
        let data = entry.path().join("site-packages/pvlib/data");
        if entry.file_name().to_string_lossy().starts_with("python") && data.is_dir() {
            return Some((root.join("bin/python"), data));
        }
    }
    None
}

/// pvlib's reading of `path` (`read_tmy3` or `read_epw`): the six columns per row and
/// the site, or `None` if the interpreter cannot run.
fn pvlib_read(python: &Path, reader: &str, path: &Path) -> Option<(Vec<Sample>, [f64; 4])> {
    let script = format!(
        "import sys, pvlib.iotools as io\n\
         d, m = io.{reader}(sys.argv[1], map_variables=True) if '{reader}' == 'read_tmy3' \
             else io.{reader}(sys.argv[1])\n\
         alt = m.get('altitude')\n\
         print(m['latitude'], m['longitude'], m['TZ'], alt)\n\
         for r in d[['dni', 'dhi', 'ghi', 'temp_air', 'wind_speed', 'wind_direction']].itertuples(index=False):\n\
         \x20   print(*r)\n"
    );
    let out = Command::new(python)
        .arg("-c")
        .arg(script)
        .arg(path)
        .output()
        .ok()?;
    assert!(
        out.status.success(),
        "pvlib failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    let nums = |l: &str| -> Vec<f64> { l.split_whitespace().map(|x| x.parse().unwrap()).collect() };
    let site = nums(lines.next().unwrap());
    let rows = lines
        .map(|l| {
            let v = nums(l);
            Sample {
                dni: v[0],
                dhi: v[1],
                ghi: v[2],
                t_amb: v[3],
                wind_speed: v[4],
                wind_dir: v[5],
            }
        })
        .collect();
    Some((rows, [site[0], site[1], site[2], site[3]]))
}

/// Equal to the printed precision of the files (one decimal at most).
fn same(a: &Sample, b: &Sample) -> bool {
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * x.abs().max(1.0);
    close(a.dni, b.dni)
        && close(a.dhi, b.dhi)
        && close(a.ghi, b.ghi)
        && close(a.t_amb, b.t_amb)
        && close(a.wind_speed, b.wind_speed)
        && close(a.wind_dir, b.wind_dir)
}

/// The header site and the DNI, DHI, GHI column sums, by plain string splitting.
fn independent(path: &Path) -> ([f64; 4], [f64; 3], usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    // USAF,"NAME",ST,TZ,lat,lon,elev: the name is quoted and has no comma in these
    // files, so the numbers are the last four fields.
    let h: Vec<&str> = lines.next().unwrap().split(',').collect();
    let n = h.len();
    let site = [h[n - 3], h[n - 2], h[n - 4], h[n - 1]].map(|s| s.parse::<f64>().unwrap());
    let names: Vec<&str> = lines.next().unwrap().split(',').collect();
    let idx = ["DNI (W/m^2)", "DHI (W/m^2)", "GHI (W/m^2)"]
        .map(|c| names.iter().position(|x| *x == c).unwrap());
    let mut sums = [0.0; 3];
    let mut rows = 0;
    for l in lines.filter(|l| !l.trim().is_empty()) {
        let f: Vec<&str> = l.split(',').collect();
        for (s, &i) in sums.iter_mut().zip(&idx) {
            *s += f[i].parse::<f64>().unwrap();
        }
        rows += 1;
    }
    (site, sums, rows)
}

#[test]
fn bundled_tmy3_files_match_pvlib() {
    let Some((python, data)) = venv() else {
        eprintln!("skipped: no .venv with pvlib (run `make venv`)");
        return;
    };
    for name in ["723170TYA.CSV", "703165TY.csv"] {
        let path = data.join(name);
        let (w, warnings) = Weather::load(&path, Format::Auto).unwrap();
        assert_eq!(w.format(), Format::Tmy3);
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(w.rows().len(), HOURS);

        let (site, sums, rows) = independent(&path);
        assert_eq!(rows, HOURS, "{name}");
        let s = w.site().unwrap();
        assert_eq!(
            [s.latitude, s.longitude, s.utc_offset, s.elevation],
            site,
            "{name}"
        );
        if name == "723170TYA.CSV" {
            assert_eq!(site, [36.1, -79.95, -5.0, 273.0]);
        }

        // The annual sums at the midpoints, and the integral of the interpolation (a
        // 600 s trapezoid is exact: the kinks at the midpoints are on its grid), which
        // for a periodic piecewise-linear signal equals 3600 s times the row sum.
        let mut mid = [0.0; 3];
        for k in 0..HOURS {
            let x = w.at((k as f64 + 0.5) * 3600.0).unwrap();
            for (m, v) in mid.iter_mut().zip([x.dni, x.dhi, x.ghi]) {
                *m += v;
            }
        }
        let mut integral = [0.0; 3];
        let n = (YEAR / 600.0) as usize;
        for i in 0..n {
            let x = w.at(i as f64 * 600.0).unwrap();
            for (m, v) in integral.iter_mut().zip([x.dni, x.dhi, x.ghi]) {
                *m += v * 600.0;
            }
        }
        for c in 0..3 {
            assert!(sums[c] > 1e5, "{name}: column {c} sum {}", sums[c]);
            assert_eq!(mid[c], sums[c], "{name} column {c}");
            let rel = (integral[c] / 3600.0 - sums[c]).abs() / sums[c];
            assert!(rel < 1e-12, "{name} column {c}: integral off by {rel:e}");
        }

        let Some((pv, pv_site)) = pvlib_read(&python, "read_tmy3", &path) else {
            eprintln!("skipped the pvlib comparison: the venv's python does not run");
            continue;
        };
        assert_eq!(pv.len(), HOURS);
        assert_eq!(pv_site, site);
        for (k, want) in pv.iter().enumerate() {
            let got = w.at((k as f64 + 0.5) * 3600.0).unwrap();
            assert!(
                same(&got, want),
                "{name} row {}: {got:?} vs pvlib {want:?}",
                k + 1
            );
        }
        let pv_sums = [0, 1, 2].map(|c| pv.iter().map(|r| [r.dni, r.dhi, r.ghi][c]).sum::<f64>());
        for c in 0..3 {
            assert!(
                (pv_sums[c] - mid[c]).abs() <= 1e-3 * pv_sums[c],
                "{name} column {c}"
            );
        }
    }
}

#[test]
fn epw_fields_are_where_pvlib_reads_them() {
    let Some((python, _)) = venv() else {
        eprintln!("skipped: no .venv with pvlib (run `make venv`)");
        return;
    };
    let dir = common::temp_dir("pvlib-epw");
    let path = common::write(&dir, "fixture.epw", &common::epw(HOURS, common::row));
    let (w, _) = Weather::load(&path, Format::Auto).unwrap();
    let Some((pv, pv_site)) = pvlib_read(&python, "read_epw", &path) else {
        eprintln!("skipped: the venv's python does not run");
        return;
    };
    let s = w.site().unwrap();
    assert_eq!(
        pv_site,
        [s.latitude, s.longitude, s.utc_offset, s.elevation]
    );
    assert_eq!(pv.len(), HOURS);
    for (k, want) in pv.iter().enumerate() {
        let got = w.at((k as f64 + 0.5) * 3600.0).unwrap();
        assert!(same(&got, want), "row {}: {got:?} vs pvlib {want:?}", k + 1);
        assert!(same(&got, &common::row(k)));
    }
}
