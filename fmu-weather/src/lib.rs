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
//! resources folder ([`resources_dir`] turns `fmuResourceLocation` into one), then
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

/// The file format (`format`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Format {
    /// By extension and content.
    Auto = 0,
    /// NREL TMY3 CSV.
    Tmy3 = 1,
    /// EnergyPlus EPW.
    Epw = 2,
    /// Plain CSV `time,dni,dhi,ghi,t_amb,wind_speed[,wind_dir]`.
    Csv = 3,
}

impl Format {
    /// The allowed values, for messages and the variable's description.
    pub const ALLOWED: &'static str = "0 (auto), 1 (TMY3), 2 (EPW) or 3 (CSV)";

    /// The format with FMI value `v`.
    pub fn from_i32(v: i32) -> Option<Self> {
        match v {
            0 => Some(Self::Auto),
            1 => Some(Self::Tmy3),
            2 => Some(Self::Epw),
            3 => Some(Self::Csv),
            _ => None,
        }
    }

    /// Decide [`Format::Auto`] from the extension and the first two lines: `.epw` or
    /// a `LOCATION` record is EPW, a line 2 beginning `Date (MM/DD/YYYY)` is TMY3, a
    /// line 1 beginning with the field `time` is the plain CSV.
    fn detect(file: &str, text: &str) -> Result<Self, WeatherError> {
        let ext = Path::new(file)
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("");
        let ls = readers::lines(text);
        let first = |n: usize| {
            ls.get(n)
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
            file: String::new(),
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
        if Format::from_i32(self.format).is_none() {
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

    /// Resolve `file` against `resources` and read it (see [`Weather::load`]).
    pub fn load(&self, resources: Option<&Path>) -> Result<(Weather, Vec<Warning>), WeatherError> {
        let path = resolve_path(&self.file, resources)?;
        let format = Format::from_i32(self.format).ok_or_else(|| {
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

/// The path of `file`: absolute as given, relative against `resources`.
pub fn resolve_path(file: &str, resources: Option<&Path>) -> Result<PathBuf, WeatherError> {
    if file.trim().is_empty() {
        return Err(WeatherError::file(
            file,
            "parameter 'file' is empty: name a TMY3, EPW or CSV weather file",
        ));
    }
    let p = Path::new(file);
    if p.is_absolute() {
        return Ok(p.to_path_buf());
    }
    match resources {
        Some(dir) => Ok(dir.join(p)),
        None => Err(WeatherError::file(
            file,
            "a relative path needs the FMU's resources folder, and none is known \
             (fmuResourceLocation missing); give an absolute path",
        )),
    }
}

/// The local folder of `fmuResourceLocation`: a `file:` URI (`file:///a/b`,
/// `file://localhost/a/b`, `file:/a/b`, percent-escapes decoded) or a plain path.
/// `None` for another scheme or a remote host.
pub fn resources_dir(location: &str) -> Option<PathBuf> {
    let Some(rest) = location.strip_prefix("file:") else {
        // No scheme: a directory path given directly.
        return (!location.contains("://") && !location.is_empty())
            .then(|| PathBuf::from(location));
    };
    let path = match rest.strip_prefix("//") {
        // An authority: empty or localhost only.
        Some(auth_path) => {
            let slash = auth_path.find('/').unwrap_or(auth_path.len());
            let (host, path) = auth_path.split_at(slash);
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return None;
            }
            path
        }
        None => rest,
    };
    let decoded = percent_decode(path)?;
    (!decoded.is_empty()).then(|| PathBuf::from(decoded))
}

/// Decode `%XX` escapes (UTF-8); `None` if malformed.
fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// A weather file read into memory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Weather {
    file: String,
    format: Format,
    site: Option<Site>,
    series: Series,
}

impl Weather {
    /// Read `path` in `format` ([`Format::Auto`]: detect). Returns the weather and one
    /// warning per column whose missing values were filled.
    pub fn load(path: &Path, format: Format) -> Result<(Self, Vec<Warning>), WeatherError> {
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| {
            let why = match e.kind() {
                std::io::ErrorKind::NotFound => "no such file".to_owned(),
                _ => format!("cannot be read: {e}"),
            };
            WeatherError::file(&file, why)
        })?;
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
        let weather = Self {
            file: file.to_owned(),
            format,
            site: parsed.site,
            series: parsed.series,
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
    fn resource_locations() {
        let p = |s: &str| resources_dir(s).map(|p| p.display().to_string());
        assert_eq!(
            p("file:///tmp/x/resources/").as_deref(),
            Some("/tmp/x/resources/")
        );
        assert_eq!(p("file://localhost/tmp/a%20b").as_deref(), Some("/tmp/a b"));
        assert_eq!(p("file:/tmp/r").as_deref(), Some("/tmp/r"));
        assert_eq!(p("/plain/dir").as_deref(), Some("/plain/dir"));
        assert_eq!(p("file://server/share"), None);
        assert_eq!(p("http://example.org/r"), None);
        assert_eq!(p("file:///bad%zz"), None);
        assert_eq!(p(""), None);
    }

    #[test]
    fn paths_resolve_against_resources() {
        let r = Path::new("/fmu/resources");
        assert_eq!(
            resolve_path("/abs/w.epw", Some(r)).unwrap(),
            PathBuf::from("/abs/w.epw")
        );
        assert_eq!(
            resolve_path("w.epw", Some(r)).unwrap(),
            PathBuf::from("/fmu/resources/w.epw")
        );
        assert_eq!(
            resolve_path("sub/w.csv", Some(r)).unwrap(),
            PathBuf::from("/fmu/resources/sub/w.csv")
        );
        let e = resolve_path("w.epw", None).unwrap_err();
        assert!(
            e.to_string().contains("'w.epw'") && e.message.contains("resources"),
            "{e}"
        );
        let e = resolve_path("  ", Some(r)).unwrap_err();
        assert!(e.message.contains("'file' is empty"), "{e}");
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
