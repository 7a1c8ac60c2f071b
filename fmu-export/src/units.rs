//! The units of this project's FMUs, each declared once with its SI base-unit
//! exponents, so that every FMU (and the SSP system, which merges their unit tables)
//! defines `deg`, `W/m2`, … the same way. A model lists the ones it uses in
//! [`ModelInfo::units`](crate::ModelInfo::units).

use std::f64::consts::PI;

use crate::model::{BaseUnit, UnitDef};

/// kg^kg · m^m · s^s · rad^rad, times `factor`.
const fn si(kg: i32, m: i32, s: i32, rad: i32, factor: f64) -> BaseUnit {
    BaseUnit {
        kg,
        m,
        s,
        a: 0,
        k: 0,
        mol: 0,
        cd: 0,
        rad,
        factor,
        offset: 0.0,
    }
}

/// `base` times K^k, with an offset (value_SI = factor · value + offset).
const fn kelvin(mut base: BaseUnit, k: i32, offset: f64) -> BaseUnit {
    base.k = k;
    base.offset = offset;
    base
}

const fn unit(name: &'static str, base: BaseUnit) -> UnitDef {
    UnitDef {
        name,
        base,
        display_units: &[],
    }
}

/// Degrees to radians.
const DEG: f64 = PI / 180.0;

/// `1`: dimensionless.
pub const ONE: UnitDef = unit("1", si(0, 0, 0, 0, 1.0));
/// `deg` = π/180 rad.
pub const DEG_ANGLE: UnitDef = unit("deg", si(0, 0, 0, 1, DEG));
/// `deg/s`.
pub const DEG_PER_S: UnitDef = unit("deg/s", si(0, 0, -1, 1, DEG));
/// `1/s`.
pub const PER_S: UnitDef = unit("1/s", si(0, 0, -1, 0, 1.0));
/// `1/s2`.
pub const PER_S2: UnitDef = unit("1/s2", si(0, 0, -2, 0, 1.0));
/// `W/m2` = kg·s⁻³.
pub const W_PER_M2: UnitDef = unit("W/m2", si(1, 0, -3, 0, 1.0));
/// `W` = kg·m²·s⁻³.
pub const W: UnitDef = unit("W", si(1, 2, -3, 0, 1.0));
/// `J` = kg·m²·s⁻², displayed in kJ.
pub const J: UnitDef = UnitDef {
    name: "J",
    base: si(1, 2, -2, 0, 1.0),
    display_units: &[("kJ", 0.001, 0.0)],
};
/// `J/m2` = kg·s⁻², displayed in kJ/m2 (an exposure dose).
pub const J_PER_M2: UnitDef = UnitDef {
    name: "J/m2",
    base: si(1, 0, -2, 0, 1.0),
    display_units: &[("kJ/m2", 0.001, 0.0)],
};
/// `s`.
pub const S: UnitDef = unit("s", si(0, 0, 1, 0, 1.0));
/// `h` = 3600 s.
pub const H: UnitDef = unit("h", si(0, 0, 1, 0, 3600.0));
/// `mm` = 0.001 m.
pub const MM: UnitDef = unit("mm", si(0, 1, 0, 0, 0.001));
/// `m2`.
pub const M2: UnitDef = unit("m2", si(0, 2, 0, 0, 1.0));
/// `N.m` = kg·m²·s⁻².
pub const N_M: UnitDef = unit("N.m", si(1, 2, -2, 0, 1.0));
/// `N.m.s/deg` = kg·m²·s⁻¹·rad⁻¹ · 180/π.
pub const N_M_S_PER_DEG: UnitDef = unit("N.m.s/deg", si(1, 2, -1, -1, 180.0 / PI));
/// `kg.m2`.
pub const KG_M2: UnitDef = unit("kg.m2", si(1, 2, 0, 0, 1.0));
/// `m`.
pub const M: UnitDef = unit("m", si(0, 1, 0, 0, 1.0));
/// `m/s`.
pub const M_PER_S: UnitDef = unit("m/s", si(0, 1, -1, 0, 1.0));
/// `degC`: K with factor 1 and offset 273.15 (a temperature, not a difference).
pub const DEG_C: UnitDef = unit("degC", kelvin(si(0, 0, 0, 0, 1.0), 1, 273.15));
/// `W/K` = kg·m²·s⁻³·K⁻¹.
pub const W_PER_K: UnitDef = unit("W/K", kelvin(si(1, 2, -3, 0, 1.0), -1, 0.0));
/// `J/K` = kg·m²·s⁻²·K⁻¹.
pub const J_PER_K: UnitDef = unit("J/K", kelvin(si(1, 2, -2, 0, 1.0), -1, 0.0));
