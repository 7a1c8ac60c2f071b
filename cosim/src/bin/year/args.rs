//! The year master's command line.

use std::path::PathBuf;

use clap::Parser;

/// The FMUs a `--set` may name.
pub const SET_FMUS: [&str; 4] = ["plant", "controller", "weather", "thermal"];

/// The year-round co-simulation master of `python -m experiments year`.
#[derive(Parser, Debug)]
#[command(name = "year")]
pub struct Args {
    /// BpvPlant.fmu.
    #[arg(long)]
    pub plant: PathBuf,
    /// BpvController.fmu (every configuration but A needs it).
    #[arg(long)]
    pub controller: Option<PathBuf>,
    /// BpvWeather.fmu.
    #[arg(long)]
    pub weather: PathBuf,
    /// BpvThermal.fmu, coupled when given.
    #[arg(long)]
    pub thermal: Option<PathBuf>,
    /// The weather file (TMY3, EPW or CSV) for the weather FMU's `file`.
    #[arg(long)]
    pub weather_file: String,
    /// A (fixed mount), B (tracking), dual (dual-mode) or diffopt (diffuse-optimal).
    #[arg(long, default_value = "dual", value_parser = ["A", "B", "dual", "diffopt"])]
    pub config: String,
    /// Days to run.
    #[arg(long, default_value_t = 365, value_parser = clap::value_parser!(u64).range(1..))]
    pub days: u64,
    /// The first day (0 = 1 January).
    #[arg(long, default_value_t = 0)]
    pub start_day: u64,
    /// The plant's mech.standby_mode for a tracker.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(i32).range(1..=3))]
    pub standby_mode: i32,
    /// Hold the plant's dhi_in at 0.
    #[arg(long)]
    pub no_diffuse: bool,
    /// FMU.NAME=VALUE, FMU one of plant, controller, weather, thermal.
    #[arg(long = "set", value_parser = parse_set)]
    pub sets: Vec<(String, String, String)>,
    /// Record the week from this day of the run (0-based).
    #[arg(long = "week")]
    pub weeks: Vec<u64>,
    /// Record every N communication points in the weeks.
    #[arg(long, default_value_t = 60)]
    pub every: u64,
    /// Print `day K/N` to stderr after each day.
    #[arg(long)]
    pub progress: bool,
    /// Step every second at night too.
    #[arg(long)]
    pub no_long_steps: bool,
}

fn parse_set(item: &str) -> Result<(String, String, String), String> {
    let (key, v) = item.split_once('=').ok_or("expected FMU.NAME=VALUE")?;
    let (fmu, name) = key
        .split_once('.')
        .filter(|(f, _)| SET_FMUS.contains(f))
        .ok_or_else(|| "FMU must be plant, controller, weather or thermal".to_owned())?;
    Ok((fmu.into(), name.into(), v.into()))
}

impl Args {
    /// Parse the command line; the checks that relate options included.
    pub fn parse_checked() -> Result<Self, String> {
        let mut a = match Self::try_parse() {
            Ok(a) => a,
            // --help goes to stdout with status 0, as clap does.
            Err(e) if !e.use_stderr() => e.exit(),
            Err(e) => return Err(e.to_string().trim_end().to_owned()),
        };
        if a.config != "A" && a.controller.is_none() {
            return Err(format!("--config {} needs --controller", a.config));
        }
        a.every = a.every.max(1);
        Ok(a)
    }

    /// The tracker configurations (all but A).
    pub fn tracker(&self) -> bool {
        self.config != "A"
    }

    /// The `--set` values for one FMU: (name, value).
    pub fn overrides<'a>(&'a self, fmu: &'a str) -> impl Iterator<Item = (&'a str, &'a str)> {
        self.sets
            .iter()
            .filter(move |(f, _, _)| f == fmu)
            .map(|(_, n, v)| (n.as_str(), v.as_str()))
    }
}
