//! fmi2Get* and fmi2Set*: value-reference lookup, the typed getters and setters and
//! the checks every set value passes.

use std::ffi::{CStr, CString, c_char};

use super::{Call, CallResult, Instance, State, Status};
use crate::model::{Access, Causality, FmuModel, VarType, Variability, Variable};

/// A Real variable as fmi2GetReal and fmi2SetReal need it while stepping.
pub(super) struct RealSlot<M> {
    get: Option<fn(&M) -> f64>,
    /// Inputs only: settable while stepping with no validation of the whole set.
    input: Option<RealInput<M>>,
}

impl<M> Clone for RealSlot<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for RealSlot<M> {}

/// A Real input's setter and bounds, as [`Variable::check_real`] reads them: a value is
/// taken if finite, at least `lo` (more than `lo` if `lo_exclusive`) and at most `hi`.
struct RealInput<M> {
    set: fn(&mut M, f64),
    lo: f64,
    hi: f64,
    lo_exclusive: bool,
}

impl<M> Clone for RealInput<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for RealInput<M> {}

impl<M> RealInput<M> {
    /// What [`Variable::check_real`] accepts (no bound: ±∞ and not exclusive).
    #[inline]
    fn accepts(&self, x: f64) -> bool {
        let above_lo = if self.lo_exclusive {
            x > self.lo
        } else {
            x >= self.lo
        };
        x.is_finite() && above_lo && x <= self.hi
    }
}

/// Value references up to this bound are looked up in a per-instance table, larger
/// ones by binary search (the table would grow with the largest value reference).
const DENSE_VR_LIMIT: u32 = 4096;

impl<M: FmuModel> Instance<M> {
    pub(super) fn real_slots() -> Box<[RealSlot<M>]> {
        let none = RealSlot {
            get: None,
            input: None,
        };
        let vars = M::variables();
        let mut table = vec![none; Self::dense_len()];
        for v in vars {
            let (Some(slot), Access::Real { get, set }) = (table.get_mut(v.vr as usize), v.access)
            else {
                continue;
            };
            slot.get = Some(get);
            if let (
                Causality::Input,
                Some(set),
                VarType::Real {
                    min,
                    max,
                    min_exclusive,
                    ..
                },
            ) = (v.causality, set, v.ty)
            {
                slot.input = Some(RealInput {
                    set,
                    lo: min.unwrap_or(f64::NEG_INFINITY),
                    hi: max.unwrap_or(f64::INFINITY),
                    lo_exclusive: min_exclusive && min.is_some(),
                });
            }
        }
        table.into_boxed_slice()
    }

    /// Length of a table indexed by value reference: one past the largest below
    /// `DENSE_VR_LIMIT`.
    fn dense_len() -> usize {
        M::variables()
            .iter()
            .map(|v| v.vr)
            .filter(|&vr| vr < DENSE_VR_LIMIT)
            .max()
            .map_or(0, |vr| vr as usize + 1)
    }

    pub(super) fn vr_table() -> Box<[u16]> {
        let vars = M::variables();
        if vars.len() >= usize::from(u16::MAX) {
            return Box::default(); // u16::MAX must mean "none": binary search only
        }
        let mut table = vec![u16::MAX; Self::dense_len()];
        for (i, v) in vars.iter().enumerate() {
            if let (Some(slot), Ok(i)) = (table.get_mut(v.vr as usize), u16::try_from(i)) {
                *slot = i;
            }
        }
        table.into_boxed_slice()
    }

    /// The variable of value reference `vr`. Every fmi2Get/fmi2Set looks up each of
    /// its value references, about ten per coupled communication step, so the common
    /// case is a table index (about 1 ns) rather than a binary search over the
    /// variable table (about 5 ns).
    fn lookup(&self, vr: u32) -> Option<&'static Variable<M>> {
        let vars = M::variables();
        match self.by_vr.get(vr as usize) {
            Some(&i) => vars.get(usize::from(i)),
            None => vars
                .binary_search_by_key(&vr, |v| v.vr)
                .ok()
                .map(|i| &vars[i]),
        }
    }

    fn prepare_get(&mut self, func: &'static str, vrs: &[u32], n_values: usize) -> CallResult {
        self.check(Call::Get, func)?;
        if vrs.len() != n_values {
            return Err(self.fail(func, "value and reference arrays differ in length"));
        }
        if self.s.state == State::InitializationMode {
            // The initial unknowns a master reads now must be those of the data the
            // parameters name (a weather file's site and first values), not defaults;
            // reading a parameter back needs no data.
            let computed = |v: &Variable<M>| {
                matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter | Causality::Local
                )
            };
            if self.load_pending && vrs.iter().any(|&vr| self.lookup(vr).is_some_and(computed)) {
                let resources = self.resources.as_deref().map_err(|e| e.as_str());
                if let Err(message) = self.s.model.load(resources) {
                    return Err(self.fail(func, &message));
                }
                self.load_pending = false;
                self.s.dirty = true;
            }
            self.refresh();
        }
        Ok(())
    }

    /// Shared body of the typed getters: `read` picks the getter of the matching
    /// type out of a variable's access, `None` for a variable of another type.
    fn get_values<T>(
        &mut self,
        func: &'static str,
        ty: &str,
        vrs: &[u32],
        values: &mut [T],
        read: impl Fn(&Self, Access<M>, u32) -> Option<T>,
    ) -> CallResult {
        self.prepare_get(func, vrs, values.len())?;
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            match self.lookup(vr).and_then(|v| read(self, v.access, vr)) {
                Some(x) => *out = x,
                None => return Err(self.unknown_vr(func, vr, ty)),
            }
        }
        Ok(())
    }

    /// The held value of computed Real `vr` (the rare path: its value is not finite).
    fn held(&self, vr: u32) -> Option<f64> {
        let i = self.computed.iter().position(|c| c.vr == vr)?;
        self.s.held.get(i).copied()
    }

    /// fmi2GetReal. A computed value that is not finite (after a failed step) is
    /// returned as its last finite value, as the log said when it happened.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> CallResult {
        if self.s.state == State::StepComplete && vrs.len() == values.len() {
            // While stepping: the same values (getter, or the held value of one that is
            // not finite) from the compact table; an unknown or non-Real reference takes
            // the general path, which reports it.
            let all_real = vrs.iter().zip(values.iter_mut()).all(|(&vr, out)| {
                match self.reals_by_vr.get(vr as usize).and_then(|r| r.get) {
                    Some(get) => {
                        let x = get(&self.s.model);
                        *out = if x.is_finite() {
                            x
                        } else {
                            self.held(vr).unwrap_or(x)
                        };
                        true
                    }
                    None => false,
                }
            });
            if all_real {
                return Ok(());
            }
        }
        self.get_values("fmi2GetReal", "Real", vrs, values, |me, a, vr| match a {
            Access::Real { get, .. } => {
                let x = get(&me.s.model);
                Some(if x.is_finite() {
                    x
                } else {
                    me.held(vr).unwrap_or(x)
                })
            }
            _ => None,
        })
    }

    /// fmi2GetInteger (also Enumeration variables).
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> CallResult {
        self.get_values(
            "fmi2GetInteger",
            "Integer",
            vrs,
            values,
            |me, a, _| match a {
                Access::Integer { get, .. } => Some(get(&me.s.model)),
                _ => None,
            },
        )
    }

    /// fmi2GetBoolean, into FMI Booleans (1 or 0) so that the C boundary needs no
    /// buffer of its own.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [i32]) -> CallResult {
        self.get_values(
            "fmi2GetBoolean",
            "Boolean",
            vrs,
            values,
            |me, a, _| match a {
                Access::Boolean { get, .. } => Some(i32::from(get(&me.s.model))),
                _ => None,
            },
        )
    }

    /// fmi2GetString: each value as a pointer to a NUL-terminated copy that this
    /// instance owns (see `strings_out`). The previous call's copies are dropped
    /// first; a refused call leaves `values` unwritten.
    pub fn get_string(&mut self, vrs: &[u32], values: &mut [*const c_char]) -> CallResult {
        const F: &str = "fmi2GetString";
        self.prepare_get(F, vrs, values.len())?;
        self.strings_out.clear();
        for &vr in vrs {
            let Some((v, get)) = self.lookup(vr).and_then(|v| match v.access {
                Access::String { get, .. } => Some((v, get)),
                _ => None,
            }) else {
                self.strings_out.clear();
                return Err(self.unknown_vr(F, vr, "String"));
            };
            match CString::new(get(&self.s.model)) {
                Ok(c) => self.strings_out.push(c),
                Err(_) => {
                    self.strings_out.clear();
                    let msg = format!(
                        "{} holds a NUL character, which a C string cannot hold",
                        v.name
                    );
                    return Err(self.fail(F, &msg));
                }
            }
        }
        for (out, c) in values.iter_mut().zip(&self.strings_out) {
            *out = c.as_ptr();
        }
        Ok(())
    }

    /// fmi2SetString, from the master's C strings (`None`: a NULL pointer). Every
    /// string is checked (not NULL, UTF-8, settable now) before any is applied; the
    /// model keeps its own copy.
    pub fn set_string(&mut self, vrs: &[u32], values: &[Option<&CStr>]) -> CallResult {
        const F: &str = "fmi2SetString";
        self.check(Call::Set, F)?;
        if vrs.len() != values.len() {
            return Err(self.fail(F, "value and reference arrays differ in length"));
        }
        let mut texts = Vec::with_capacity(values.len());
        for (&vr, value) in vrs.iter().zip(values) {
            let Some(v) = self.lookup(vr) else {
                return Err(self.fail(F, &format!("unknown value reference {vr}")));
            };
            let text = match value.map(|c| c.to_str()) {
                Some(Ok(text)) => text,
                Some(Err(e)) => {
                    let msg = format!(
                        "refused {} = {:?}: not UTF-8 ({e})",
                        v.name,
                        value.map(|c| c.to_string_lossy()).unwrap_or_default()
                    );
                    return Err(self.fail(F, &msg));
                }
                None => {
                    return Err(self.fail(F, &format!("refused {}: the value is NULL", v.name)));
                }
            };
            texts.push(Quoted(text));
        }
        self.set_values(
            F,
            vrs,
            &texts,
            |v, x| v.check_string(x.0),
            |v, m, x| {
                if let Access::String { set: Some(set), .. } = v.access {
                    set(m, x.0)
                }
            },
        )
    }

    fn unknown_vr(&mut self, func: &str, vr: u32, ty: &str) -> Status {
        let msg = match self.lookup(vr) {
            Some(v) => format!("value reference {vr} ({}) is not a {ty} variable", v.name),
            None => format!("unknown value reference {vr}"),
        };
        self.fail(func, &msg)
    }

    /// May this variable be set in the current state? `Err(reason)` if not.
    fn settable(&self, v: &Variable<M>) -> Result<(), String> {
        let is_input_or_param = matches!(v.causality, Causality::Input | Causality::Parameter);
        if !is_input_or_param {
            return Err(format!(
                "{} is a{} {:?}, which cannot be set",
                v.name,
                if v.causality == Causality::Output {
                    "n"
                } else {
                    ""
                },
                v.causality
            ));
        }
        if self.s.state == State::StepComplete
            && v.causality == Causality::Parameter
            && v.variability != Variability::Tunable
        {
            return Err(format!(
                "{} is a fixed parameter and cannot be changed after initialization",
                v.name
            ));
        }
        Ok(())
    }

    /// Shared body of the typed setters: check every value first, then apply them
    /// all, so that a refused call changes nothing. Tunable parameters set while
    /// stepping are applied tentatively: the whole parameter set must then pass the
    /// validation of fmi2ExitInitializationMode, or everything is rolled back.
    fn set_values<T: Copy + std::fmt::Display>(
        &mut self,
        func: &'static str,
        vrs: &[u32],
        values: &[T],
        check: impl Fn(&Variable<M>, T) -> Result<(), String>,
        apply: impl Fn(&Variable<M>, &mut M, T),
    ) -> CallResult {
        self.check(Call::Set, func)?;
        if vrs.len() != values.len() {
            return Err(self.fail(func, "value and reference arrays differ in length"));
        }
        // All or nothing: check every value first, then apply them. The second pass
        // looks the variables up again (cheap, see `lookup`) rather than collecting
        // them in a Vec, so that a set does not allocate: it sits in every
        // communication step of a co-simulation.
        let mut tunes = false;
        // Every refused value of the call is named (a String allocates only then).
        let mut refused = String::new();
        for (&vr, &x) in vrs.iter().zip(values) {
            let Some(v) = self.lookup(vr) else {
                return Err(self.fail(func, &format!("unknown value reference {vr}")));
            };
            if let Err(why) = self.settable(v).and_then(|()| check(v, x)) {
                if !refused.is_empty() {
                    refused.push_str("; ");
                }
                refused.push_str(&format!("{} = {x}: {why}", v.name));
            }
            tunes |= v.causality == Causality::Parameter;
        }
        if !refused.is_empty() {
            return Err(self.fail(func, &format!("refused {refused}")));
        }
        let stepping = self.s.state == State::StepComplete;
        // Only a tunable changed between steps needs the copy: inputs, the common
        // case, are set without it.
        let before = (stepping && tunes).then(|| self.s.model.clone());
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Some(v) = self.lookup(vr) {
                apply(v, &mut self.s.model, x);
            }
        }
        if let Some(before) = before {
            let problems = self.s.model.validate();
            if !problems.is_empty() {
                self.s.model = before;
                return Err(self.refuse_problems(func, &problems));
            }
        }
        if !stepping {
            self.s.dirty = true;
            self.load_pending = true;
        }
        Ok(())
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        // While stepping, inputs that all pass their bounds are applied in order from
        // the compact table: what the general path does then (no parameter among them,
        // so no validation of the set, and nothing to mark dirty). Anything else, a
        // value to refuse included, takes the general path with its messages.
        if self.s.state == State::StepComplete && vrs.len() == values.len() {
            let input = |vr: u32| self.reals_by_vr.get(vr as usize).and_then(|r| r.input);
            let fine = vrs
                .iter()
                .zip(values)
                .all(|(&vr, &x)| input(vr).is_some_and(|i| i.accepts(x)));
            if fine {
                for (&vr, &x) in vrs.iter().zip(values) {
                    if let Some(i) = self.reals_by_vr.get(vr as usize).and_then(|r| r.input) {
                        (i.set)(&mut self.s.model, x);
                    }
                }
                return Ok(());
            }
        }
        self.set_values("fmi2SetReal", vrs, values, check_real, |v, m, x| {
            if let Access::Real { set: Some(set), .. } = v.access {
                set(m, x)
            }
        })
    }

    /// fmi2SetInteger (also Enumeration variables).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        self.set_values("fmi2SetInteger", vrs, values, check_integer, |v, m, x| {
            if let Access::Integer { set: Some(set), .. } = v.access {
                set(m, x)
            }
        })
    }

    /// fmi2SetBoolean, from FMI Booleans (0 is false, anything else true).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        self.set_values("fmi2SetBoolean", vrs, values, check_boolean, |v, m, x| {
            if let Access::Boolean { set: Some(set), .. } = v.access {
                set(m, x != 0)
            }
        })
    }
}

/// A string value in messages: quoted, so that an empty or padded value shows.
#[derive(Clone, Copy)]
struct Quoted<'a>(&'a str);

impl std::fmt::Display for Quoted<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}", self.0)
    }
}

pub(super) fn check_real<M: FmuModel>(v: &Variable<M>, x: f64) -> Result<(), String> {
    v.check_real(x)
}

pub(super) fn check_integer<M: FmuModel>(v: &Variable<M>, x: i32) -> Result<(), String> {
    v.check_integer(x)
}

fn check_boolean<M: FmuModel>(v: &Variable<M>, x: i32) -> Result<(), String> {
    // fmi2Boolean: any non-zero value is true.
    v.check_boolean(x != 0)
}
