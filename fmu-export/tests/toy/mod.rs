//! A toy model with one variable of every kind, used to test the export layer on
//! its own. Included by the test files with `mod toy;`.
#![allow(dead_code)]

use fmu_export::instance::StepWork;
use fmu_export::*;
use serde::{Deserialize, Serialize};

/// The toy's declared work per step: one unit per microsecond of step.
pub const TOY_SUBSTEP: f64 = 1e-6;

thread_local! {
    /// How often `report_events` was called on this thread (each test has its own).
    pub static REPORT_CALLS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Toy {
    pub u: f64,
    pub k: f64,
    pub gain: f64,
    pub n: i32,
    pub flag: bool,
    pub mode: i32,
    pub file: FileName,
    pub panic_at: f64,
    pub nan_at: f64,
    pub k2: f64,
    pub y: f64,
    pub count: i32,
    pub positive: bool,
    pub t_seen: f64,
    /// `positive` before the last step, for the event report.
    pub was_positive: bool,
}

pub const U: u32 = 1;
pub const K: u32 = 100;
pub const GAIN: u32 = 101;
pub const N: u32 = 102;
pub const FLAG: u32 = 103;
pub const MODE: u32 = 104;
pub const FILE: u32 = 107;
pub const PANIC_AT: u32 = 105;
pub const NAN_AT: u32 = 106;
pub const K2: u32 = 200;
pub const Y: u32 = 300;
pub const COUNT: u32 = 301;
pub const POSITIVE: u32 = 302;
pub const T_SEEN: u32 = 303;

/// The start value of `p.file`: characters the XML must escape, and non-ASCII text.
pub const FILE_START: &str = "in/<toy> & \"data\" é.csv";

/// A String parameter whose default is its (non-empty) start value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FileName(pub String);

impl Default for FileName {
    fn default() -> Self {
        Self(FILE_START.into())
    }
}

static VARIABLES: [Variable<Toy>; 14] = [
    Variable::real(U, "u", |m: &Toy| m.u)
        .set_real(|m, v| m.u = v)
        .input()
        .start(0.0)
        .range(-10.0, 10.0),
    Variable::real(K, "p.k", |m: &Toy| m.k)
        .set_real(|m, v| m.k = v)
        .parameter()
        .unit("deg")
        .start(1.0)
        .range(0.0, 100.0),
    Variable::real(GAIN, "p.gain", |m: &Toy| m.gain)
        .set_real(|m, v| m.gain = v)
        .tunable()
        .start(2.0),
    Variable::integer(N, "p.n", |m: &Toy| m.n)
        .set_int(|m, v| m.n = v)
        .parameter()
        .start_int(3)
        .int_range(1, 10),
    Variable::boolean(FLAG, "p.flag", |m: &Toy| m.flag)
        .set_bool(|m, v| m.flag = v)
        .parameter()
        .start_bool(false),
    Variable::enumeration(MODE, "p.mode", "Mode", |m: &Toy| m.mode)
        .set_int(|m, v| m.mode = v)
        .parameter()
        .start_int(1),
    Variable::real(PANIC_AT, "p.panic_at", |m: &Toy| m.panic_at)
        .set_real(|m, v| m.panic_at = v)
        .parameter()
        .start(-1.0),
    Variable::real(NAN_AT, "p.nan_at", |m: &Toy| m.nan_at)
        .set_real(|m, v| m.nan_at = v)
        .parameter()
        .start(-1.0),
    Variable::string(FILE, "p.file", |m: &Toy| &m.file.0)
        .set_str(|m, v| m.file.0 = v.into())
        .parameter()
        .start_str(FILE_START),
    Variable::real(K2, "k2", |m: &Toy| m.k2)
        .calculated_parameter()
        .unit("deg"),
    Variable::real(Y, "y", |m: &Toy| m.y)
        .output()
        .depends_on(&[]),
    Variable::integer(COUNT, "count", |m: &Toy| m.count)
        .output()
        .depends_on(&[]),
    Variable::boolean(POSITIVE, "positive", |m: &Toy| m.positive)
        .output()
        .depends_on(&[]),
    Variable::real(T_SEEN, "t_seen", |m: &Toy| m.t_seen)
        .output()
        .depends_on(&[]),
];

static INFO: ModelInfo = ModelInfo {
    model_name: "Toy",
    model_identifier: "Toy",
    description: "A toy model for testing the export layer",
    author: "test",
    version: "1",
    default_experiment: (0.0, 10.0, 0.5),
    units: &[UnitDef {
        name: "deg",
        base: BaseUnit {
            kg: 0,
            m: 0,
            s: 0,
            a: 0,
            k: 0,
            mol: 0,
            cd: 0,
            rad: 1,
            factor: std::f64::consts::PI / 180.0,
            offset: 0.0,
        },
        display_units: &[],
    }],
    enumerations: &[EnumDef {
        name: "Mode",
        items: &[("one", 1, "first"), ("two", 2, "second")],
    }],
};

impl FmuModel for Toy {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn validate(&self) -> Vec<Problem> {
        let mut p = Vec::new();
        if self.k * f64::from(self.n) > 50.0 {
            p.push(Problem::new("p.k", self.k, "p.k · p.n must not exceed 50"));
        }
        // Two rules on the tunable gain, so that one bad value breaks both.
        if self.gain > 10.0 * self.k {
            p.push(Problem::new(
                "p.gain",
                self.gain,
                format!("must not exceed 10·p.k = {}", 10.0 * self.k),
            ));
        }
        if self.gain * f64::from(self.n) > 25.0 {
            p.push(Problem::new(
                "p.gain",
                self.gain,
                "p.gain · p.n must not exceed 25",
            ));
        }
        if self.file.0.is_empty() {
            p.push(Problem::new("p.file", "\"\"", "must name a file"));
        }
        if self.flag && self.mode == 2 {
            p.push(Problem::new(
                "p.flag",
                self.flag,
                "cannot be set in mode two",
            ));
        }
        p
    }

    fn initialize(&mut self, _start_time: f64) {
        self.k2 = 2.0 * self.k;
        self.y = self.k;
        self.count = 0;
        self.positive = self.y > 0.0;
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), StepError> {
        if self.panic_at >= 0.0 && t >= self.panic_at {
            panic!("toy panics at t = {t}");
        }
        self.t_seen = t;
        self.was_positive = self.positive;
        self.y += self.gain * self.u * h;
        self.count += 1;
        if self.nan_at >= 0.0 && t >= self.nan_at {
            self.y = f64::NAN;
        }
        self.positive = self.y > 0.0;
        Ok(())
    }

    fn step_work(&self, _t: f64, h: f64) -> Option<StepWork> {
        Some(StepWork {
            units: h / TOY_SUBSTEP,
            unit: "toy substeps of 1 us",
        })
    }

    fn validate_state(&self) -> Vec<Problem> {
        if self.count < 0 {
            vec![Problem::new("count", self.count, "must not be negative")]
        } else {
            Vec::new()
        }
    }

    fn report_events(&self, t: f64, h: f64, report: &mut dyn FnMut(std::fmt::Arguments<'_>)) {
        REPORT_CALLS.with(|n| n.set(n.get() + 1));
        if self.positive != self.was_positive {
            report(format_args!(
                "y changed sign in the step from {t} by {h}: y = {}",
                self.y
            ));
        }
    }
}

/// A second model type with another GUID, for foreign-state tests.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Other(pub Toy);

static OTHER_VARIABLES: [Variable<Other>; 1] = [Variable::real(1, "x", |m: &Other| m.0.y)
    .set_real(|m, v| m.0.y = v)
    .input()
    .start(0.0)];

static OTHER_INFO: ModelInfo = ModelInfo {
    model_name: "Other",
    model_identifier: "Other",
    units: &[],
    enumerations: &[],
    ..INFO
};

impl FmuModel for Other {
    fn info() -> &'static ModelInfo {
        &OTHER_INFO
    }
    fn variables() -> &'static [Variable<Self>] {
        &OTHER_VARIABLES
    }
    fn validate(&self) -> Vec<Problem> {
        Vec::new()
    }
    fn initialize(&mut self, _: f64) {}
    fn do_step(&mut self, _: f64, _: f64) -> Result<(), StepError> {
        Ok(())
    }
}
