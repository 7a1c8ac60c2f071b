//! The coupling graph of the three systems, written once: which element's output feeds
//! which element's input, and in which order the elements step. The packager writes
//! the SSDs' `ssd:Connections` and their `org.bpv-fmu.Stepping` annotation from it,
//! and the Rust masters step by it (MODEL.md sections 8, 11 and 12).
//!
//! Stepping, per communication step [t, t + dt]: the stages run in order; at the start
//! of a stage every connected input of the stage's elements is set from the outputs as
//! they are at that moment, then the stage's elements step in the listed order. Today
//! that is stage 1, the controller (its inputs are the plant's outputs at t; it
//! samples), and stage 2, thermal, plant and weather (the plant takes the weather at t,
//! the thermal `f_T` at t and the controller's `u_cmd` after its sample; the thermal
//! model takes the plant's `I_eff` and the weather at t). No FMU's outputs change
//! outside `fmi2DoStep`, so within a stage the order of the sets does not matter.
//!
//! A master with only some of the elements (Baseline A has no controller) uses the
//! connections among the elements it has and the stages without the others.

/// One connection: `from`'s output `output` feeds `to`'s input `input`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Connection {
    /// The element whose output it is.
    pub from: &'static str,
    /// The output's variable name.
    pub output: &'static str,
    /// The element whose input it is.
    pub to: &'static str,
    /// The input's variable name.
    pub input: &'static str,
}

const fn c(
    from: &'static str,
    output: &'static str,
    to: &'static str,
    input: &'static str,
) -> Connection {
    Connection {
        from,
        output,
        to,
        input,
    }
}

/// The pair's connections (MODEL.md section 8).
const PAIR_CONNECTIONS: &[Connection] = &[
    c("plant", "I_av", "controller", "I_av"),
    c("plant", "beta", "controller", "beta"),
    c("plant", "sun_zenith", "controller", "sun_zenith"),
    c("controller", "u_cmd", "plant", "u_cmd"),
];

/// The further connections with a weather FMU (MODEL.md sections 8 and 11).
const WEATHER_CONNECTIONS: &[Connection] = &[
    c("plant", "I_dif_av", "controller", "I_dif"),
    c("weather", "dni", "plant", "dni_in"),
    c("weather", "dhi", "plant", "dhi_in"),
];

/// The further connections with a thermal FMU (MODEL.md section 12).
const THERMAL_CONNECTIONS: &[Connection] = &[
    c("plant", "I_eff", "thermal", "I_eff"),
    c("weather", "t_amb", "thermal", "t_amb"),
    c("weather", "wind_speed", "thermal", "wind_speed"),
    c("thermal", "f_T", "plant", "bio_scale"),
];

/// The stages of every system; a system steps the elements of each that it has.
const STAGES: &[&[&str]] = &[&["controller"], &["thermal", "plant", "weather"]];

/// A coupled system: its elements, connections and stages.
#[derive(Debug)]
pub struct System {
    /// Name of the SSD and of its system.
    pub name: &'static str,
    /// The elements, in the order masters instantiate them.
    pub elements: &'static [&'static str],
    /// The connections, in groups (the pair's, then those each further FMU adds).
    groups: &'static [&'static [Connection]],
}

/// Plant and controller (`BpvSystem.ssp`).
pub const PAIR: System = System {
    name: "BpvSystem",
    elements: &["plant", "controller"],
    groups: &[PAIR_CONNECTIONS],
};

/// Weather, plant and controller (`BpvSystemWeather.ssp`).
pub const WEATHER: System = System {
    name: "BpvSystemWeather",
    elements: &["weather", "plant", "controller"],
    groups: &[PAIR_CONNECTIONS, WEATHER_CONNECTIONS],
};

/// Weather, plant, controller and thermal (`BpvSystemThermal.ssp`).
pub const THERMAL: System = System {
    name: "BpvSystemThermal",
    elements: &["weather", "plant", "controller", "thermal"],
    groups: &[PAIR_CONNECTIONS, WEATHER_CONNECTIONS, THERMAL_CONNECTIONS],
};

/// The three systems, as the packager ships them.
pub const SYSTEMS: [&System; 3] = [&PAIR, &WEATHER, &THERMAL];

impl System {
    /// Every connection, in the order the SSD lists them.
    pub fn connections(&self) -> impl Iterator<Item = &'static Connection> + '_ {
        self.groups.iter().flat_map(|g| g.iter())
    }

    /// The connections into `element`.
    pub fn inputs_of<'a>(
        &'a self,
        element: &'a str,
    ) -> impl Iterator<Item = &'static Connection> + 'a {
        self.connections().filter(move |c| c.to == element)
    }

    /// The stages, each with the elements of this system in the order they step; a
    /// stage with none of them is left out.
    pub fn stages(&self) -> Vec<Vec<&'static str>> {
        STAGES
            .iter()
            .map(|s| {
                s.iter()
                    .copied()
                    .filter(|e| self.elements.contains(e))
                    .collect::<Vec<_>>()
            })
            .filter(|s| !s.is_empty())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_connection_joins_two_elements_of_its_system() {
        for system in SYSTEMS {
            for c in system.connections() {
                assert!(system.elements.contains(&c.from), "{} {c:?}", system.name);
                assert!(system.elements.contains(&c.to), "{} {c:?}", system.name);
                assert_ne!(c.from, c.to, "{c:?}");
            }
        }
    }

    #[test]
    fn an_input_is_fed_once() {
        for system in SYSTEMS {
            let mut inputs: Vec<_> = system.connections().map(|c| (c.to, c.input)).collect();
            let n = inputs.len();
            inputs.sort();
            inputs.dedup();
            assert_eq!(inputs.len(), n, "{}", system.name);
        }
    }

    #[test]
    fn each_element_steps_once_controller_first() {
        for system in SYSTEMS {
            let stages = system.stages();
            let mut stepped: Vec<_> = stages.concat();
            assert_eq!(stages[0], ["controller"], "{}", system.name);
            stepped.sort();
            let mut elements = system.elements.to_vec();
            elements.sort();
            assert_eq!(stepped, elements, "{}", system.name);
        }
        assert_eq!(
            THERMAL.stages(),
            [vec!["controller"], vec!["thermal", "plant", "weather"]]
        );
        assert_eq!(PAIR.stages(), [vec!["controller"], vec!["plant"]]);
    }

    #[test]
    fn larger_systems_extend_the_smaller() {
        let pair: Vec<_> = PAIR.connections().collect();
        let weather: Vec<_> = WEATHER.connections().collect();
        let thermal: Vec<_> = THERMAL.connections().collect();
        assert_eq!(pair.len(), 4);
        assert_eq!(weather[..4], pair[..]);
        assert_eq!(thermal[..weather.len()], weather[..]);
        assert_eq!(thermal.len(), 11);
        assert_eq!(PAIR.inputs_of("plant").count(), 1);
        assert_eq!(THERMAL.inputs_of("plant").count(), 4);
    }
}
