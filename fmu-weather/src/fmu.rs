//! The FMI face of the weather reader, BpvWeather (INTERFACE.md's table): `file` and
//! `format` are fixed parameters, the file is read (against the FMU's `resources/`
//! folder) by the first fmi2Get* in Initialization Mode after they are set, so that
//! `site.*` and the outputs a master reads then are the file's, and at the latest by
//! fmi2ExitInitializationMode; each step reads the weather at its end.
//!
//! `site.*` are calculated parameters, as INTERFACE.md says: the file header's site for
//! TMY3 and EPW. The plain CSV has no header; for it they echo the fixed parameters
//! `csv.latitude`, `csv.longitude`, `csv.utc_offset`, `csv.elevation` (default: the
//! plant's default site, 23.5° N, 120° E, UTC+8, sea level). The echo cannot carry the
//! same names: FMI fixes a variable's causality once for every file format, and a
//! parameter that a header overwrote would break `initial="exact"`.

use std::path::Path;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use fmu_export::{FmuModel, ModelInfo, Problem, StepError, Variable, units};

use crate::{Format, Sample, Site, Weather, WeatherParams, site_problem};

/// The model: parameters, what was read, and the weather now.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BpvWeather {
    /// `file` and `format`.
    pub params: WeatherFmuParams,
    /// The weather file read (`None` before), shared: it never changes once read, so
    /// every FMU state refers to the same table instead of copying it.
    pub weather: Option<Shared<Weather>>,
    /// `site.*` once the file is read.
    pub site: Option<Site>,
    /// The outputs: the weather at the current time.
    pub now: Sample,
    /// `file` and `format` that `weather` was read with, and its warnings: a get
    /// after another parameter changed does not read the file again.
    loaded: Option<(String, i32, Vec<String>)>,
}

/// An immutable value shared between clones, serialized as the value itself.
#[derive(Clone, Debug, PartialEq)]
pub struct Shared<T>(pub Arc<T>);

impl<T> std::ops::Deref for Shared<T> {
    type Target = T;

    fn deref(&self) -> &T {
        &self.0
    }
}

impl<T: Serialize> Serialize for Shared<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        (*self.0).serialize(s)
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Shared<T> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        T::deserialize(d).map(|t| Self(Arc::new(t)))
    }
}

fn site(m: &BpvWeather) -> Site {
    m.site.unwrap_or_else(|| m.weather_params().site)
}

// Value references: parameters 100–199, calculated parameters 200–299, outputs 300–399.
fmu_export::declare_variables! {
    model BpvWeather;

    /// The parameters.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct WeatherFmuParams at (params) {
        /// Weather file: an absolute path, or relative to the FMU's resources folder
        /// (default: the TMY3 file shipped there, so the FMU runs on its defaults)
        FILE = 100 => file: String = crate::DEFAULT_FILE, "file" .parameter();
        /// File format
        FORMAT = 101 => format: i32 = 0, "format" .choices(Format::CHOICES).parameter();
        /// Site latitude of a plain CSV, which has no header (site.latitude echoes it;
        /// TMY3 and EPW take their header's)
        CSV_LATITUDE = 110 => csv_latitude: f64 = 23.5, "csv.latitude"
            .unit("deg").range(-90.0, 90.0).parameter();
        /// Site longitude, east positive, of a plain CSV (site.longitude echoes it)
        CSV_LONGITUDE = 111 => csv_longitude: f64 = 120.0, "csv.longitude"
            .unit("deg").range(-180.0, 180.0).parameter();
        /// Local standard time minus UTC of a plain CSV (site.utc_offset echoes it)
        CSV_UTC_OFFSET = 112 => csv_utc_offset: f64 = 8.0, "csv.utc_offset"
            .unit("h").range(-14.0, 14.0).parameter();
        /// Site elevation of a plain CSV (site.elevation echoes it)
        CSV_ELEVATION = 113 => csv_elevation: f64 = 0.0, "csv.elevation"
            .unit("m").range(-500.0, 9000.0).parameter();
    }
    computed {
        /// Site latitude, north positive (file header; for CSV the csv.* parameter)
        SITE_LATITUDE = 200 => f64 |m: &BpvWeather| site(m).latitude, "site.latitude"
            .unit("deg").calculated_parameter();
        /// Site longitude, east positive (file header; for CSV the csv.* parameter)
        SITE_LONGITUDE = 201 => f64 |m: &BpvWeather| site(m).longitude, "site.longitude"
            .unit("deg").calculated_parameter();
        /// Local standard time minus UTC (file header; for CSV the csv.* parameter)
        SITE_UTC_OFFSET = 202 => f64 |m: &BpvWeather| site(m).utc_offset, "site.utc_offset"
            .unit("h").calculated_parameter();
        /// Site elevation (file header; for CSV the csv.* parameter)
        SITE_ELEVATION = 203 => f64 |m: &BpvWeather| site(m).elevation, "site.elevation"
            .unit("m").calculated_parameter();
        /// Direct normal irradiance
        DNI = 300 => f64 |m: &BpvWeather| m.now.dni, "dni"
            .unit("W/m2").output().depends_on(&[]);
        /// Diffuse horizontal irradiance
        DHI = 301 => f64 |m: &BpvWeather| m.now.dhi, "dhi"
            .unit("W/m2").output().depends_on(&[]);
        /// Global horizontal irradiance
        GHI = 302 => f64 |m: &BpvWeather| m.now.ghi, "ghi"
            .unit("W/m2").output().depends_on(&[]);
        /// Dry-bulb air temperature
        T_AMB = 303 => f64 |m: &BpvWeather| m.now.t_amb, "t_amb"
            .unit("degC").output().depends_on(&[]);
        /// Wind speed
        WIND_SPEED = 304 => f64 |m: &BpvWeather| m.now.wind_speed, "wind_speed"
            .unit("m/s").output().depends_on(&[]);
        /// Wind direction, clockwise from north
        WIND_DIR = 305 => f64 |m: &BpvWeather| m.now.wind_dir, "wind_dir"
            .unit("deg").output().depends_on(&[]);
    }
}

static INFO: ModelInfo = ModelInfo {
    model_name: "BpvWeather",
    model_identifier: "BpvWeather",
    description: "Weather from an NREL TMY3, EnergyPlus EPW or plain CSV file: irradiance, \
                  air temperature and wind, linear between the hourly midpoints and periodic \
                  over the year (MODEL.md section 11)",
    author: "BPV FMU project",
    version: env!("CARGO_PKG_VERSION"),
    default_experiment: (0.0, crate::YEAR, 60.0),
    units: &[
        units::DEG_ANGLE,
        units::H,
        units::M,
        units::W_PER_M2,
        units::DEG_C,
        units::M_PER_S,
    ],
    enumerations: &[],
};

impl BpvWeather {
    fn weather_params(&self) -> WeatherParams {
        let p = &self.params;
        WeatherParams {
            file: p.file.clone(),
            format: p.format,
            site: Site {
                latitude: p.csv_latitude,
                longitude: p.csv_longitude,
                utc_offset: p.csv_utc_offset,
                elevation: p.csv_elevation,
            },
        }
    }
}

impl FmuModel for BpvWeather {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    /// The weather has no inputs: its initial values follow from its parameters alone.
    fn initial_input_dependencies(_vr: u32) -> Option<&'static [u32]> {
        Some(&[])
    }

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    fn computed_reals(&self, out: &mut [f64]) -> bool {
        computed_reals(self, out);
        true
    }

    fn validate(&self) -> Vec<Problem> {
        let mut p = fmu_export::declared_problems(self);
        // `format` and the site (`csv.*` here) are declared with their bounds: report
        // them once, under the FMI names.
        p.extend(
            self.weather_params()
                .validate()
                .into_iter()
                .filter(|q| q.variable != "format" && !q.variable.starts_with("site.")),
        );
        p
    }

    fn load(&mut self, resources: Result<&Path, &str>) -> Result<Vec<String>, String> {
        let params = self.weather_params();
        let key = (params.file.clone(), params.format);
        let (weather, warnings) = match (&self.weather, &self.loaded) {
            (Some(w), Some((file, format, warnings))) if (file, format) == (&key.0, &key.1) => {
                (w.clone(), warnings.clone())
            }
            _ => {
                let (weather, fills) = params.load(resources).map_err(|e| e.to_string())?;
                let warnings: Vec<String> = fills
                    .iter()
                    .map(ToString::to_string)
                    .chain(weather.notes().iter().cloned())
                    .collect();
                (Shared(Arc::new(weather)), warnings)
            }
        };
        // Also on a cache hit: the plain CSV's site echoes csv.*, which may have changed.
        self.site = Some(params.site_of(&weather));
        self.weather = Some(weather);
        self.loaded = Some((key.0, key.1, warnings.clone()));
        Ok(warnings)
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), String> {
        let Some(weather) = &self.weather else {
            return Err("no weather file has been read".into());
        };
        // A plain CSV covers a range only: a start outside it fails here, not in the
        // first step.
        self.now = weather.at(start_time).map_err(|e| e.to_string())?;
        Ok(())
    }

    fn initialize(&mut self, start_time: f64) {
        // Before the file is read the outputs stay zero (a get in Initialization Mode
        // reads it first, see `load`).
        if let Some(now) = self.weather.as_ref().and_then(|w| w.at(start_time).ok()) {
            self.now = now;
        }
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), StepError> {
        let Some(w) = &self.weather else {
            return Err(StepError::Error("no weather file has been read".into()));
        };
        self.now = w.at(t + h).map_err(|e| StepError::Error(e.to_string()))?;
        Ok(())
    }

    fn validate_state(&self) -> Vec<Problem> {
        // The table itself was checked when it was deserialized (Weather::try_from);
        // here what lies around it.
        let mut v = Vec::new();
        if let Some(w) = &self.weather
            && Format::try_from(self.params.format).ok() != Some(w.format())
            && self.params.format != Format::Auto as i32
        {
            v.push(Problem::new(
                "format",
                self.params.format,
                "differs from the format of the weather read",
            ));
        }
        if let Some(p) = self.site.as_ref().and_then(site_problem) {
            v.push(Problem::new("site", p, "is not a site a file can give"));
        }
        if let Some(p) = self.now.problem() {
            v.push(Problem::new(
                "outputs",
                p,
                "are not weather a file can give",
            ));
        }
        if self.weather.is_some() != self.loaded.is_some() {
            v.push(Problem::new(
                "weather",
                self.weather.is_some(),
                "is inconsistent with the record of what was read",
            ));
        }
        v
    }
}
