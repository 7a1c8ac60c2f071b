//! `documentation/index.html`: the model's own page (equations, coupling) followed
//! by the variable table generated from the description, so the page and the
//! binary cannot disagree about names, units or defaults.

use model_description::{ScalarVariable, TypeElement};

use crate::Fmu;

/// Escape text for HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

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
    }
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
{model}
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
    )
}
