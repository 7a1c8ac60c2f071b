//! The three file formats: NREL TMY3 CSV, EnergyPlus EPW and the plain CSV of
//! MODEL.md §11. Each reader checks everything it relies on and reports the first
//! problem with file, line and field.

use crate::Site;
use crate::error::{Warning, WeatherError};
use crate::series::{
    HOURS, Sample, Series, Table, dhi_exceeds_ghi, fill_missing, longest_gap, out_of_bounds,
};

/// What a reader returns: the series, the site (from the header, if the format has
/// one) and a warning per column with missing values.
pub(crate) struct Parsed {
    pub series: Series,
    pub site: Option<Site>,
    pub warnings: Vec<Warning>,
}

/// The lines of a file with their 1-based numbers: line ends `\n` or `\r\n`, a UTF-8
/// byte-order mark dropped, trailing blank lines ignored (a blank line inside the
/// data is a malformed line). An iterator, so that no reader holds a table of every
/// line (a file of newlines would cost many times its size).
pub(crate) fn lines(text: &str) -> Lines<'_> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // Trailing blank lines end where the last non-blank character is.
    let end = text
        .char_indices()
        .rev()
        .find(|(_, c)| !c.is_whitespace())
        .map_or(0, |(i, c)| i + c.len_utf8());
    Lines {
        rest: Some(&text[..end]).filter(|t| !t.is_empty()),
        number: 0,
    }
}

/// See [`lines`].
#[derive(Clone)]
pub(crate) struct Lines<'a> {
    rest: Option<&'a str>,
    number: usize,
}

impl<'a> Iterator for Lines<'a> {
    type Item = (usize, &'a str);

    fn next(&mut self) -> Option<(usize, &'a str)> {
        let rest = self.rest?;
        let (line, tail) = match rest.find('\n') {
            Some(i) => (&rest[..i], Some(&rest[i + 1..])),
            None => (rest, None),
        };
        self.rest = tail;
        self.number += 1;
        Some((self.number, line.strip_suffix('\r').unwrap_or(line)))
    }
}

/// The longest excerpt of file content quoted in a message, characters.
pub const EXCERPT_CHARS: usize = 40;

/// File content as quoted in a message: at most [`EXCERPT_CHARS`] characters,
/// control characters shown as `?`, and `...` when cut, so that a wrong `file`
/// (a secret, a binary, a huge field) neither leaks into nor floods the log.
pub(crate) fn excerpt(s: &str) -> String {
    let s = s.trim();
    let mut out: String = s
        .chars()
        .take(EXCERPT_CHARS)
        .map(|c| if c.is_control() { '?' } else { c })
        .collect();
    if s.chars().nth(EXCERPT_CHARS).is_some() {
        out.push_str("...");
    }
    out
}

/// Split one CSV line into fields: commas separate, double quotes enclose a field
/// that may contain commas (`""` inside is a quote), as in the TMY3 site name.
pub(crate) fn fields(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out
}

/// A finite number, or an error naming file, line and field.
pub(crate) fn number(s: &str, file: &str, line: usize, field: &str) -> Result<f64, WeatherError> {
    match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(WeatherError::field(
            file,
            line,
            field,
            format!("'{}' is not a finite number", excerpt(s)),
        )),
    }
}

/// The site from header items, each checked against its physical range.
fn site(
    file: &str,
    line: usize,
    [lat, lon, tz, elev]: [(&str, &str); 4],
) -> Result<Site, WeatherError> {
    let get = |(name, s): (&str, &str), lo: f64, hi: f64, unit: &str| {
        let x = number(s, file, line, name)?;
        if (lo..=hi).contains(&x) {
            Ok(x)
        } else {
            Err(WeatherError::field(
                file,
                line,
                name,
                format!("{x} {unit} lies outside [{lo}, {hi}] {unit}"),
            ))
        }
    };
    Ok(Site {
        latitude: get(lat, -90.0, 90.0, "deg")?,
        longitude: get(lon, -180.0, 180.0, "deg")?,
        utc_offset: get(tz, -14.0, 14.0, "h")?,
        elevation: get(elev, -500.0, 9000.0, "m")?,
    })
}

/// Month and day (1-based) of day `d` (0-based) of a 365-day year.
fn month_day(d: usize) -> (usize, usize) {
    const DAYS: [usize; 12] = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
    let mut d = d;
    for (m, &len) in DAYS.iter().enumerate() {
        if d < len {
            return (m + 1, d + 1);
        }
        d -= len;
    }
    (12, 31)
}

/// Month, day and hour-ending (1…24) of data row `k` (0-based) of a TMY year.
fn expected_stamp(k: usize) -> (usize, usize, usize) {
    let (m, d) = month_day(k / 24);
    (m, d, k % 24 + 1)
}

/// A non-negative integer field (dates, hours).
fn integer(s: &str, file: &str, line: usize, field: &str) -> Result<usize, WeatherError> {
    s.trim().parse::<usize>().map_err(|_| {
        WeatherError::field(
            file,
            line,
            field,
            format!("'{}' is not a whole number", excerpt(s)),
        )
    })
}

/// The row-count check shared by TMY3 and EPW: `rows` data lines were read, the
/// first on line `first_line`; `end_line` is the last line of the file.
fn check_row_count(
    file: &str,
    kind: &str,
    rows: usize,
    first_line: usize,
    end_line: usize,
) -> Result<(), WeatherError> {
    if rows == HOURS {
        return Ok(());
    }
    let msg = format!(
        "{rows} data rows (lines {first_line}-{end_line}), a {kind} file has {HOURS} (one per \
         hour of a 365-day year)"
    );
    let at = if rows > HOURS {
        first_line + HOURS
    } else {
        end_line
    };
    Err(WeatherError::line(file, at, msg))
}

/// One hourly column to read: where, what it is called, its missing-value rule.
struct Column {
    index: usize,
    name: String,
    marker: &'static str,
    missing: fn(f64) -> bool,
    angle: bool,
}

/// The longest run of missing values a column may have, h: a day can be interpolated
/// across, a longer gap would invent its weather.
pub const MAX_GAP_HOURS: usize = 24;

/// The largest fraction of a column that may be missing.
pub const MAX_MISSING_FRACTION: f64 = 0.1;

/// Fill each column's missing values, warn once per column that had any, and build
/// the rows. `cols` and `values` are in the order dni, dhi, ghi, t_amb, wind_speed,
/// wind_dir.
fn hourly(
    file: &str,
    cols: &[Column; 6],
    mut values: [Vec<f64>; 6],
    first_line: usize,
) -> Result<(Series, Vec<Warning>), WeatherError> {
    let mut warnings = Vec::new();
    for (col, v) in cols.iter().zip(values.iter_mut()) {
        if let Some((start, len)) = longest_gap(v, col.missing)
            && len > MAX_GAP_HOURS
            && len < v.len()
        {
            return Err(WeatherError::field(
                file,
                first_line + start,
                &col.name,
                format!(
                    "{len} consecutive values missing (marker {}) from this line on: a gap \
                     of more than {MAX_GAP_HOURS} h cannot be filled by interpolation",
                    col.marker
                ),
            ));
        }
        let missing = v.iter().filter(|&&x| (col.missing)(x)).count();
        if missing as f64 > MAX_MISSING_FRACTION * v.len() as f64 && missing < v.len() {
            return Err(WeatherError::field(
                file,
                first_line,
                &col.name,
                format!(
                    "{missing} of {} values missing (marker {}): more than {} % of a column \
                     cannot be filled by interpolation",
                    v.len(),
                    col.marker,
                    100.0 * MAX_MISSING_FRACTION
                ),
            ));
        }
        match fill_missing(v, col.missing, col.angle) {
            None => {
                return Err(WeatherError::field(
                    file,
                    first_line,
                    &col.name,
                    format!(
                        "every value is missing (marker {}): nothing to interpolate",
                        col.marker
                    ),
                ));
            }
            Some(0) => {}
            Some(count) => warnings.push(Warning {
                file: file.to_owned(),
                column: col.name.clone(),
                count,
                marker: col.marker.to_owned(),
            }),
        }
    }
    let [dni, dhi, ghi, t_amb, wind_speed, wind_dir] = &values;
    let rows = (0..HOURS)
        .map(|k| Sample {
            dni: dni[k],
            dhi: dhi[k],
            ghi: ghi[k],
            t_amb: t_amb[k],
            wind_speed: wind_speed[k],
            wind_dir: wind_dir[k],
        })
        .collect();
    Ok((Series::Hourly(rows), warnings))
}

/// Read the six columns of the data lines into vectors (in `cols` order), checking
/// field counts; `stamp` checks the row's date and hour.
fn read_rows<'a>(
    file: &str,
    data: impl Iterator<Item = (usize, &'a str)>,
    n_fields: usize,
    cols: &[Column; 6],
    mut stamp: impl FnMut(&[String], usize, usize) -> Result<(), WeatherError>,
) -> Result<[Vec<f64>; 6], WeatherError> {
    let mut values: [Vec<f64>; 6] = Default::default();
    for v in &mut values {
        v.reserve(HOURS);
    }
    for (k, (n, line)) in data.enumerate() {
        let f = fields(line);
        if f.len() != n_fields {
            return Err(WeatherError::line(
                file,
                n,
                format!("{} fields, expected {n_fields}", f.len()),
            ));
        }
        stamp(&f, n, k)?;
        for (i, (col, v)) in cols.iter().zip(values.iter_mut()).enumerate() {
            let x = number(&f[col.index], file, n, &col.name)?;
            if !(col.missing)(x)
                && let Some(why) = out_of_bounds(i, x)
            {
                return Err(WeatherError::field(file, n, &col.name, why));
            }
            v.push(x);
        }
        let (dhi, ghi) = (values[1][k], values[2][k]);
        if !(cols[1].missing)(dhi)
            && !(cols[2].missing)(ghi)
            && let Some(why) = dhi_exceeds_ghi(dhi, ghi)
        {
            return Err(WeatherError::field(file, n, &cols[1].name, why));
        }
    }
    Ok(values)
}

/// How many lines `rest` has and the number of the last (`before` if none).
fn count(rest: &Lines<'_>, before: usize) -> (usize, usize) {
    rest.clone().fold((0, before), |(c, _), (n, _)| (c + 1, n))
}

/// NREL TMY3 CSV: line 1 the site (USAF, name, state, TZ, latitude, longitude,
/// elevation), line 2 the column names, then 8760 hourly rows. Columns are found by
/// name. −9900 marks a missing value.
pub(crate) fn tmy3(file: &str, text: &str) -> Result<Parsed, WeatherError> {
    let mut ls = lines(text);
    let Some((n1, l1)) = ls.next() else {
        return Err(WeatherError::file(file, "the file is empty"));
    };
    let h = fields(l1);
    if h.len() != 7 {
        return Err(WeatherError::line(
            file,
            n1,
            format!(
                "{} fields, a TMY3 site header has 7 (USAF, name, state, TZ, latitude, \
                 longitude, elevation)",
                h.len()
            ),
        ));
    }
    let site = site(
        file,
        n1,
        [
            ("latitude", &h[4]),
            ("longitude", &h[5]),
            ("TZ", &h[3]),
            ("elevation", &h[6]),
        ],
    )?;
    let Some((n2, l2)) = ls.next() else {
        return Err(WeatherError::line(
            file,
            2,
            "missing: the TMY3 column names",
        ));
    };
    let names: Vec<String> = fields(l2).iter().map(|s| s.trim().to_owned()).collect();
    let find = |name: &str| {
        names.iter().position(|c| c == name).ok_or_else(|| {
            WeatherError::field(file, n2, name, "no such column in the TMY3 column names")
        })
    };
    // The marker itself: another impossible value is an error, not a gap to fill.
    let missing: fn(f64) -> bool = |x| x == -9900.0;
    let col = |name: &str, angle: bool| -> Result<Column, WeatherError> {
        Ok(Column {
            index: find(name)?,
            name: name.to_owned(),
            marker: "-9900",
            missing,
            angle,
        })
    };
    let cols = [
        col("DNI (W/m^2)", false)?,
        col("DHI (W/m^2)", false)?,
        col("GHI (W/m^2)", false)?,
        col("Dry-bulb (C)", false)?,
        col("Wspd (m/s)", false)?,
        col("Wdir (degrees)", true)?,
    ];
    let (date, time) = (find("Date (MM/DD/YYYY)")?, find("Time (HH:MM)")?);
    let (rows, end) = count(&ls, n2);
    check_row_count(file, "TMY3", rows, 3, end)?;
    let stamp = |f: &[String], n: usize, k: usize| {
        let (m, d, hr) = expected_stamp(k);
        let bad_date = |what: &str| {
            WeatherError::field(
                file,
                n,
                "Date (MM/DD/YYYY)",
                format!(
                    "'{}' {what}; data row {} of a TMY3 year is {m:02}/{d:02}",
                    excerpt(&f[date]),
                    k + 1
                ),
            )
        };
        let parts: Vec<&str> = f[date].trim().split('/').collect();
        if parts.len() != 3 {
            return Err(bad_date("is not MM/DD/YYYY"));
        }
        let (fm, fd) = (
            integer(parts[0], file, n, "Date (MM/DD/YYYY)")?,
            integer(parts[1], file, n, "Date (MM/DD/YYYY)")?,
        );
        if (fm, fd) != (m, d) {
            return Err(bad_date("is out of order"));
        }
        let hm: Vec<&str> = f[time].trim().split(':').collect();
        let ok =
            hm.len() == 2 && hm[0].parse::<usize>() == Ok(hr) && hm[1].parse::<usize>() == Ok(0);
        if !ok {
            return Err(WeatherError::field(
                file,
                n,
                "Time (HH:MM)",
                format!(
                    "'{}': data row {} of a TMY3 year ends at {hr:02}:00",
                    excerpt(&f[time]),
                    k + 1
                ),
            ));
        }
        Ok(())
    };
    let values = read_rows(file, ls, names.len(), &cols, stamp)?;
    let (series, warnings) = hourly(file, &cols, values, 3)?;
    Ok(Parsed {
        series,
        site: Some(site),
        warnings,
    })
}

/// Fields per EPW data line.
pub const EPW_FIELDS: usize = 35;

/// EnergyPlus EPW: line 1 `LOCATION,city,state,country,source,WMO,latitude,longitude,
/// TZ,elevation`, lines 2-8 the other header records ending with `DATA PERIODS`, then
/// 8760 hourly lines of 35 fields. Fields used (1-based, as pvlib's `read_epw` names
/// them): 2 month, 3 day, 4 hour, 7 `temp_air`, 14 `ghi`, 15 `dni`, 16 `dhi`,
/// 21 `wind_direction`, 22 `wind_speed`. Missing values are the field's marker in the
/// EnergyPlus weather-file definition: 99.9 for the dry bulb, 9999 for radiation, 999
/// for wind direction and speed. EnergyPlus takes anything at or above it as missing;
/// here another value beyond the physical range is an error, since filling it would
/// hide a broken file.
pub(crate) fn epw(file: &str, text: &str) -> Result<Parsed, WeatherError> {
    let mut ls = lines(text);
    let Some((n1, l1)) = ls.next() else {
        return Err(WeatherError::file(file, "the file is empty"));
    };
    let h = fields(l1);
    if !h[0].trim().eq_ignore_ascii_case("LOCATION") {
        return Err(WeatherError::field(
            file,
            n1,
            "LOCATION",
            format!(
                "an EPW file starts with a LOCATION record, not '{}'",
                excerpt(&h[0])
            ),
        ));
    }
    if h.len() != 10 {
        return Err(WeatherError::line(
            file,
            n1,
            format!(
                "{} fields, an EPW LOCATION record has 10 (LOCATION, city, state, country, \
                 source, WMO, latitude, longitude, TZ, elevation)",
                h.len()
            ),
        ));
    }
    let site = site(
        file,
        n1,
        [
            ("latitude", &h[6]),
            ("longitude", &h[7]),
            ("TZ", &h[8]),
            ("elevation", &h[9]),
        ],
    )?;
    let Some((n8, l8)) = ls.nth(6) else {
        return Err(WeatherError::line(
            file,
            lines(text).count() + 1,
            "the EPW header has 8 lines; the file ends before",
        ));
    };
    let dp = fields(l8);
    if !dp[0].trim().eq_ignore_ascii_case("DATA PERIODS") {
        return Err(WeatherError::field(
            file,
            n8,
            "DATA PERIODS",
            format!(
                "line 8 of an EPW header is the DATA PERIODS record, not '{}'",
                excerpt(&dp[0])
            ),
        ));
    }
    if let Some(per_hour) = dp.get(2) {
        let r = number(per_hour, file, n8, "records per hour")?;
        if r != 1.0 {
            return Err(WeatherError::field(
                file,
                n8,
                "records per hour",
                format!("{r}: only hourly EPW files (1 record per hour) are read"),
            ));
        }
    }
    let col = |field: usize, name: &str, marker: &'static str, missing: fn(f64) -> bool| Column {
        index: field - 1,
        name: format!("field {field} ({name})"),
        marker,
        missing,
        angle: field == 21,
    };
    let cols = [
        col(15, "dni", "9999", |x| x == 9999.0),
        col(16, "dhi", "9999", |x| x == 9999.0),
        col(14, "ghi", "9999", |x| x == 9999.0),
        col(7, "temp_air", "99.9", |x| x == 99.9),
        col(22, "wind_speed", "999", |x| x == 999.0),
        col(21, "wind_direction", "999", |x| x == 999.0),
    ];
    let (rows, end) = count(&ls, n8);
    check_row_count(file, "EPW", rows, 9, end)?;
    let stamp = |f: &[String], n: usize, k: usize| {
        let (m, d, hr) = expected_stamp(k);
        for (idx, name, want) in [
            (1, "field 2 (month)", m),
            (2, "field 3 (day)", d),
            (3, "field 4 (hour)", hr),
        ] {
            let got = integer(&f[idx], file, n, name)?;
            if got != want {
                return Err(WeatherError::field(
                    file,
                    n,
                    name,
                    format!(
                        "{got}: data row {} of an EPW year is month {m}, day {d}, hour {hr}",
                        k + 1
                    ),
                ));
            }
        }
        Ok(())
    };
    let values = read_rows(file, ls, EPW_FIELDS, &cols, stamp)?;
    let (series, warnings) = hourly(file, &cols, values, 9)?;
    Ok(Parsed {
        series,
        site: Some(site),
        warnings,
    })
}

/// The plain CSV's columns; `wind_dir` is optional.
pub const CSV_COLUMNS: [&str; 7] = [
    "time",
    "dni",
    "dhi",
    "ghi",
    "t_amb",
    "wind_speed",
    "wind_dir",
];

/// Plain CSV: header naming the columns `time,dni,dhi,ghi,t_amb,wind_speed` in any
/// order, optionally `wind_dir` (absent: 0, which EPW uses for calm/undefined), no
/// other; then at least two rows at strictly increasing times (s, FMI time). No
/// missing-value markers: every field is a finite number. No site header.
pub(crate) fn csv(file: &str, text: &str) -> Result<Parsed, WeatherError> {
    let mut ls = lines(text);
    let Some((n1, l1)) = ls.next() else {
        return Err(WeatherError::file(file, "the file is empty"));
    };
    let names: Vec<String> = fields(l1).iter().map(|s| s.trim().to_owned()).collect();
    let mut index = [None; 7];
    for (i, name) in names.iter().enumerate() {
        let Some(c) = CSV_COLUMNS.iter().position(|c| c == name) else {
            return Err(WeatherError::field(
                file,
                n1,
                &excerpt(name),
                format!("unknown column; the columns are {}", CSV_COLUMNS.join(", ")),
            ));
        };
        if index[c].is_some() {
            return Err(WeatherError::field(file, n1, name, "column given twice"));
        }
        index[c] = Some(i);
    }
    for (c, name) in CSV_COLUMNS.iter().enumerate().take(6) {
        if index[c].is_none() {
            return Err(WeatherError::field(
                file,
                n1,
                name,
                "required column missing from the header",
            ));
        }
    }
    let (n_rows, end) = count(&ls, n1);
    if n_rows < 2 {
        return Err(WeatherError::line(
            file,
            end,
            format!("{n_rows} data rows: at least 2 are needed to interpolate"),
        ));
    }
    let mut times: Vec<f64> = Vec::new();
    let mut rows: Vec<Sample> = Vec::new();
    // A failed allocation is an error, never an abort of the host process.
    if times.try_reserve_exact(n_rows).is_err() || rows.try_reserve_exact(n_rows).is_err() {
        return Err(WeatherError::file(
            file,
            format!("not enough memory for its {n_rows} rows"),
        ));
    }
    for (n, line) in ls {
        let f = fields(line);
        if f.len() != names.len() {
            return Err(WeatherError::line(
                file,
                n,
                format!("{} fields, the header has {}", f.len(), names.len()),
            ));
        }
        let get = |c: usize| match index[c] {
            Some(i) => number(&f[i], file, n, CSV_COLUMNS[c]),
            None => Ok(0.0),
        };
        let t = get(0)?;
        if let Some(&prev) = times.last()
            && t <= prev
        {
            return Err(WeatherError::field(
                file,
                n,
                "time",
                format!("{t} s does not follow {prev} s on the line before: times must increase"),
            ));
        }
        let mut v = [0.0; 6];
        for (i, x) in v.iter_mut().enumerate() {
            *x = get(i + 1)?;
            if let Some(why) = out_of_bounds(i, *x) {
                return Err(WeatherError::field(file, n, CSV_COLUMNS[i + 1], why));
            }
        }
        let [dni, dhi, ghi, t_amb, wind_speed, wind_dir] = v;
        if let Some(why) = dhi_exceeds_ghi(dhi, ghi) {
            return Err(WeatherError::field(file, n, "dhi", why));
        }
        times.push(t);
        rows.push(Sample {
            dni,
            dhi,
            ghi,
            t_amb,
            wind_speed,
            wind_dir,
        });
    }
    Ok(Parsed {
        series: Series::Table(Table::new(times, rows)),
        site: None,
        warnings: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_honour_quotes() {
        assert_eq!(
            fields(r#"723170,"GREENSBORO, PIEDMONT ""TRIAD""",NC,-5.0"#),
            vec!["723170", r#"GREENSBORO, PIEDMONT "TRIAD""#, "NC", "-5.0"]
        );
        assert_eq!(fields("a,,b"), vec!["a", "", "b"]);
        assert_eq!(fields(""), vec![""]);
    }

    #[test]
    fn lines_drop_bom_cr_and_trailing_blanks() {
        let l: Vec<_> = lines("\u{feff}a\r\nb\n\n  \n").collect();
        assert_eq!(l, vec![(1, "a"), (2, "b")]);
        let l: Vec<_> = lines("a\n\nb\n").collect();
        assert_eq!(l, vec![(1, "a"), (2, ""), (3, "b")]);
        assert_eq!(lines("\n\n \r\n").count(), 0);
    }

    #[test]
    fn stamps_follow_the_calendar() {
        assert_eq!(expected_stamp(0), (1, 1, 1));
        assert_eq!(expected_stamp(23), (1, 1, 24));
        assert_eq!(expected_stamp(24), (1, 2, 1));
        assert_eq!(expected_stamp(59 * 24), (3, 1, 1)); // no 29 February
        assert_eq!(expected_stamp(HOURS - 1), (12, 31, 24));
    }

    #[test]
    fn numbers_must_be_finite() {
        assert_eq!(number(" 12.5 ", "f", 3, "x"), Ok(12.5));
        for bad in ["", "abc", "NaN", "inf", "1,5"] {
            let e = number(bad, "f", 3, "x").unwrap_err();
            assert_eq!((e.line, e.field.as_deref()), (Some(3), Some("x")), "{bad}");
        }
    }
}
