//! BpvWeather's data core (MODEL.md §11): reads an NREL TMY3 CSV, an EnergyPlus EPW or
//! a plain CSV and gives the weather at any FMI time in O(1). Plain Rust, FMI-free
//! except for [`fmu_export::Problem`] in parameter validation.
//!
//! - Time: 0 is 1 January 00:00 local standard time of the file's site. TMY3/EPW row
//!   k (1…8760) is the hour-ending average of [(k − 1)·3600, k·3600) s and sits at its
//!   midpoint (k − 0.5)·3600 s; values are linear between midpoints and periodic over
//!   the 8760-hour year (before 1800 s: between the last row and the first; multi-year
//!   runs repeat). Plain CSV: linear between its rows, an error outside them.
//! - Wind direction is interpolated along the shorter arc ([`series::lerp_angle`]).
//! - Missing values (TMY3 −9900; EPW 9999 radiation, 99.9 dry bulb, 999 wind) are
//!   filled linearly between the nearest valid neighbours, wrapping round the year,
//!   with one [`Warning`] per column.
//! - Every problem is a [`WeatherError`] naming the file, line and field; nothing
//!   panics and nothing reads as a silent zero.
//!
//! Use: [`WeatherParams::validate`], then [`WeatherParams::load`] with the FMU's
//! resources folder (see [`fmu_export::resources`]), then
//! [`Weather::at`] per step and [`Weather::site`] for the calculated parameters.
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod error;
pub mod fmu;
mod readers;
pub mod series;

use std::path::{Path, PathBuf};

use fmu_export::Problem;
use serde::{Deserialize, Serialize};

pub use error::{Warning, WeatherError};
pub use fmu::BpvWeather;
pub use readers::{CSV_COLUMNS, EPW_FIELDS};
pub use series::{HOURS, OutOfRange, Sample, Series, YEAR};

// The 34 FMI 2.0 C symbols, only when the packager builds the cdylib; their `unsafe`
// lives in fmu-export.
#[cfg(feature = "export")]
fmu_export::export_fmu!(BpvWeather);
#[cfg(feature = "export3")]
fmu_export::export_fmu3!(BpvWeather);

/// The site of the weather data, from the file header (TMY3, EPW).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Site {
    /// Latitude, degrees north.
    pub latitude: f64,
    /// Longitude, degrees east (west negative).
    pub longitude: f64,
    /// Local standard time minus UTC, hours.
    pub utc_offset: f64,
    /// Elevation, m.
    pub elevation: f64,
}

fmu_export::declare_choices! {
    /// The file format (`format`).
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
    pub enum Format {
        /// By extension and content.
        Auto = 0 => "auto", "by extension and content";
        /// NREL TMY3 CSV.
        Tmy3 = 1 => "tmy3", "NREL TMY3 CSV";
        /// EnergyPlus EPW.
        Epw = 2 => "epw", "EnergyPlus EPW";
        /// Plain CSV `time,dni,dhi,ghi,t_amb,wind_speed[,wind_dir]`.
        Csv = 3 => "csv", "plain CSV time,dni,dhi,ghi,t_amb,wind_speed[,wind_dir]";
    }
}

impl Format {
    /// The allowed values, for messages and the variable's description.
    pub const ALLOWED: &'static str = "0 (auto), 1 (TMY3), 2 (EPW) or 3 (CSV)";

    /// Decide [`Format::Auto`] from the extension and the first two lines: `.epw` or
    /// a `LOCATION` record is EPW, a line 2 beginning `Date (MM/DD/YYYY)` is TMY3, a
    /// line 1 beginning with the field `time` is the plain CSV.
    fn detect(file: &str, text: &str) -> Result<Self, WeatherError> {
        let ext = Path::new(file)
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("");
        let first = |n: usize| {
            readers::lines(text)
                .nth(n)
                .map(|(_, l)| readers::fields(l)[0].trim().to_owned())
                .unwrap_or_default()
        };
        if ext.eq_ignore_ascii_case("epw") || first(0).eq_ignore_ascii_case("LOCATION") {
            Ok(Self::Epw)
        } else if first(1) == "Date (MM/DD/YYYY)" {
            Ok(Self::Tmy3)
        } else if first(0) == "time" {
            Ok(Self::Csv)
        } else {
            Err(WeatherError::line(
                file,
                1,
                "format not recognised: not an EPW file (LOCATION record on line 1), nor TMY3 \
                 (column names beginning 'Date (MM/DD/YYYY)' on line 2), nor plain CSV (header \
                 time,dni,dhi,ghi,t_amb,wind_speed); set 'format'",
            ))
        }
    }
}

/// The default of `file`: pvlib's copy of the NREL TMY3 file of Greensboro, NC, which
/// ships in the FMU's `resources/`. An empty default would make the FMU refuse to
/// initialise on its own defaults, which is what checkers, `fmpy simulate` and
/// importers that cannot set a String (OMSimulator, fmpy.ssp) do.
pub const DEFAULT_FILE: &str = "723170TYA.CSV";

/// The parameters of BpvWeather, named after the FMI variables (`.` → `_`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeatherParams {
    /// `file`: absolute, or relative to the FMU's `resources/` folder.
    pub file: String,
    /// `format`: see [`Format`].
    pub format: i32,
    /// `site.*` as set by the user: echoed for the plain CSV, which has no header.
    pub site: Site,
}

impl Default for WeatherParams {
    /// The INTERFACE.md defaults; the site is the plant's default site (23.5° N,
    /// 120° E, UTC+8, sea level).
    fn default() -> Self {
        Self {
            file: DEFAULT_FILE.to_owned(),
            format: Format::Auto as i32,
            site: Site {
                latitude: 23.5,
                longitude: 120.0,
                utc_offset: 8.0,
                elevation: 0.0,
            },
        }
    }
}

impl WeatherParams {
    /// Every problem of the parameters that can be seen without reading the file
    /// (the file's own problems come from [`WeatherParams::load`]).
    pub fn validate(&self) -> Vec<Problem> {
        let mut v = Vec::new();
        if self.file.trim().is_empty() {
            v.push(Problem::new(
                "file",
                "\"\"",
                "is empty: name a TMY3, EPW or CSV weather file",
            ));
        }
        if Format::try_from(self.format).is_err() {
            v.push(Problem::new(
                "format",
                self.format,
                format!("must be {}", Format::ALLOWED),
            ));
        }
        let s = &self.site;
        for (name, x, lo, hi, unit) in [
            ("site.latitude", s.latitude, -90.0, 90.0, "deg"),
            ("site.longitude", s.longitude, -180.0, 180.0, "deg"),
            ("site.utc_offset", s.utc_offset, -14.0, 14.0, "h"),
            ("site.elevation", s.elevation, -500.0, 9000.0, "m"),
        ] {
            if !(lo..=hi).contains(&x) {
                v.push(Problem::new(
                    name,
                    x,
                    format!("must lie in [{lo}, {hi}] {unit}"),
                ));
            }
        }
        v
    }

    /// Resolve `file` against `resources` (the FMU's resources folder, or why there
    /// is none) and read it (see [`Weather::load`]).
    pub fn load(
        &self,
        resources: Result<&Path, &str>,
    ) -> Result<(Weather, Vec<Warning>), WeatherError> {
        let path = resolve_path(&self.file, resources)?;
        let format = Format::try_from(self.format).map_err(|_| {
            WeatherError::file(
                &path.display().to_string(),
                format!("format = {} must be {}", self.format, Format::ALLOWED),
            )
        })?;
        Weather::load(&path, format)
    }

    /// The site to report as `site.*`: the file's, or for the plain CSV the user's.
    pub fn site_of(&self, weather: &Weather) -> Site {
        weather.site().unwrap_or(self.site)
    }
}

/// The path of `file`: a `file:` URI decoded, an absolute path as given, a relative
/// one against `resources` (the FMU's resources folder, or why there is none).
pub fn resolve_path(file: &str, resources: Result<&Path, &str>) -> Result<PathBuf, WeatherError> {
    if file.trim().is_empty() {
        return Err(WeatherError::file(
            file,
            "parameter 'file' is empty: name a TMY3, EPW or CSV weather file",
        ));
    }
    if file
        .get(..5)
        .is_some_and(|s| s.eq_ignore_ascii_case("file:"))
    {
        return fmu_export::resources::file_uri_to_path(file)
            .map_err(|why| WeatherError::file(file, format!("the URI {why}")));
    }
    let p = Path::new(file);
    if p.is_absolute() {
        return Ok(p.to_path_buf());
    }
    match resources {
        Ok(dir) => Ok(dir.join(p)),
        Err(why) => Err(WeatherError::file(
            file,
            format!(
                "a relative path needs the FMU's resources folder, and there is none: {why}; \
                 give an absolute path"
            ),
        )),
    }
}

/// The largest weather file read, bytes. A TMY3 or EPW year is about 1.7 MB and a
/// year of minute values as plain CSV about 25 MB; the cap keeps a wrong `file`
/// (a device, a huge log) from exhausting memory.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// The bytes of `path`: a regular file of at most [`MAX_FILE_BYTES`], read without
/// blocking on a FIFO and without aborting when memory is short.
fn read_capped(path: &Path) -> Result<Vec<u8>, WeatherError> {
    use std::io::Read;
    let file = path.display().to_string();
    let io_error = |e: std::io::Error| {
        let why = match e.kind() {
            std::io::ErrorKind::NotFound => "no such file".to_owned(),
            _ => format!("cannot be read: {e}"),
        };
        WeatherError::file(&file, why)
    };
    let not_regular = |meta: &std::fs::Metadata| {
        let ft = meta.file_type();
        let what = if ft.is_dir() {
            "a directory"
        } else {
            "not a regular file (a FIFO, socket or device)"
        };
        WeatherError::file(&file, format!("is {what}: name a weather file"))
    };
    // Checked before opening: opening a FIFO blocks until a writer appears.
    let meta = std::fs::metadata(path).map_err(io_error)?;
    if !meta.is_file() {
        return Err(not_regular(&meta));
    }
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // O_NONBLOCK: should the path become a FIFO after the check, open returns.
        options.custom_flags(0o4000);
    }
    let f = options.open(path).map_err(io_error)?;
    let meta = f.metadata().map_err(io_error)?;
    if !meta.is_file() {
        return Err(not_regular(&meta));
    }
    let too_big = || {
        WeatherError::file(
            &file,
            format!(
                "is larger than {} MiB, the most a weather file may have (a TMY3 or EPW year \
                 is about 1.7 MB)",
                MAX_FILE_BYTES >> 20
            ),
        )
    };
    if meta.len() > MAX_FILE_BYTES {
        return Err(too_big());
    }
    let mut bytes = Vec::new();
    // The size may be 0 (procfs) or grow while read: the cap is enforced on the read.
    bytes
        .try_reserve_exact(meta.len() as usize + 1)
        .map_err(|_| WeatherError::file(&file, "not enough memory to read it"))?;
    let read = f
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io_error)?;
    if read as u64 > MAX_FILE_BYTES {
        return Err(too_big());
    }
    Ok(bytes)
}

/// A weather file read into memory. Deserialized (an FMU state) only when its content
/// could have been read from a file: a crafted state is refused, not stepped.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "WeatherData")]
pub struct Weather {
    file: String,
    format: Format,
    site: Option<Site>,
    series: Series,
    notes: Vec<String>,
}

/// [`Weather`] as deserialized, before [`Weather::try_from`] checks it.
#[derive(Deserialize)]
struct WeatherData {
    file: String,
    format: Format,
    site: Option<Site>,
    series: Series,
    notes: Vec<String>,
}

impl TryFrom<WeatherData> for Weather {
    type Error = String;

    fn try_from(d: WeatherData) -> Result<Self, String> {
        if d.format == Format::Auto {
            return Err("weather: the format read cannot be auto".into());
        }
        if let Some(site) = &d.site
            && let Some(p) = site_problem(site)
        {
            return Err(format!("weather site: {p}"));
        }
        let rows = match &d.series {
            Series::Hourly(rows) if rows.len() != HOURS => {
                return Err(format!(
                    "weather: {} hourly rows, a TMY year has {HOURS}",
                    rows.len()
                ));
            }
            Series::Hourly(rows) => &rows[..],
            // Checked when the table was deserialized.
            Series::Table(_) => &[],
        };
        for (k, r) in rows.iter().enumerate() {
            if let Some(p) = r.problem() {
                return Err(format!("weather row {}: {p}", k + 1));
            }
        }
        Ok(Self {
            file: d.file,
            format: d.format,
            site: d.site,
            series: d.series,
            notes: d.notes,
        })
    }
}

/// The first coordinate of `site` outside its physical range, if any.
pub fn site_problem(site: &Site) -> Option<String> {
    [
        ("latitude", site.latitude, -90.0, 90.0, "deg"),
        ("longitude", site.longitude, -180.0, 180.0, "deg"),
        ("utc_offset", site.utc_offset, -14.0, 14.0, "h"),
        ("elevation", site.elevation, -500.0, 9000.0, "m"),
    ]
    .into_iter()
    .find(|&(_, x, lo, hi, _)| !(lo..=hi).contains(&x))
    .map(|(name, x, lo, hi, unit)| format!("{name} = {x} lies outside [{lo}, {hi}] {unit}"))
}

/// How far, h, a site's time zone may lie from its longitude's solar time before it
/// is worth a warning (real zones stray up to about 3 h, western China's for one).
pub const TZ_SLACK_HOURS: f64 = 3.5;

/// A note if the time zone contradicts the longitude: a header with the sign of one
/// of them wrong puts the sun hours off.
fn tz_note(file: &str, site: &Site) -> Option<String> {
    let solar = site.longitude / 15.0;
    let off = site.utc_offset - solar;
    (off.abs() > TZ_SLACK_HOURS).then(|| {
        format!(
            "weather file '{file}': the time zone UTC{:+} is {:.1} h from the solar time of \
             longitude {} deg (UTC{solar:+.1}); check the header's TZ and longitude (east \
             positive)",
            site.utc_offset,
            off.abs(),
            site.longitude
        )
    })
}

impl Weather {
    /// Read `path` in `format` ([`Format::Auto`]: detect). Returns the weather and one
    /// warning per column whose missing values were filled.
    pub fn load(path: &Path, format: Format) -> Result<(Self, Vec<Warning>), WeatherError> {
        let file = path.display().to_string();
        let bytes = read_capped(path)?;
        // Only numbers are read; a non-UTF-8 byte (a Latin-1 station name) must not
        // make the file unreadable.
        let text = String::from_utf8_lossy(&bytes);
        Self::parse(&file, &text, format)
    }

    /// Parse `text` as the contents of `file` (used in messages) in `format`.
    pub fn parse(
        file: &str,
        text: &str,
        format: Format,
    ) -> Result<(Self, Vec<Warning>), WeatherError> {
        let format = match format {
            Format::Auto => Format::detect(file, text)?,
            f => f,
        };
        let parsed = match format {
            Format::Tmy3 => readers::tmy3(file, text)?,
            Format::Epw => readers::epw(file, text)?,
            Format::Csv | Format::Auto => readers::csv(file, text)?,
        };
        let notes = parsed
            .site
            .and_then(|s| tz_note(file, &s))
            .into_iter()
            .collect();
        let weather = Self {
            file: file.to_owned(),
            format,
            site: parsed.site,
            series: parsed.series,
            notes,
        };
        Ok((weather, parsed.warnings))
    }

    /// The weather at FMI time `t`, s. An error only for a non-finite time or, for the
    /// plain CSV, a time outside its rows; the message names the file and the range.
    pub fn at(&self, t: f64) -> Result<Sample, WeatherError> {
        self.series.at(t).map_err(|e| match e {
            OutOfRange::NotFinite(t) => {
                WeatherError::file(&self.file, format!("time {t} is not finite"))
            }
            OutOfRange::Outside { t, range: (a, b) } => WeatherError::file(
                &self.file,
                format!("time {t} s lies outside the file's range [{a}, {b}] s"),
            ),
        })
    }

    /// The site from the header; `None` for the plain CSV.
    pub fn site(&self) -> Option<Site> {
        self.site
    }

    /// Warnings about the file beyond missing values (a time zone that contradicts
    /// the longitude).
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// The format read (never [`Format::Auto`]).
    pub fn format(&self) -> Format {
        self.format
    }

    /// The file as resolved.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The plain CSV's first and last time; `None` for the periodic formats.
    pub fn time_range(&self) -> Option<(f64, f64)> {
        match &self.series {
            Series::Hourly(_) => None,
            Series::Table(t) => Some(t.range()),
        }
    }

    /// The rows as read (missing values filled): 8760 hourly rows, or the CSV's rows.
    pub fn rows(&self) -> &[Sample] {
        match &self.series {
            Series::Hourly(r) => r,
            Series::Table(t) => t.rows(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_resolve_against_resources() {
        let r = Ok(Path::new("/fmu/resources"));
        assert_eq!(
            resolve_path("/abs/w.epw", r).unwrap(),
            PathBuf::from("/abs/w.epw")
        );
        assert_eq!(
            resolve_path("w.epw", r).unwrap(),
            PathBuf::from("/fmu/resources/w.epw")
        );
        assert_eq!(
            resolve_path("sub/w.csv", r).unwrap(),
            PathBuf::from("/fmu/resources/sub/w.csv")
        );
        let e = resolve_path("w.epw", Err("fmuResourceLocation is NULL")).unwrap_err();
        assert!(
            e.to_string().contains("'w.epw'")
                && e.message.contains("resources folder")
                && e.message.contains("fmuResourceLocation is NULL"),
            "{e}"
        );
        let e = resolve_path("  ", r).unwrap_err();
        assert!(e.message.contains("'file' is empty"), "{e}");
    }

    #[test]
    fn a_file_uri_as_file_is_a_uri_not_a_relative_path() {
        let r = Ok(Path::new("/fmu/resources"));
        assert_eq!(
            resolve_path("file:///data/a%20b.epw", r).unwrap(),
            PathBuf::from("/data/a b.epw")
        );
        let e = resolve_path("file://host/w.epw", r).unwrap_err();
        assert!(e.message.contains("remote host 'host'"), "{e}");
    }

    #[test]
    fn crafted_states_are_refused_on_deserialization() {
        let row = Sample {
            dni: 500.0,
            dhi: 100.0,
            ghi: 400.0,
            t_amb: 20.0,
            wind_speed: 2.0,
            wind_dir: 90.0,
        };
        let table = |times: Vec<f64>, rows: Vec<Sample>| Weather {
            file: "w.csv".into(),
            format: Format::Csv,
            site: None,
            series: Series::Table(series::Table::new_unchecked(times, rows)),
            notes: Vec::new(),
        };
        let hourly = |rows: Vec<Sample>| Weather {
            file: "w.epw".into(),
            format: Format::Epw,
            site: Some(WeatherParams::default().site),
            series: Series::Hourly(rows),
            notes: Vec::new(),
        };
        let nan = Sample {
            t_amb: f64::NAN,
            ..row
        };
        let huge = Sample { dni: -1e308, ..row };
        let round_trip =
            |w: &Weather| postcard::from_bytes::<Weather>(&postcard::to_stdvec(w).unwrap());
        // A good one comes back whole.
        let good = Weather {
            series: Series::Table(series::Table::new(vec![0.0, 60.0], vec![row, row])),
            ..table(vec![], vec![])
        };
        assert_eq!(round_trip(&good).unwrap(), good);
        let mut year = vec![row; HOURS];
        assert!(round_trip(&hourly(year.clone())).is_ok());
        for (what, w) in [
            ("empty table", table(vec![], vec![])),
            ("one row", table(vec![0.0], vec![row])),
            ("NaN row", table(vec![0.0, 1.0], vec![row, nan])),
            ("-1e308 row", table(vec![0.0, 1.0], vec![huge, row])),
            ("decreasing times", table(vec![1.0, 0.0], vec![row, row])),
            ("5 hourly rows", hourly(vec![row; 5])),
            ("NaN hourly row", {
                year[77] = nan;
                hourly(year.clone())
            }),
        ] {
            assert!(round_trip(&w).is_err(), "{what} accepted");
        }
    }

    #[test]
    fn parameter_validation_names_the_variable() {
        assert_eq!(
            WeatherParams {
                file: "w.epw".into(),
                ..WeatherParams::default()
            }
            .validate(),
            vec![]
        );
        let p = WeatherParams {
            file: String::new(),
            format: 7,
            site: Site {
                latitude: 91.0,
                longitude: f64::NAN,
                utc_offset: 8.0,
                elevation: 0.0,
            },
        };
        let names: Vec<_> = p
            .validate()
            .iter()
            .map(|p| (p.variable, p.value.clone()))
            .collect();
        assert_eq!(
            names,
            vec![
                ("file", "\"\"".to_owned()),
                ("format", "7".to_owned()),
                ("site.latitude", "91".to_owned()),
                ("site.longitude", "NaN".to_owned()),
            ]
        );
    }
}
