//! String variables through the C functions: the toy's `p.file` parameter, and a
//! model declared with `declare_variables!` that has a String field and a computed
//! String output.

mod toy;

use std::ffi::{CStr, c_char};

use fmu_export::harness::Harness;
use fmu_export::*;
use toy::*;

const OK: u32 = 0;
const ERROR: u32 = 3;

fn last_error(h: &Harness<Toy>) -> String {
    let log = h.log();
    let last = log.last().expect("something logged");
    assert_eq!(last.status, ERROR, "{last:?}");
    last.message.clone()
}

#[test]
fn the_table_and_the_description_carry_the_string() {
    // The toy is terse (no descriptions); what the table says of p.file is only that.
    let about_file: Vec<String> = check_table::<Toy>()
        .into_iter()
        .filter(|p| p.contains("p.file"))
        .collect();
    assert_eq!(about_file, ["p.file has no description"]);
    let md = model_description::<Toy>();
    assert_eq!(model_description::lint(&md), Vec::<String>::new());
    let xml = md.to_xml();
    let needle = r#"<ScalarVariable name="p.file" valueReference="107" causality="parameter" variability="fixed" initial="exact">"#;
    assert!(xml.contains(needle), "{xml}");
    // The start value is escaped for XML, and reads back as the declared text.
    let start = xml
        .split(needle)
        .nth(1)
        .and_then(|rest| rest.split("<String start=\"").nth(1))
        .and_then(|rest| rest.split('"').next())
        .expect("a String element with a start value");
    assert!(!start.contains('<') && !start.contains('"'), "{start}");
    let unescaped = start
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&");
    assert_eq!(unescaped, FILE_START);
}

#[test]
fn set_get_round_trip_and_reset_restores_the_start_value() {
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.set_strings(&[FILE], &["a/b c.csv"]), OK);
    assert_eq!(h.setup(0.0, None), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(
        h.get_strings(&[FILE]),
        (OK, vec![Some("a/b c.csv".to_owned())])
    );
    // Non-ASCII text, set again during initialisation.
    assert_eq!(h.set_strings(&[FILE], &["Zürich ☀.epw"]), OK);
    assert_eq!(h.exit_init(), OK);
    assert_eq!(
        h.get_strings(&[FILE, FILE]),
        (
            OK,
            vec![Some("Zürich ☀.epw".into()), Some("Zürich ☀.epw".into())]
        )
    );
    assert_eq!(h.reset(), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.get_strings(&[FILE]), (OK, vec![Some(FILE_START.into())]));
}

#[test]
fn the_fmu_copies_the_string_it_is_given() {
    let mut h = Harness::<Toy>::new("toy");
    let mut buf = *b"first.csv\0";
    let p = buf.as_ptr().cast::<c_char>();
    // SAFETY: `buf` is NUL-terminated and outlives the call.
    assert_eq!(unsafe { h.set_string_raw(&[FILE], &[p]) }, OK);
    buf[0] = b'X'; // the master reuses its buffer
    assert_eq!(&buf[..5], b"Xirst");
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.get_strings(&[FILE]), (OK, vec![Some("first.csv".into())]));
}

#[test]
fn returned_strings_stay_valid_until_the_next_call() {
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.set_strings(&[FILE], &["one.csv"]), OK);
    assert_eq!(h.enter_init(), OK);
    let (st, ptrs) = h.get_string_ptrs(&[FILE, FILE]);
    assert_eq!(st, OK);
    assert!(ptrs.iter().all(|p| !p.is_null()));
    // Read only after fmi2GetString returned and before any other call: the strings
    // belong to the instance, not to the call.
    for &p in &ptrs {
        // SAFETY: the FMU keeps them until the next call into the instance.
        assert_eq!(unsafe { CStr::from_ptr(p) }.to_str(), Ok("one.csv"));
    }
    // A refused get writes nothing.
    let (st, ptrs) = h.get_string_ptrs(&[FILE, K]);
    assert_eq!(st, ERROR);
    assert!(ptrs.iter().all(|p| p.is_null()), "{ptrs:?}");
}

#[test]
fn null_non_utf8_wrong_type_and_illegal_state_are_refused_by_name() {
    let mut h = Harness::<Toy>::new("toy");
    // SAFETY: NULL is allowed by set_string_raw's contract.
    assert_eq!(
        unsafe { h.set_string_raw(&[FILE], &[std::ptr::null()]) },
        ERROR
    );
    let msg = last_error(&h);
    assert!(msg.contains("fmi2SetString") && msg.contains("p.file") && msg.contains("NULL"));

    let mut h = Harness::<Toy>::new("toy");
    let latin1 = b"caf\xe9.csv\0";
    // SAFETY: NUL-terminated, alive during the call.
    let s = unsafe { h.set_string_raw(&[FILE], &[latin1.as_ptr().cast()]) };
    assert_eq!(s, ERROR);
    let msg = last_error(&h);
    assert!(msg.contains("p.file") && msg.contains("not UTF-8"), "{msg}");

    // All or nothing: a good string next to a wrong-typed variable changes nothing.
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.set_strings(&[FILE, K], &["x.csv", "y"]), ERROR);
    let msg = last_error(&h);
    assert!(msg.contains("p.k") && msg.contains("not a String"), "{msg}");
    assert_eq!(h.reset(), OK);
    assert_eq!(h.set_strings(&[FILE, FILE], &["x.csv", ""]), OK);
    assert_eq!(h.get_real(&[K]).0, ERROR, "no get before initialisation");
    let msg = last_error(&h);
    assert!(msg.contains("illegal call sequence"), "{msg}");

    // Wrong types the other way, and an unknown reference.
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.get_real(&[FILE]).0, ERROR);
    assert!(last_error(&h).contains("p.file"));
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.get_string(&[Y]), ERROR);
    assert!(last_error(&h).contains("value reference 300 (y) is not a String variable"));
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.set_strings(&[4242], &["x"]), ERROR);
    assert!(last_error(&h).contains("unknown value reference 4242"));

    // A fixed String parameter cannot change after initialisation.
    let mut h = Harness::<Toy>::new("toy");
    h.init(0.0, None);
    assert_eq!(h.set_strings(&[FILE], &["late.csv"]), ERROR);
    let msg = last_error(&h);
    assert!(msg.contains("p.file is a fixed parameter"), "{msg}");
    assert_eq!(h.get_strings(&[FILE]), (OK, vec![Some(FILE_START.into())]));
}

#[test]
fn validation_sees_the_string() {
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.set_strings(&[FILE], &[""]), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.exit_init(), ERROR);
    assert!(
        h.log()
            .iter()
            .any(|r| r.message.contains("invalid parameter p.file")
                && r.message.contains("must name a file")),
        "{:?}",
        h.log()
    );
    // A NUL cannot come through the C API, but a model built in Rust can hold one.
    let mut toy = Toy::default();
    toy.file.0 = "a\0b".into();
    let problems: Vec<Problem> = declared_problems(&toy)
        .into_iter()
        .filter(|p| p.variable == "p.file")
        .collect();
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert_eq!(problems[0].variable, "p.file");
    assert!(problems[0].reason.contains("NUL"), "{problems:?}");
}

#[test]
fn fmu_states_and_their_bytes_keep_the_string() {
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.set_strings(&[FILE], &["saved.csv"]), OK);
    let (st, saved) = h.get_state();
    assert_eq!(st, OK);
    let saved = saved.unwrap();
    assert_eq!(h.set_strings(&[FILE], &["changed.csv"]), OK);
    assert_eq!(h.set_state(&saved), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.get_strings(&[FILE]), (OK, vec![Some("saved.csv".into())]));

    let (st, bytes) = h.serialize(&saved);
    assert_eq!(st, OK);
    let mut other = Harness::<Toy>::new("other");
    let (st, restored) = other.deserialize(&bytes);
    assert_eq!(st, OK, "{:?}", other.log());
    assert_eq!(other.set_state(&restored.unwrap()), OK);
    assert_eq!(other.enter_init(), OK);
    assert_eq!(
        other.get_strings(&[FILE]),
        (OK, vec![Some("saved.csv".into())])
    );
    // A state of a model whose string holds a NUL is refused on the way in.
    let computed_reals = Toy::variables()
        .iter()
        .filter(|v| matches!(v.access, Access::Real { .. }))
        .filter(|v| !matches!(v.causality, Causality::Input | Causality::Parameter))
        .count();
    let mut bad = Toy::default();
    bad.file.0 = "a\0b".into();
    let snapshot = fmu_export::instance::Snapshot {
        model: bad,
        state: fmu_export::instance::State::Instantiated,
        time: 0.0,
        start_time: 0.0,
        stop_time: None,
        last_successful_time: 0.0,
        dirty: true,
        held: vec![0.0; computed_reals],
    };
    let blob = fmu_export::codec::encode(guid::<Toy>().as_str(), &snapshot);
    let (st, none) = other.deserialize(&blob);
    assert_eq!((st, none.is_none()), (ERROR, true));
    assert!(other.log().iter().any(|r| r.message.contains("p.file")));
}

/// A model declared with the macro: a String parameter field and a computed String.
mod declared {
    use fmu_export::*;
    use serde::{Deserialize, Serialize};

    #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
    pub struct Reader {
        pub p: Params,
        pub loaded: String,
    }

    fmu_export::declare_variables! {
        model Reader;
        /// Parameters.
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub struct Params at (p) {
            /// Weather file, relative to the resources
            FILE = 1 => file: String = "tmy3.csv", "file" .parameter();
            /// A number next to it
            SCALE = 2 => scale: f64 = 1.0, "scale" .unit("1").parameter();
        }
        computed {
            /// The file actually loaded
            LOADED = 3 => String |m: &Reader| m.loaded.as_str(), "loaded" .output();
        }
    }

    static INFO: ModelInfo = ModelInfo {
        model_name: "Reader",
        model_identifier: "Reader",
        description: "A String through declare_variables!",
        author: "test",
        version: "1",
        default_experiment: (0.0, 1.0, 1.0),
        units: &[UnitDef {
            name: "1",
            base: BaseUnit {
                kg: 0,
                m: 0,
                s: 0,
                a: 0,
                k: 0,
                mol: 0,
                cd: 0,
                rad: 0,
                factor: 1.0,
                offset: 0.0,
            },
            display_units: &[],
        }],
        enumerations: &[],
    };

    impl FmuModel for Reader {
        fn info() -> &'static ModelInfo {
            &INFO
        }
        fn variables() -> &'static [Variable<Self>] {
            VARIABLES
        }
        fn validate(&self) -> Vec<Problem> {
            declared_problems(self)
        }
        fn initialize(&mut self, _: f64) {
            self.loaded = format!("resources/{}", self.p.file);
        }
        fn do_step(&mut self, _: f64, _: f64) -> Result<(), StepError> {
            Ok(())
        }
    }
}

#[test]
fn declare_variables_takes_a_string_field() {
    use declared::{Reader, vr};
    assert_eq!(Reader::default().p.file, "tmy3.csv");
    assert_eq!(check_table::<Reader>(), Vec::<String>::new());
    let md = model_description::<Reader>();
    assert_eq!(model_description::lint(&md), Vec::<String>::new());
    let xml = md.to_xml();
    assert!(xml.contains(r#"<String start="tmy3.csv"/>"#), "{xml}");
    assert!(
        xml.contains(r#"name="loaded" valueReference="3" description="The file actually loaded" causality="output" variability="discrete" initial="calculated">"#),
        "{xml}"
    );
    let mut h = Harness::<Reader>::new("reader");
    assert_eq!(h.set_strings(&[vr::FILE], &["epw/x.epw"]), OK);
    h.init(0.0, None);
    assert_eq!(
        h.get_strings(&[vr::LOADED, vr::FILE]),
        (
            OK,
            vec![Some("resources/epw/x.epw".into()), Some("epw/x.epw".into())]
        )
    );
    // The output has no setter.
    assert_eq!(h.set_strings(&[vr::LOADED], &["x"]), ERROR);
}
