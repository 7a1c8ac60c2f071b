//! A coupled run stepped by the coupling table ([`crate::coupling`]): the elements'
//! instances, the connections among them resolved to value references once, and the
//! stages. The master drives it one communication step at a time
//! ([`Coupled::set_stage_inputs`], [`Coupled::step_stage`]) and reads what it records
//! from the outputs the engine holds.
//!
//! Outputs are read once after each step of an element, when first needed (no FMU's
//! outputs change outside `fmi2DoStep`). An element's inputs are set only when one of
//! them differs from what was set last, by bits: an fmi2SetReal of the values an FMU
//! holds changes nothing (inputs are stored as given, and a value it accepted once it accepts again),
//! and between steps much repeats (a tracker at rest keeps its u_cmd, the weather is
//! constant for stretches).

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};

use crate::coupling::System;
use crate::{Fmu, Result};

/// An FMI call's error as text; out of the stepping path.
#[cold]
#[inline(never)]
fn failed(element: &str, what: &str, err: fmi::fmi2::Fmi2Error) -> String {
    format!("{element} {what}: {err}")
}

/// One element: its instance and the Real outputs read from it after each step.
struct Element<'a> {
    name: &'static str,
    fmu: &'a Fmu,
    inst: InstanceCS,
    substeps: u32,
    out_vrs: Vec<u32>,
    out_names: Vec<String>,
    out: Vec<f64>,
    /// Whether `out` holds the outputs as they are now.
    fresh: bool,
    /// Outputs the master replaces with a value of its own: (index, value).
    pinned: Vec<(usize, f64)>,
}

impl Element<'_> {
    /// Read the observed outputs unless they are fresh.
    #[inline]
    fn refresh(&mut self) -> Result<()> {
        if !self.fresh {
            self.inst
                .get_real(&self.out_vrs, &mut self.out)
                .map_err(|err| failed(self.name, "get", err))?;
            for &(i, v) in &self.pinned {
                self.out[i] = v;
            }
            self.fresh = true;
        }
        Ok(())
    }
}

/// The connected inputs of one element: value references, their sources (element,
/// output index), the values and bits last set (all of them known once `known`), and
/// room for a partial set.
struct Inputs {
    vrs: Vec<u32>,
    from: Vec<(usize, usize)>,
    sources: Vec<usize>,
    values: Vec<f64>,
    held: Vec<u64>,
    known: bool,
    part_vrs: Vec<u32>,
    part_values: Vec<f64>,
}

/// A coupled run of the elements of a system that the master has.
pub struct Coupled<'a> {
    system: &'static System,
    present: Vec<&'static str>,
    elements: Vec<Element<'a>>,
    inputs: Vec<Option<Inputs>>,
    stages: Vec<Vec<usize>>,
}

impl<'a> Coupled<'a> {
    /// A run of `system` with the elements named in `present` (the connections and
    /// stages of the others are left out); add each with [`Coupled::add`].
    pub fn new(system: &'static System, present: &[&'static str]) -> Self {
        Self {
            system,
            present: present.to_vec(),
            elements: vec![],
            inputs: vec![],
            stages: vec![],
        }
    }

    /// Add an element (instantiated, at least set up); returns its index.
    pub fn add(&mut self, name: &'static str, fmu: &'a Fmu, inst: InstanceCS) -> usize {
        self.elements.push(Element {
            name,
            fmu,
            inst,
            substeps: 1,
            out_vrs: vec![],
            out_names: vec![],
            out: vec![],
            fresh: false,
            pinned: vec![],
        });
        self.elements.len() - 1
    }

    /// The index of an element, if the run has it.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.elements.iter().position(|el| el.name == name)
    }

    /// Step element `e` in `n` doSteps of equal length per communication step.
    pub fn set_substeps(&mut self, e: usize, n: u32) {
        self.elements[e].substeps = n.max(1);
    }

    /// The value reference of a variable of element `e`.
    pub fn vr(&self, e: usize, name: &str) -> Result<u32> {
        self.elements[e].fmu.vr(name)
    }

    /// The instance of element `e`.
    pub fn instance(&mut self, e: usize) -> &mut InstanceCS {
        &mut self.elements[e].inst
    }

    /// Read these outputs of `e` with the others; returns their indices in
    /// [`Coupled::outputs`].
    pub fn observe(&mut self, e: usize, names: &[&str]) -> Result<Vec<usize>> {
        names.iter().map(|n| self.observe_one(e, n)).collect()
    }

    fn observe_one(&mut self, e: usize, name: &str) -> Result<usize> {
        let el = &mut self.elements[e];
        if let Some(i) = el.out_names.iter().position(|n| n == name) {
            return Ok(i);
        }
        el.out_vrs.push(el.fmu.vr(name)?);
        el.out_names.push(name.to_owned());
        el.out.push(f64::NAN);
        el.fresh = false;
        Ok(el.out.len() - 1)
    }

    /// Replace output `name` of `e` by `value` wherever the run uses it (connections
    /// and [`Coupled::outputs`]).
    pub fn pin(&mut self, e: usize, name: &str, value: f64) -> Result<()> {
        let i = self.observe_one(e, name)?;
        self.elements[e].pinned.push((i, value));
        Ok(())
    }

    /// The observed outputs of `e` as they are now (read if `e` stepped since).
    #[inline]
    pub fn outputs(&mut self, e: usize) -> Result<&[f64]> {
        self.refresh(e)?;
        Ok(&self.elements[e].out)
    }

    /// The observed outputs of `e` as last read, without reading them.
    #[inline]
    pub fn last_outputs(&self, e: usize) -> &[f64] {
        &self.elements[e].out
    }

    fn refresh(&mut self, e: usize) -> Result<()> {
        self.elements[e].refresh()
    }

    /// Tell the run that `e` was stepped outside it: its outputs are read anew.
    pub fn stepped(&mut self, e: usize) {
        self.elements[e].fresh = false;
    }

    fn is_present(&self, name: &str) -> bool {
        self.present.contains(&name)
    }

    /// Set the connected inputs of `e` that come from elements added before it, from
    /// their outputs now (in `e`'s initialization mode: the master initialises the
    /// elements in the system's order).
    pub fn set_initial_inputs(&mut self, e: usize) -> Result<()> {
        let name = self.elements[e].name;
        let (mut vrs, mut values) = (vec![], vec![]);
        for c in self.system.inputs_of(name) {
            let Some(src) = self.index(c.from).filter(|&s| s < e) else {
                continue;
            };
            let i = self.observe_one(src, c.output)?;
            let value = self.outputs(src)?[i];
            vrs.push(self.elements[e].fmu.vr(c.input)?);
            values.push(value);
        }
        if vrs.is_empty() {
            return Ok(());
        }
        let el = &mut self.elements[e];
        el.inst
            .set_real(&vrs, &values)
            .map_err(|err| format!("{name} inputs: {err}"))?;
        Ok(())
    }

    /// Resolve the connections among the elements present and the stages; call once
    /// all are added and initialised.
    pub fn start(&mut self) -> Result<()> {
        if let Some(name) = self.present.iter().find(|n| self.index(n).is_none()) {
            return Err(format!(
                "{}: element {name:?} was not added",
                self.system.name
            ));
        }
        let mut inputs = vec![];
        for e in 0..self.elements.len() {
            let name = self.elements[e].name;
            let mut set = Inputs {
                vrs: vec![],
                from: vec![],
                sources: vec![],
                values: vec![],
                held: vec![],
                known: false,
                part_vrs: vec![],
                part_values: vec![],
            };
            let links: Vec<_> = self
                .system
                .inputs_of(name)
                .filter(|c| self.is_present(c.from))
                .collect();
            for c in links {
                let src = self
                    .index(c.from)
                    .ok_or("a present element was not added")?;
                let i = self.observe_one(src, c.output)?;
                set.vrs.push(self.elements[e].fmu.vr(c.input)?);
                set.from.push((src, i));
                if !set.sources.contains(&src) {
                    set.sources.push(src);
                }
            }
            let n = set.vrs.len();
            (set.values, set.held) = (vec![0.0; n], vec![0; n]);
            set.part_vrs.reserve(n);
            set.part_values.reserve(n);
            inputs.push((!set.vrs.is_empty()).then_some(set));
        }
        self.inputs = inputs;
        self.stages = self
            .system
            .stages()
            .iter()
            .map(|s| s.iter().filter_map(|n| self.index(n)).collect::<Vec<_>>())
            .filter(|s| !s.is_empty())
            .collect();
        Ok(())
    }

    /// The stages: element indices in stepping order.
    pub fn stages(&self) -> &[Vec<usize>] {
        &self.stages
    }

    /// At the start of stage `s`: set every connected input of its elements.
    #[inline]
    pub fn set_stage_inputs(&mut self, s: usize) -> Result<()> {
        for k in 0..self.stages[s].len() {
            let e = self.stages[s][k];
            self.set_inputs(e, None)?;
        }
        Ok(())
    }

    /// Set the connected inputs of `e` (only those fed by `from`, if given) from the
    /// outputs as they are now, unless they all hold their values already.
    #[inline]
    pub fn set_inputs(&mut self, e: usize, from: Option<usize>) -> Result<()> {
        let Some(set) = self.inputs[e].as_mut() else {
            return Ok(());
        };
        for &src in &set.sources {
            self.elements[src].refresh()?;
        }
        // Without a branch per value: the sources' outputs change unpredictably.
        let mut changed = !set.known;
        let (vrs, values) = match from {
            None => {
                for (k, &(src, i)) in set.from.iter().enumerate() {
                    let value = self.elements[src].out[i];
                    changed |= set.held[k] != value.to_bits();
                    set.held[k] = value.to_bits();
                    set.values[k] = value;
                }
                set.known = true;
                (&set.vrs, &set.values)
            }
            Some(f) => {
                set.part_vrs.clear();
                set.part_values.clear();
                for (k, &(src, i)) in set.from.iter().enumerate() {
                    if src == f {
                        let value = self.elements[src].out[i];
                        changed |= set.held[k] != value.to_bits();
                        set.held[k] = value.to_bits();
                        set.part_vrs.push(set.vrs[k]);
                        set.part_values.push(value);
                    }
                }
                (&set.part_vrs, &set.part_values)
            }
        };
        if !changed || vrs.is_empty() {
            return Ok(());
        }
        let el = &mut self.elements[e];
        el.inst
            .set_real(vrs, values)
            .map_err(|err| failed(el.name, "inputs", err))?;
        Ok(())
    }

    /// Step the elements of stage `s` over [t, t + dt], in order.
    #[inline]
    pub fn step_stage(&mut self, s: usize, t: f64, dt: f64) -> Result<()> {
        for k in 0..self.stages[s].len() {
            let e = self.stages[s][k];
            self.step(e, t, dt)?;
        }
        Ok(())
    }

    /// Step element `e` over [t, t + dt] (in its substeps).
    #[inline]
    pub fn step(&mut self, e: usize, t: f64, dt: f64) -> Result<()> {
        let el = &mut self.elements[e];
        el.fresh = false;
        if el.substeps == 1 {
            el.inst
                .do_step(t, dt, true)
                .map_err(|err| format!("{} step at t = {t}: {err}", el.name))?;
            return Ok(());
        }
        let h = dt / f64::from(el.substeps);
        for j in 0..el.substeps {
            let tj = t + f64::from(j) * h;
            el.inst
                .do_step(tj, h, true)
                .map_err(|err| format!("{} step at t = {tj}: {err}", el.name))?;
        }
        Ok(())
    }

    /// fmi2Terminate every element, in the reverse order of adding.
    pub fn terminate(&mut self) -> Result<()> {
        for el in self.elements.iter_mut().rev() {
            el.inst
                .terminate()
                .map_err(|err| format!("{} terminate: {err}", el.name))?;
        }
        Ok(())
    }
}
