//! `documentation/index.html`: the model's own page (equations, coupling) followed
//! by the variable table generated from the description, so the page and the
//! binary cannot disagree about names, units or defaults.

use model_description::{ScalarVariable, TypeElement};

use crate::{Fmu, escape};

fn num(x: Option<f64>) -> String {
    x.map(|v| v.to_string()).unwrap_or_default()
}

/// (type, unit, start, min, max) of a variable as text.
fn columns(v: &ScalarVariable, enums: &[(String, Vec<(i32, String)>)]) -> [String; 5] {
    match &v.ty {
        TypeElement::Real(r) => [
            "Real".into(),
            r.unit.clone().unwrap_or_default(),
            num(r.start.map(|x| x.0)),
            num(r.min.map(|x| x.0)),
            num(r.max.map(|x| x.0)),
        ],
        TypeElement::Integer(i) => [
            "Integer".into(),
            String::new(),
            i.start.map(|x| x.to_string()).unwrap_or_default(),
            i.min.map(|x| x.to_string()).unwrap_or_default(),
            i.max.map(|x| x.to_string()).unwrap_or_default(),
        ],
        TypeElement::Boolean(b) => [
            "Boolean".into(),
            String::new(),
            b.start.map(|x| x.to_string()).unwrap_or_default(),
            String::new(),
            String::new(),
        ],
        TypeElement::Enumeration(e) => {
            let items = enums
                .iter()
                .find(|(n, _)| *n == e.declared_type)
                .map(|(_, items)| {
                    items
                        .iter()
                        .map(|(v, n)| format!("{v} = {n}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                })
                .unwrap_or_default();
            [
                format!("{} ({items})", e.declared_type),
                String::new(),
                e.start.map(|x| x.to_string()).unwrap_or_default(),
                String::new(),
                String::new(),
            ]
        }
        TypeElement::String(s) => [
            "String".into(),
            String::new(),
            s.start.clone().unwrap_or_default(),
            String::new(),
            String::new(),
        ],
    }
}

/// How to run a window of the day (the design day by default) in the masters people
/// use: the FMU's clock is the master's time, so a master that starts at 0 simulates
/// from midnight, which silently changes the totals.
fn window_section(start: f64, stop: f64) -> String {
    format!(
        r#"<h2>Running a window of the day</h2>
<p>Simulation time is the local clock in seconds since midnight, and the FMU's day
begins at the master's start time (<code>fmi2SetupExperiment</code>'s
<code>startTime</code>): the design day is <code>startTime = {start}</code>,
<code>stopTime = {stop}</code>, 1 s communication steps. A master that starts at
t = 0 simulates from midnight: the plant's totals (<code>E_bio</code>,
<code>E_standby</code>, <code>E_net</code>, ...) then include the night, e.g. the
tracker's standby power, and are not those of the design day. Either start the master
at <code>{start}</code>, or, where it cannot, run from 0 and take the differences of
the totals (and of the controller's <code>switches</code>) read at {start} s and
{stop} s. Every <code>fmi2DoStep</code> must start at the FMU's current time; a
master whose clock differs gets <code>fmi2Error</code>.</p>
<ul>
<li>FMPy: <code>fmpy.ssp.simulation.simulate_ssp("BpvSystem.ssp", start_time={start},
stop_time={stop}, step_size=1.0)</code> (it starts at 0 unless told, whatever the
SSD says).</li>
<li>OSP libcosim (libcosimpy): <code>CosimExecution.from_ssp_file("BpvSystem.ssp")</code>
starts at the SSD's DefaultExperiment and takes its 1 s step from the SSD's OSP
annotation; then <code>simulate_until(int({stop}e9))</code> (times in ns). An execution
built with <code>CosimExecution.from_step_size</code> always starts at 0: use the
differences.</li>
<li>Ecos (ecospy 0.7.2): <code>EcosSimulation(ssp_path="BpvSystem.ssp", step_size=1.0)</code>,
<code>init(parameter_set="{set}")</code> at 0 (a start time given to
<code>init</code> reaches the FMUs but not Ecos's clock, so every step fails), then
<code>step({start_steps})</code> and <code>step({window_steps})</code> and the
differences (<code>step_until</code> stops one step short).</li>
</ul>
<p>libcosim and Ecos set only Real, Integer, Boolean and String variables; they ignore
FMI Enumerations.</p>
"#,
        set = crate::ssp::PARAMETER_SET,
        start_steps = start as i64,
        window_steps = (stop - start) as i64,
    )
}

/// The complete page.
pub fn index_html(fmu: &Fmu) -> String {
    let md = &fmu.description;
    let enums: Vec<(String, Vec<(i32, String)>)> = md
        .type_definitions
        .simple_types
        .iter()
        .map(|t| {
            let items = t
                .enumeration
                .items
                .iter()
                .map(|i| (i.value, i.name.clone()))
                .collect();
            (t.name.clone(), items)
        })
        .collect();
    let mut rows = String::new();
    for v in &md.model_variables.variables {
        let [ty, unit, start, min, max] = columns(v, &enums);
        let variability = match v.variability {
            "fixed" | "tunable" if v.causality.ends_with("arameter") => {
                format!("{} {}", v.causality, v.variability)
            }
            _ => v.causality.to_string(),
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            v.value_reference,
            escape(&variability),
            escape(&ty),
            escape(&unit),
            escape(&start),
            escape(&min),
            escape(&max),
            escape(&v.description),
        ));
    }
    let de = &md.default_experiment;
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{name}</title>
<style>
body {{ font-family: sans-serif; max-width: 60em; margin: 2em auto; line-height: 1.4; }}
table {{ border-collapse: collapse; font-size: 90%; }}
td, th {{ border: 1px solid #ccc; padding: 0.2em 0.5em; vertical-align: top; }}
code, pre {{ background: #f4f4f4; }}
</style>
</head>
<body>
<h1>{name}</h1>
<p>{description}</p>
<p>FMI 2.0 co-simulation, model identifier <code>{id}</code>, GUID <code>{guid}</code>.
Default experiment: start {start} s, stop {stop} s, step {step} s.
Simulation time is local clock seconds since midnight of the day of year.</p>
<p>Reference results: <a href="{id}_ref.csv"><code>{id}_ref.csv</code></a>, every
output on the defaults over the default experiment at {interval} s communication steps
(what <code>fmpy simulate {id}.fmu</code> does); no input is set.</p>
{model}
{window}
<h2>Variables</h2>
<p>Every variable with its value reference, causality (and variability for
parameters), type, unit, default (start), range and meaning. Values outside
[min, max] are refused by <code>fmi2Set*</code> with a message naming the variable;
consistency between parameters is checked by
<code>fmi2ExitInitializationMode</code>.</p>
<table>
<tr><th>name</th><th>vr</th><th>causality</th><th>type</th><th>unit</th><th>default</th><th>min</th><th>max</th><th>description</th></tr>
{rows}</table>
</body>
</html>
"#,
        name = escape(&md.model_name),
        description = escape(&md.description),
        id = escape(fmu.model_identifier()),
        guid = escape(&md.guid),
        start = de.start_time.0,
        stop = de.stop_time.0,
        step = de.step_size.0,
        model = fmu.documentation,
        window = window_section(de.start_time.0, de.stop_time.0),
        interval =
            crate::reference::output_interval(de.start_time.0, de.stop_time.0, de.step_size.0),
    )
}

/// The page of the FMI 3.0 archive: the same model and variables, saying which
/// standard the archive implements and naming FMI 3.0's functions.
pub fn index_html_fmi3(fmu: &Fmu) -> String {
    let id = escape(fmu.model_identifier());
    let fmi2 = format!(
        "<p>FMI 2.0 co-simulation, model identifier <code>{id}</code>, GUID <code>{}</code>.",
        escape(&fmu.description.guid)
    );
    let fmi3 = format!(
        "<p>FMI 3.0 co-simulation (this archive, <code>fmi3/{id}.fmu</code>; its FMI 2.0 \
         twin <code>{id}.fmu</code> has the same model and variables), model identifier \
         <code>{id}</code>, instantiationToken <code>{}</code>. FMI 3.0 adds the \
         independent variable <code>time</code> (value reference 0); the Real variables \
         below are <code>Float64</code>, the Integer ones <code>Int32</code>.",
        escape(&fmu.description3.instantiation_token)
    );
    fmu_export::fmi3::ffi::fmi3_message(&index_html(fmu).replacen(&fmi2, &fmi3, 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_page_says_how_to_run_the_design_day() {
        for fmu in [Fmu::plant(), Fmu::controller(), Fmu::thermal()] {
            let html = index_html(&fmu);
            for needle in [
                "<h2>Running a window of the day</h2>",
                "start_time=28800,\nstop_time=64800",
                "simulate_until(int(64800e9))",
                "<code>step(28800)</code> and <code>step(36000)</code>",
                r#"init(parameter_set="linkage_limits")"#,
            ] {
                assert!(
                    html.contains(needle),
                    "{}: {needle:?} missing",
                    fmu.model_identifier()
                );
            }
        }
    }

    #[test]
    fn each_page_says_which_standard_its_archive_implements() {
        for fmu in [
            Fmu::plant(),
            Fmu::controller(),
            Fmu::thermal(),
            Fmu::weather(),
        ] {
            let (two, three) = (index_html(&fmu), index_html_fmi3(&fmu));
            assert!(two.contains("<p>FMI 2.0 co-simulation, model identifier"));
            assert!(!two.contains("FMI 3.0"));
            assert!(three.contains("<p>FMI 3.0 co-simulation (this archive"));
            assert!(three.contains(&fmu.description3.instantiation_token));
            assert!(!three.contains(&fmu.description.guid));
            assert!(!three.contains("fmi2"), "{}", fmu.model_identifier());
        }
    }

    #[test]
    fn the_weather_page_gives_its_time_base_and_coupling() {
        let html = index_html(&Fmu::weather());
        for needle in [
            "placed at (k − 0.5)·3600 s",
            "<code>fmi2ExitInitializationMode</code>",
            "Weather <code>dni</code> → plant <code>dni_in</code>",
            "<h2>Variables</h2>",
            "<td><code>site.latitude</code></td>",
            "<td><code>file</code></td>",
        ] {
            assert!(html.contains(needle), "{needle:?} missing");
        }
    }

    #[test]
    fn the_thermal_page_gives_its_equations_and_coupling() {
        let html = index_html(&Fmu::thermal());
        for needle in [
            "C · dT/dt = Q_sun − Q_conv − Q_rad − Q_cool",
            "h_c = 5.7 + 3.8 · wind_speed",
            "T_sky  = 0.0552 · (t_amb + 273.15)^1.5",
            "f_T(T_opt) = 1",
            "<code>f_T</code> to the BpvPlant input\n<code>bio_scale</code>",
            "<code>E_net</code> minus the thermal FMU's <code>E_cool</code>",
            "<h2>Variables</h2>",
            "<td><code>cool.T_set</code></td>",
        ] {
            assert!(html.contains(needle), "{needle:?} missing");
        }
    }
}
