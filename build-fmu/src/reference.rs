//! Reference results shipped in each FMU as `documentation/<Model>_ref.csv`, as the
//! Modelica Association's Reference FMUs do: every output of the FMU on its own
//! defaults (no parameter or input set) over its DefaultExperiment, on the
//! communication grid FMPy's `simulate_fmu` uses when given nothing but the file
//! (see [`output_interval`]), so that `fmpy simulate <Model>.fmu` reproduces the file
//! and anyone can check an importer against it. No input file: the inputs stay at their
//! start values.
//!
//! The results come from the model's own C functions, driven in-process through
//! [`fmu_export::harness`] (the code the shared library exports, without loading it).

use fmu_export::FmuModel;
use fmu_export::harness::Harness;
use model_description::{ModelDescription, TypeElement};

use crate::Fmu;

/// Most communication steps of the default run: FMPy doubles the DefaultExperiment's
/// step size until the run has at most this many.
pub const MAX_STEPS: f64 = 1000.0;

/// The communication step of FMPy's default co-simulation run: the DefaultExperiment's
/// `stepSize`, doubled until `(stop − start) / interval` is at most [`MAX_STEPS`].
pub fn output_interval(start: f64, stop: f64, step: f64) -> f64 {
    let mut h = step;
    while (stop - start) / h > MAX_STEPS {
        h *= 2.0;
    }
    h
}

/// `math.isclose` with its defaults (relative 1e-9), as FMPy compares times.
fn isclose(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// The communication points after `start`: `start + n·h`, the last one clipped to
/// `stop` (FMPy's grid, which the models accept: they handle variable steps).
pub fn communication_points(start: f64, stop: f64, h: f64) -> Vec<f64> {
    let mut points = Vec::new();
    let mut t = start;
    let mut n = 0.0;
    while !(t > stop || isclose(t, stop)) {
        let mut next = start + (n + 1.0) * h;
        if next > stop && !isclose(next, stop) {
            next = stop;
        }
        points.push(next);
        t = next;
        n += 1.0;
    }
    points
}

/// A number as the CSV writes it: the shortest text that reads back to the same
/// double (plain decimals in the usual range, else exponent form, never 300 zeros).
pub fn number(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The reference CSV of `fmu`. `resources` is the `fmuResourceLocation` its files are
/// read from (the weather FMU's default file lives there).
pub fn reference_csv(fmu: &Fmu, resources: Option<&str>) -> Result<String, String> {
    let md = &fmu.description;
    match fmu.crate_name {
        "fmu-plant" => simulate::<fmu_plant::Plant>(md, resources),
        "fmu-controller" => simulate::<fmu_controller::Controller>(md, resources),
        "fmu-thermal" => simulate::<fmu_thermal::Thermal>(md, resources),
        "fmu-weather" => simulate::<fmu_weather::BpvWeather>(md, resources),
        other => Err(format!("no reference run for {other}")),
    }
}

/// The output columns: (name, value reference, kind).
fn outputs(md: &ModelDescription) -> Vec<(&str, u32, Kind)> {
    md.model_variables
        .variables
        .iter()
        .filter(|v| v.causality == "output")
        .filter_map(|v| {
            let kind = match v.ty {
                TypeElement::Real(_) => Kind::Real,
                TypeElement::Integer(_) | TypeElement::Enumeration(_) => Kind::Integer,
                TypeElement::Boolean(_) => Kind::Boolean,
                // No String output exists; a CSV column of text would not compare anyway.
                TypeElement::String(_) => return None,
            };
            Some((v.name.as_str(), v.value_reference, kind))
        })
        .collect()
}

#[derive(Clone, Copy)]
enum Kind {
    Real,
    Integer,
    Boolean,
}

fn simulate<M: FmuModel>(md: &ModelDescription, resources: Option<&str>) -> Result<String, String> {
    let de = &md.default_experiment;
    let (start, stop, step) = (de.start_time.0, de.stop_time.0, de.step_size.0);
    let columns = outputs(md);
    let mut h = match resources {
        Some(uri) => Harness::<M>::with_resources("reference", uri),
        None => Harness::<M>::new("reference"),
    };
    let fail = |what: &str, h: &Harness<M>| format!("{what} failed: {:?}", h.log());
    if h.setup(start, Some(stop)) != 0 {
        return Err(fail("fmi2SetupExperiment", &h));
    }
    if h.enter_init() != 0 || h.exit_init() > 1 {
        return Err(fail("initialisation", &h));
    }
    let mut csv = String::from("\"time\"");
    for (name, _, _) in &columns {
        csv.push_str(&format!(",\"{name}\""));
    }
    csv.push('\n');
    let mut row = |t: f64, h: &mut Harness<M>| -> Result<(), String> {
        csv.push_str(&number(t));
        for &(name, vr, kind) in &columns {
            let (status, text) = match kind {
                Kind::Real => {
                    let (s, v) = h.get_real(&[vr]);
                    (s, number(v[0]))
                }
                Kind::Integer => {
                    let (s, v) = h.get_integer(&[vr]);
                    (s, v[0].to_string())
                }
                Kind::Boolean => {
                    let (s, v) = h.get_boolean(&[vr]);
                    (s, u8::from(v[0]).to_string())
                }
            };
            if status != 0 {
                return Err(format!("reading {name} at t = {t} failed: {:?}", h.log()));
            }
            csv.push(',');
            csv.push_str(&text);
        }
        csv.push('\n');
        Ok(())
    };
    row(start, &mut h)?;
    let mut t = start;
    for next in communication_points(start, stop, output_interval(start, stop, step)) {
        if h.do_step(t, next - t) > 1 {
            return Err(fail(&format!("fmi2DoStep({t}, {})", next - t), &h));
        }
        t = next;
        row(t, &mut h)?;
    }
    h.terminate();
    Ok(csv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_is_fmpys_default() {
        // The plant: 0.1 s over 10 h doubles to 51.2 s; 703 full steps and a last 6.4 s.
        let h = output_interval(28800.0, 64800.0, 0.1);
        assert_eq!(h, 0.1 * 512.0);
        let p = communication_points(28800.0, 64800.0, h);
        assert_eq!(p.len(), 704);
        assert_eq!(p[0], 28800.0 + h);
        assert_eq!(*p.last().unwrap(), 64800.0);
        assert!((p[702] - (28800.0 + 703.0 * h)).abs() < 1e-9);
        // A step that divides the run lands on the stop time without a short step.
        assert_eq!(output_interval(0.0, 100.0, 1.0), 1.0);
        let q = communication_points(0.0, 100.0, 1.0);
        assert_eq!((q.len(), q[99]), (100, 100.0));
    }

    #[test]
    fn numbers_read_back_exactly() {
        for x in [0.0, 1.0, -55.636, 0.1, 1e-7, 3.5e-300, 1e20, 28800.0 + 51.2] {
            let s = number(x);
            assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
            assert!(s.len() < 30, "{s}");
        }
    }

    #[test]
    fn weather_reference_starts_at_the_shipped_file() {
        let uri = format!("file://{}/", crate::ssp::weather_resources().display());
        let csv = reference_csv(&Fmu::weather(), Some(&uri)).unwrap();
        let mut lines = csv.lines();
        let header = lines.next().unwrap();
        assert!(header.starts_with("\"time\",\"dni\""), "{header}");
        // 60 s doubled ten times: 513 steps of 61440 s and a last shorter one.
        assert_eq!(lines.clone().count(), 1 + 514);
        let noon_jan_1 = lines
            .map(|l| {
                l.split(',')
                    .map(|x| x.parse::<f64>().unwrap())
                    .collect::<Vec<_>>()
            })
            .find(|r| r[0] > 10.0 * 3600.0)
            .unwrap();
        assert!(noon_jan_1.iter().all(|x| x.is_finite()));
    }
}
