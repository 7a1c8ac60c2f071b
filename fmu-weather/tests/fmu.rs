//! BpvWeather through the FMI C functions (in process): the file named by the String
//! parameter `file` is read at fmi2ExitInitializationMode against the resource
//! location given to fmi2Instantiate, the outputs follow the file, errors name the
//! file, line and field, and warnings reach the log.

mod common;

use fmu_export::harness::Harness;
use fmu_weather::fmu::vr;
use fmu_weather::{BpvWeather, HOURS};

use common::*;

const OK: u32 = 0;
const WARNING: u32 = 1;
const ERROR: u32 = 3;

const OUTS: [u32; 6] = [
    vr::DNI,
    vr::DHI,
    vr::GHI,
    vr::T_AMB,
    vr::WIND_SPEED,
    vr::WIND_DIR,
];

fn values(s: &fmu_weather::Sample) -> Vec<f64> {
    vec![s.dni, s.dhi, s.ghi, s.t_amb, s.wind_speed, s.wind_dir]
}

#[test]
fn table_and_description_are_clean() {
    assert_eq!(
        fmu_export::check_table::<BpvWeather>(),
        Vec::<String>::new()
    );
    let md = fmu_export::model_description::<BpvWeather>();
    assert_eq!(model_description::lint(&md), Vec::<String>::new());
    let xml = md.to_xml();
    for needle in [
        r#"<DefaultExperiment startTime="0" stopTime="31536000" stepSize="60"/>"#,
        r#"name="file" valueReference="100""#,
        r#"<String start="723170TYA.CSV"/>"#,
        r#"name="site.latitude" valueReference="200""#,
        r#"causality="calculatedParameter""#,
    ] {
        assert!(xml.contains(needle), "{needle} missing in\n{xml}");
    }
}

#[test]
fn a_relative_file_is_read_from_the_resources_and_followed() {
    let dir = temp_dir("fmu-relative");
    write(&dir, "w.csv", &tmy3(HOURS, row));
    let uri = format!("file://{}", dir.display());
    let mut h = Harness::<BpvWeather>::with_resources("weather", &uri);
    assert_eq!(h.set_strings(&[vr::FILE], &["w.csv"]), OK);
    h.init(0.0, None);
    // The site from the header: 36.1 N, 79.95 W, UTC-5, 273 m.
    let site = [
        vr::SITE_LATITUDE,
        vr::SITE_LONGITUDE,
        vr::SITE_UTC_OFFSET,
        vr::SITE_ELEVATION,
    ];
    assert_eq!(h.get_real(&site), (OK, vec![36.1, -79.95, -5.0, 273.0]));
    // Hour midpoints are the rows; between them the values are linear.
    let mut t = 0.0;
    for k in 0..48usize {
        let mid = (k as f64 + 0.5) * 3600.0;
        assert_eq!(h.do_step(t, mid - t), OK, "{:?}", h.log());
        t = mid;
        assert_eq!(h.get_real(&OUTS), (OK, values(&row(k))), "row {k}");
    }
    let mut expected = values(&row(47));
    let next = values(&row(48));
    assert_eq!(h.do_step(t, 1800.0), OK);
    for (e, n) in expected.iter_mut().zip(&next).take(5) {
        *e = 0.5 * (*e + n);
    }
    let (st, got) = h.get_real(&OUTS);
    assert_eq!(st, OK);
    for (g, e) in got.iter().zip(&expected).take(5) {
        assert!((g - e).abs() < 1e-9, "{got:?} vs {expected:?}");
    }
    assert_eq!(h.get_strings(&[vr::FILE]), (OK, vec![Some("w.csv".into())]));
}

#[test]
fn errors_name_the_file_line_and_field() {
    let dir = temp_dir("fmu-errors");
    // The third row (line 5) gets a dry bulb (field 8) that is not a number.
    let mut lines: Vec<String> = tmy3(HOURS, row).lines().map(str::to_owned).collect();
    let mut fields: Vec<String> = lines[4].split(',').map(str::to_owned).collect();
    fields[7] = "warm".into();
    lines[4] = fields.join(",");
    let text = lines.join("\n") + "\n";
    let path = write(&dir, "bad.csv", &text);
    let mut h = Harness::<BpvWeather>::new("weather");
    let abs = path.display().to_string();
    assert_eq!(h.set_strings(&[vr::FILE], &[&abs]), OK);
    assert_eq!(h.setup(0.0, None), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.exit_init(), ERROR);
    let msg = h.last_message().unwrap();
    assert!(
        msg.contains("fmi2ExitInitializationMode")
            && msg.contains(&abs)
            && msg.contains("line 5")
            && msg.contains("Dry-bulb"),
        "{msg}"
    );

    // A relative name without a resource location, and an empty name.
    let mut h = Harness::<BpvWeather>::new("weather");
    assert_eq!(h.set_strings(&[vr::FILE], &["w.epw"]), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.exit_init(), ERROR);
    assert!(h.last_message().unwrap().contains("resources"));
    // The default name is relative too: without a resource location it is refused
    // with the same reason.
    let mut h = Harness::<BpvWeather>::new("weather");
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.exit_init(), ERROR);
    assert!(h.last_message().unwrap().contains("'723170TYA.CSV'"));
    let mut h = Harness::<BpvWeather>::new("weather");
    assert_eq!(h.set_strings(&[vr::FILE], &[""]), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.exit_init(), ERROR);
    assert!(
        h.log()
            .iter()
            .any(|r| r.message.contains("invalid parameter file")),
        "{:?}",
        h.log()
    );
}

#[test]
fn missing_values_are_filled_with_a_logged_warning() {
    let dir = temp_dir("fmu-warn");
    let text = tmy3(HOURS, |k| {
        let mut r = row(k);
        if k == 10 {
            r.t_amb = -9900.0;
        }
        r
    });
    let path = write(&dir, "gap.csv", &text);
    // Logging off, as the project's masters run: the fill count still reaches the
    // master, and the call says so with fmi2Warning.
    let mut h = Harness::<BpvWeather>::try_instantiate("weather", None, 1, false).unwrap();
    assert_eq!(
        h.set_strings(&[vr::FILE], &[&path.display().to_string()]),
        OK
    );
    assert_eq!(h.setup(0.0, None), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.exit_init(), WARNING, "{:?}", h.log());
    assert!(
        h.log().iter().any(|r| r.status == 1
            && r.category == "logStatusWarning"
            && r.message.contains("1 missing value")),
        "{:?}",
        h.log()
    );
}

#[test]
fn states_keep_the_weather_and_reset_forgets_it() {
    let dir = temp_dir("fmu-state");
    let path = write(&dir, "w.epw", &epw(HOURS, row));
    let file = path.display().to_string();
    let mut h = Harness::<BpvWeather>::new("weather");
    assert_eq!(h.set_strings(&[vr::FILE], &[&file]), OK);
    h.init(0.0, None);
    assert_eq!(h.do_step(0.0, 1800.0), OK);
    let (_, saved) = h.get_state();
    let saved = saved.unwrap();
    let (_, at_half) = h.get_real(&OUTS);
    assert_eq!(h.do_step(1800.0, 7200.0), OK);
    let (st, bytes) = h.serialize(&saved);
    assert_eq!(st, OK);
    let mut other = Harness::<BpvWeather>::new("other");
    let (st, restored) = other.deserialize(&bytes);
    assert_eq!(st, OK, "{:?}", other.log());
    assert_eq!(other.set_state(&restored.unwrap()), OK);
    assert_eq!(other.get_real(&OUTS), (OK, at_half.clone()));
    assert_eq!(other.do_step(1800.0, 7200.0), OK);
    assert_eq!(other.get_real(&OUTS), h.get_real(&OUTS));
    assert_eq!(h.reset(), OK);
    assert_eq!(h.enter_init(), OK);
    // Reset restores the start value: the shipped file, not the one set before.
    assert_eq!(
        h.get_strings(&[vr::FILE]),
        (OK, vec![Some(fmu_weather::DEFAULT_FILE.to_owned())])
    );
}

#[test]
fn runs_on_its_defaults_from_the_shipped_resources() {
    // What a checker or `fmpy simulate` does first: no parameter set, the FMU's own
    // resources folder. The default `file` is the TMY3 file the packager puts there.
    let resources = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources");
    assert!(resources.join(fmu_weather::DEFAULT_FILE).is_file());
    let uri = format!("file://{}/", resources.display());
    let mut h = Harness::<BpvWeather>::with_resources("weather", &uri);
    h.init(0.0, None);
    // Greensboro, NC: the header of pvlib's 723170TYA.CSV.
    assert_eq!(h.get_real(&[vr::SITE_LATITUDE]), (OK, vec![36.1]));
    assert_eq!(h.do_step(0.0, 12.0 * 3600.0), OK, "{:?}", h.log());
    let (st, noon) = h.get_real(&[vr::DNI, vr::GHI]);
    assert_eq!(st, OK);
    assert!(noon[1] > 0.0, "1 January noon is daylight: {noon:?}");
}
