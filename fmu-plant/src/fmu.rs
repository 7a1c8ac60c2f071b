//! The FMI face of [`Plant`]: model facts, the variable table (INTERFACE.md, BpvPlant)
//! and the [`FmuModel`] glue. Nothing but mapping; the physics is in [`crate::plant`].
#![deny(unsafe_code)]

use fmu_export::{EnumDef, FmuModel, ModelInfo, Problem, StepError, UnitDef, Variable, units};

use crate::plant::Plant;

/// Value references, grouped: inputs 1–9, parameters 100–199 (by group in tens),
/// calculated parameters 200–209, outputs 300–399. Explicit, so reordering the table
/// can never renumber a variable.
pub mod vr {
    /// `u_cmd` (input).
    pub const U_CMD: u32 = 1;
    /// `dni_in` (input).
    pub const DNI_IN: u32 = 2;
    /// `tau_ext` (input).
    pub const TAU_EXT: u32 = 3;
    /// `bio_scale` (input).
    pub const BIO_SCALE: u32 = 4;

    /// `site.latitude`.
    pub const SITE_LATITUDE: u32 = 100;
    /// `site.longitude`.
    pub const SITE_LONGITUDE: u32 = 101;
    /// `site.utc_offset`.
    pub const SITE_UTC_OFFSET: u32 = 102;
    /// `site.day_of_year`.
    pub const SITE_DAY_OF_YEAR: u32 = 103;
    /// `sky.source`.
    pub const SKY_SOURCE: u32 = 110;
    /// `sky.I_peak`.
    pub const SKY_I_PEAK: u32 = 111;
    /// `sky.I_sc`.
    pub const SKY_I_SC: u32 = 112;
    /// `array.D`.
    pub const ARRAY_D: u32 = 120;
    /// `array.P`.
    pub const ARRAY_P: u32 = 121;
    /// `array.area`.
    pub const ARRAY_AREA: u32 = 122;
    /// `linkage.L`.
    pub const LINKAGE_L: u32 = 130;
    /// `linkage.stroke`.
    pub const LINKAGE_STROKE: u32 = 131;
    /// `linkage.e`.
    pub const LINKAGE_E: u32 = 132;
    /// `linkage.beta_offset`.
    pub const LINKAGE_BETA_OFFSET: u32 = 133;
    /// `linkage.beta_hw`.
    pub const LINKAGE_BETA_HW: u32 = 134;
    /// `mount.type`.
    pub const MOUNT_TYPE: u32 = 140;
    /// `mount.fixed_tilt`.
    pub const MOUNT_FIXED_TILT: u32 = 141;
    /// `mount.fixed_azimuth`.
    pub const MOUNT_FIXED_AZIMUTH: u32 = 142;
    /// `bio.I_sat`.
    pub const BIO_I_SAT: u32 = 150;
    /// `bio.P_max`.
    pub const BIO_P_MAX: u32 = 151;
    /// `mech.J`.
    pub const MECH_J: u32 = 160;
    /// `mech.K_v`.
    pub const MECH_K_V: u32 = 161;
    /// `mech.tau_s`.
    pub const MECH_TAU_S: u32 = 162;
    /// `mech.tau_c`.
    pub const MECH_TAU_C: u32 = 163;
    /// `mech.omega_s`.
    pub const MECH_OMEGA_S: u32 = 164;
    /// `mech.b`.
    pub const MECH_B: u32 = 165;
    /// `mech.eta_drive`.
    pub const MECH_ETA_DRIVE: u32 = 166;
    /// `mech.P_standby`.
    pub const MECH_P_STANDBY: u32 = 167;
    /// `mech.h`.
    pub const MECH_H: u32 = 168;
    /// `mech.start_aligned`.
    pub const MECH_START_ALIGNED: u32 = 169;
    /// `mech.beta_start`.
    pub const MECH_BETA_START: u32 = 170;
    /// `sensor.noise_sigma`.
    pub const SENSOR_NOISE_SIGMA: u32 = 180;
    /// `sensor.noise_seed`.
    pub const SENSOR_NOISE_SEED: u32 = 181;
    /// `sensor.noise_start`.
    pub const SENSOR_NOISE_START: u32 = 182;
    /// `sensor.noise_stop`.
    pub const SENSOR_NOISE_STOP: u32 = 183;
    /// `sensor.noise_period`.
    pub const SENSOR_NOISE_PERIOD: u32 = 184;

    /// `linkage.beta_min` (calculated parameter).
    pub const LINKAGE_BETA_MIN: u32 = 200;
    /// `linkage.beta_max` (calculated parameter).
    pub const LINKAGE_BETA_MAX: u32 = 201;

    /// `beta`.
    pub const BETA: u32 = 300;
    /// `omega`.
    pub const OMEGA: u32 = 301;
    /// `s_actuator`.
    pub const S_ACTUATOR: u32 = 302;
    /// `at_limit`.
    pub const AT_LIMIT: u32 = 303;
    /// `sun_zenith`.
    pub const SUN_ZENITH: u32 = 310;
    /// `sun_azimuth`.
    pub const SUN_AZIMUTH: u32 = 311;
    /// `sun_altitude`.
    pub const SUN_ALTITUDE: u32 = 312;
    /// `dni`.
    pub const DNI: u32 = 320;
    /// `xi`.
    pub const XI: u32 = 321;
    /// `I_av`.
    pub const I_AV: u32 = 322;
    /// `I_eff`.
    pub const I_EFF: u32 = 323;
    /// `f_bio`.
    pub const F_BIO: u32 = 324;
    /// `P_bio`.
    pub const P_BIO: u32 = 330;
    /// `P_drive`.
    pub const P_DRIVE: u32 = 331;
    /// `P_standby`.
    pub const P_STANDBY: u32 = 332;
    /// `P_net`.
    pub const P_NET: u32 = 333;
    /// `E_bio`.
    pub const E_BIO: u32 = 340;
    /// `E_drive`.
    pub const E_DRIVE: u32 = 341;
    /// `E_standby`.
    pub const E_STANDBY: u32 = 342;
    /// `E_net`.
    pub const E_NET: u32 = 343;
    /// `t_over`.
    pub const T_OVER: u32 = 350;
    /// `t_moving`.
    pub const T_MOVING: u32 = 351;
}

static UNITS: [UnitDef; 13] = [
    units::ONE,
    units::DEG_ANGLE,
    units::DEG_PER_S,
    units::W_PER_M2,
    units::W,
    units::J,
    units::S,
    units::H,
    units::MM,
    units::M2,
    units::N_M,
    units::N_M_S_PER_DEG,
    units::KG_M2,
];

static ENUMS: [EnumDef; 2] = [
    EnumDef {
        name: "SkySource",
        items: &[
            (
                "clear_sky",
                1,
                "clear-sky Meinel DNI, normalised to sky.I_peak at solar noon",
            ),
            (
                "input",
                2,
                "DNI from the dni_in input (measured or TMY data)",
            ),
        ],
    },
    EnumDef {
        name: "MountType",
        items: &[
            (
                "tracker",
                1,
                "tilt tracker on the linkage, azimuth following the sun",
            ),
            (
                "fixed",
                2,
                "fixed plane (Baseline A): no dynamics, no actuator losses",
            ),
        ],
    },
];

static INFO: ModelInfo = ModelInfo {
    model_name: "BpvPlant",
    model_identifier: "BpvPlant",
    description: "Bio-photovoltaic tube array on a tilt tracker: sun position, clear-sky DNI, \
                  canyon factor, Steele biology, linkage limits, velocity servo with Stribeck \
                  friction (RK4 at mech.h), energy accounting",
    author: "BPV FMU project",
    version: env!("CARGO_PKG_VERSION"),
    default_experiment: (28800.0, 64800.0, 0.1),
    units: &UNITS,
    enumerations: &ENUMS,
};

type V = Variable<Plant>;

const INF: f64 = f64::INFINITY;
/// Ceiling for irradiances and areal power densities (W/m²): seven times the solar
/// constant. With the other ceilings below it keeps every power and energy of an
/// accepted parameter set far from overflow, so a typo such as `1e308` is refused at
/// `fmi2SetReal` with its name instead of turning into an infinite output.
const MAX_IRRADIANCE: f64 = 1e4;
/// Ceiling for inertia, servo stiffness, friction torques and viscous coefficient.
const MAX_MECH: f64 = 1e9;

/// A fixed Real parameter with unit, bounds and start value.
const fn param(
    vr: u32,
    name: &'static str,
    unit: &'static str,
    (lo, hi): (f64, f64),
    start: f64,
    get: fn(&Plant) -> f64,
    set: fn(&mut Plant, f64),
) -> V {
    V::real(vr, name, get)
        .unit(unit)
        .range(lo, hi)
        .start(start)
        .set_real(set)
        .parameter()
}

/// A Real output, cached at the end of each step: no direct dependency on any input.
const fn output(vr: u32, name: &'static str, unit: &'static str, get: fn(&Plant) -> f64) -> V {
    V::real(vr, name, get).unit(unit).output().depends_on(&[])
}

/// An energy output in J, shown in kJ.
const fn energy(vr: u32, name: &'static str, get: fn(&Plant) -> f64) -> V {
    output(vr, name, "J", get).display_unit("kJ")
}

static VARIABLES: [V; 64] = [
    // Inputs.
    V::real(vr::U_CMD, "u_cmd", |m| m.inputs.u_cmd)
        .describe("Commanded tilt rate (velocity-servo set point)")
        .unit("deg/s")
        // Generous: no drive comes near; bounds keep K_v·u finite.
        .range(-1000.0, 1000.0)
        .start(0.0)
        .set_real(|m, v| m.inputs.u_cmd = v)
        .input(),
    V::real(vr::DNI_IN, "dni_in", |m| m.inputs.dni_in)
        .describe("External DNI, used when sky.source = input; a negative value reads as 0")
        .unit("W/m2")
        .start(0.0)
        .set_real(|m, v| m.inputs.dni_in = v)
        .input(),
    V::real(vr::TAU_EXT, "tau_ext", |m| m.inputs.tau_ext)
        .describe("External torque on the tilt axis (wind, imbalance)")
        .unit("N.m")
        .range(-1e6, 1e6)
        .start(0.0)
        .set_real(|m, v| m.inputs.tau_ext = v)
        .input(),
    V::real(vr::BIO_SCALE, "bio_scale", |m| m.inputs.bio_scale)
        .describe("Multiplier on the biological power (from a thermal or electrochemical model)")
        .unit("1")
        .range(0.0, 1000.0)
        .start(1.0)
        .set_real(|m, v| m.inputs.bio_scale = v)
        .input(),
    // Site.
    param(
        vr::SITE_LATITUDE,
        "site.latitude",
        "deg",
        (-90.0, 90.0),
        23.5,
        |m| m.params.site_latitude,
        |m, v| m.params.site_latitude = v,
    )
    .describe("Latitude, north positive"),
    param(
        vr::SITE_LONGITUDE,
        "site.longitude",
        "deg",
        (-180.0, 180.0),
        120.0,
        |m| m.params.site_longitude,
        |m, v| m.params.site_longitude = v,
    )
    .describe("Longitude, east positive"),
    param(
        vr::SITE_UTC_OFFSET,
        "site.utc_offset",
        "h",
        (-14.0, 14.0),
        8.0,
        |m| m.params.site_utc_offset,
        |m, v| m.params.site_utc_offset = v,
    )
    .describe("UTC offset of the clock that simulation time counts (s since local midnight)"),
    V::integer(vr::SITE_DAY_OF_YEAR, "site.day_of_year", |m| {
        m.params.site_day_of_year
    })
    .describe("Day of year at t = 0 (later days follow for runs past midnight)")
    .int_range(1, 366)
    .start_int(172)
    .set_int(|m, v| m.params.site_day_of_year = v)
    .parameter(),
    // Sky.
    V::enumeration(vr::SKY_SOURCE, "sky.source", "SkySource", |m| {
        m.params.sky_source
    })
    .describe("Where the DNI comes from")
    .start_int(1)
    .set_int(|m, v| m.params.sky_source = v)
    .parameter(),
    param(
        vr::SKY_I_PEAK,
        "sky.I_peak",
        "W/m2",
        (-INF, MAX_IRRADIANCE),
        1000.0,
        |m| m.params.sky_I_peak,
        |m, v| m.params.sky_I_peak = v,
    )
    .describe("DNI at solar noon; <= 0 selects raw Meinel (sky.I_sc times transmittance)"),
    param(
        vr::SKY_I_SC,
        "sky.I_sc",
        "W/m2",
        (0.0, MAX_IRRADIANCE),
        1353.0,
        |m| m.params.sky_I_sc,
        |m, v| m.params.sky_I_sc = v,
    )
    .describe("Solar constant for raw Meinel (> 0)"),
    // Array.
    param(
        vr::ARRAY_D,
        "array.D",
        "mm",
        (0.0, INF),
        50.0,
        |m| m.params.array_D,
        |m, v| m.params.array_D = v,
    )
    .describe("Tube outer diameter (> 0)"),
    param(
        vr::ARRAY_P,
        "array.P",
        "mm",
        (0.0, INF),
        69.0,
        |m| m.params.array_P,
        |m, v| m.params.array_P = v,
    )
    .describe("Tube centre-to-centre pitch (must exceed array.D)"),
    param(
        vr::ARRAY_AREA,
        "array.area",
        "m2",
        (0.0, 1e6),
        8.0,
        |m| m.params.array_area,
        |m, v| m.params.array_area = v,
    )
    .describe("Aperture area A (> 0)"),
    // Linkage.
    param(
        vr::LINKAGE_L,
        "linkage.L",
        "mm",
        (0.0, INF),
        300.0,
        |m| m.params.linkage_L,
        |m, v| m.params.linkage_L = v,
    )
    .describe("Link length (> 0)"),
    param(
        vr::LINKAGE_STROKE,
        "linkage.stroke",
        "mm",
        (0.0, INF),
        280.0,
        |m| m.params.linkage_stroke,
        |m, v| m.params.linkage_stroke = v,
    )
    .describe("Actuator stroke each way (0 < stroke <= 2 linkage.L)"),
    param(
        vr::LINKAGE_E,
        "linkage.e",
        "mm",
        (-INF, INF),
        0.0,
        |m| m.params.linkage_e,
        |m, v| m.params.linkage_e = v,
    )
    .describe("Eccentricity (stroke + |e| <= 2 linkage.L)"),
    param(
        vr::LINKAGE_BETA_OFFSET,
        "linkage.beta_offset",
        "deg",
        (-90.0, 90.0),
        0.0,
        |m| m.params.linkage_beta_offset,
        |m, v| m.params.linkage_beta_offset = v,
    )
    .describe("Mounting angle added to the linkage tilt"),
    param(
        vr::LINKAGE_BETA_HW,
        "linkage.beta_hw",
        "deg",
        (0.0, 90.0),
        70.0,
        |m| m.params.linkage_beta_hw,
        |m, v| m.params.linkage_beta_hw = v,
    )
    .describe("Rigid hardware tilt limit (0 < beta_hw <= 90)"),
    // Mount.
    V::enumeration(vr::MOUNT_TYPE, "mount.type", "MountType", |m| {
        m.params.mount_type
    })
    .describe("Tracker or fixed plane (Baseline A)")
    .start_int(1)
    .set_int(|m, v| m.params.mount_type = v)
    .parameter(),
    param(
        vr::MOUNT_FIXED_TILT,
        "mount.fixed_tilt",
        "deg",
        (0.0, 90.0),
        23.5,
        |m| m.params.mount_fixed_tilt,
        |m, v| m.params.mount_fixed_tilt = v,
    )
    .describe("Tilt of the fixed plane (mount.type = fixed)"),
    param(
        vr::MOUNT_FIXED_AZIMUTH,
        "mount.fixed_azimuth",
        "deg",
        (0.0, 360.0),
        180.0,
        |m| m.params.mount_fixed_azimuth,
        |m, v| m.params.mount_fixed_azimuth = v,
    )
    .describe("Facing of the fixed plane, clockwise from north (180 = south)"),
    // Biology.
    param(
        vr::BIO_I_SAT,
        "bio.I_sat",
        "W/m2",
        (0.0, INF),
        450.0,
        |m| m.params.bio_I_sat,
        |m, v| m.params.bio_I_sat = v,
    )
    .describe("Saturation irradiance of the Steele response (> 0)"),
    param(
        vr::BIO_P_MAX,
        "bio.P_max",
        "W/m2",
        (0.0, MAX_IRRADIANCE),
        7.7,
        |m| m.params.bio_P_max,
        |m, v| m.params.bio_P_max = v,
    )
    .describe("Peak areal electrical power density of the biofilm"),
    // Mechanics.
    param(
        vr::MECH_J,
        "mech.J",
        "kg.m2",
        (0.0, MAX_MECH),
        770.0,
        |m| m.params.mech_J,
        |m, v| m.params.mech_J = v,
    )
    .describe("Inertia of the tilting array (> 0)"),
    param(
        vr::MECH_K_V,
        "mech.K_v",
        "N.m.s/deg",
        (0.0, MAX_MECH),
        100.0,
        |m| m.params.mech_K_v,
        |m, v| m.params.mech_K_v = v,
    )
    .describe("Velocity-servo stiffness, tau_drive = K_v (u_cmd - omega) (> 0)"),
    param(
        vr::MECH_TAU_S,
        "mech.tau_s",
        "N.m",
        (0.0, MAX_MECH),
        65.0,
        |m| m.params.mech_tau_s,
        |m, v| m.params.mech_tau_s = v,
    )
    .describe("Static (break-away) friction torque (>= mech.tau_c)"),
    param(
        vr::MECH_TAU_C,
        "mech.tau_c",
        "N.m",
        (0.0, MAX_MECH),
        40.0,
        |m| m.params.mech_tau_c,
        |m, v| m.params.mech_tau_c = v,
    )
    .describe("Coulomb friction torque"),
    param(
        vr::MECH_OMEGA_S,
        "mech.omega_s",
        "deg/s",
        (0.0, INF),
        0.1,
        |m| m.params.mech_omega_s,
        |m, v| m.params.mech_omega_s = v,
    )
    .describe("Stribeck velocity (> 0)"),
    param(
        vr::MECH_B,
        "mech.b",
        "N.m.s/deg",
        (0.0, MAX_MECH),
        5.0,
        |m| m.params.mech_b,
        |m, v| m.params.mech_b = v,
    )
    .describe("Viscous friction coefficient"),
    param(
        vr::MECH_ETA_DRIVE,
        "mech.eta_drive",
        "1",
        (0.0, 1.0),
        0.6,
        |m| m.params.mech_eta_drive,
        |m, v| m.params.mech_eta_drive = v,
    )
    .describe("Drive-chain efficiency (0 < eta <= 1)"),
    param(
        vr::MECH_P_STANDBY,
        "mech.P_standby",
        "W",
        (0.0, 1e6),
        3.5,
        |m| m.params.mech_P_standby,
        |m, v| m.params.mech_P_standby = v,
    )
    .describe("Standby power of the tracker electronics (tracker only)"),
    param(
        vr::MECH_H,
        "mech.h",
        "s",
        (0.0, INF),
        0.1,
        |m| m.params.mech_h,
        |m, v| m.params.mech_h = v,
    )
    .describe("RK4 substep, aligned to startTime + k h (> 0, within RK4's stability limit)"),
    V::boolean(vr::MECH_START_ALIGNED, "mech.start_aligned", |m| {
        m.params.mech_start_aligned
    })
    .describe(
        "Start with the tilt aligned to the sun (clamped to the limits), else mech.beta_start",
    )
    .start_bool(true)
    .set_bool(|m, v| m.params.mech_start_aligned = v)
    .parameter(),
    param(
        vr::MECH_BETA_START,
        "mech.beta_start",
        "deg",
        (-90.0, 90.0),
        0.0,
        |m| m.params.mech_beta_start,
        |m, v| m.params.mech_beta_start = v,
    )
    .describe("Start tilt when mech.start_aligned = false (within the linkage limits)"),
    // Sensor noise.
    param(
        vr::SENSOR_NOISE_SIGMA,
        "sensor.noise_sigma",
        "W/m2",
        (0.0, INF),
        0.0,
        |m| m.params.sensor_noise_sigma,
        |m, v| m.params.sensor_noise_sigma = v,
    )
    .describe("Standard deviation of the Gaussian noise on I_av (0: none)"),
    V::integer(vr::SENSOR_NOISE_SEED, "sensor.noise_seed", |m| {
        m.params.sensor_noise_seed
    })
    .describe("Seed of the counter-based noise generator")
    .start_int(7)
    .set_int(|m, v| m.params.sensor_noise_seed = v)
    .parameter(),
    param(
        vr::SENSOR_NOISE_START,
        "sensor.noise_start",
        "s",
        (-INF, INF),
        43200.0,
        |m| m.params.sensor_noise_start,
        |m, v| m.params.sensor_noise_start = v,
    )
    .describe("Start of the noise window"),
    param(
        vr::SENSOR_NOISE_STOP,
        "sensor.noise_stop",
        "s",
        (-INF, INF),
        45000.0,
        |m| m.params.sensor_noise_stop,
        |m, v| m.params.sensor_noise_stop = v,
    )
    .describe("End of the noise window (exclusive, >= sensor.noise_start)"),
    param(
        vr::SENSOR_NOISE_PERIOD,
        "sensor.noise_period",
        "s",
        (0.0, INF),
        1.0,
        |m| m.params.sensor_noise_period,
        |m, v| m.params.sensor_noise_period = v,
    )
    .describe("Hold period of a noise draw (> 0)"),
    // Calculated parameters.
    V::real(vr::LINKAGE_BETA_MIN, "linkage.beta_min", |m| {
        m.outputs().beta_min
    })
    .describe("Lower tilt limit g(-stroke), clamped to -beta_hw")
    .unit("deg")
    .calculated_parameter(),
    V::real(vr::LINKAGE_BETA_MAX, "linkage.beta_max", |m| {
        m.outputs().beta_max
    })
    .describe("Upper tilt limit g(+stroke), clamped to +beta_hw")
    .unit("deg")
    .calculated_parameter(),
    // Outputs.
    output(vr::BETA, "beta", "deg", |m| m.outputs().beta).describe("Tilt (encoder)"),
    output(vr::OMEGA, "omega", "deg/s", |m| m.outputs().omega).describe("Tilt rate"),
    output(vr::S_ACTUATOR, "s_actuator", "mm", |m| {
        m.outputs().s_actuator
    })
    .describe("Actuator displacement for the current tilt (inverse of the linkage)"),
    V::boolean(vr::AT_LIMIT, "at_limit", |m| m.outputs().at_limit)
        .describe("The tracker sits on a linkage limit")
        .output()
        .depends_on(&[]),
    output(vr::SUN_ZENITH, "sun_zenith", "deg", |m| {
        m.outputs().sun_zenith
    })
    .describe("Solar zenith angle"),
    output(vr::SUN_AZIMUTH, "sun_azimuth", "deg", |m| {
        m.outputs().sun_azimuth
    })
    .describe("Solar azimuth, clockwise from north"),
    output(vr::SUN_ALTITUDE, "sun_altitude", "deg", |m| {
        m.outputs().sun_altitude
    })
    .describe("Solar altitude (negative at night)"),
    output(vr::DNI, "dni", "W/m2", |m| m.outputs().dni).describe("Direct normal irradiance"),
    output(vr::XI, "xi", "1", |m| m.outputs().xi)
        .describe("Canyon-effect factor of the tube array"),
    output(vr::I_AV, "I_av", "W/m2", |m| m.outputs().I_av)
        .describe("Reference-sensor irradiance xi DNI plus sensor noise (the switching signal)"),
    output(vr::I_EFF, "I_eff", "W/m2", |m| m.outputs().I_eff)
        .describe("Effective irradiance on the array"),
    output(vr::F_BIO, "f_bio", "1", |m| m.outputs().f_bio).describe("Steele response f_bio(I_eff)"),
    output(vr::P_BIO, "P_bio", "W", |m| m.outputs().P_bio).describe("Biological electrical power"),
    output(vr::P_DRIVE, "P_drive", "W", |m| m.outputs().P_drive).describe("Drive electrical power"),
    output(vr::P_STANDBY, "P_standby", "W", |m| m.outputs().P_standby)
        .describe("Standby power (tracker only)"),
    output(vr::P_NET, "P_net", "W", |m| m.outputs().P_net).describe("P_bio - P_drive - P_standby"),
    energy(vr::E_BIO, "E_bio", |m| m.outputs().E_bio).describe("Biological energy since startTime"),
    energy(vr::E_DRIVE, "E_drive", |m| m.outputs().E_drive)
        .describe("Drive energy since startTime"),
    energy(vr::E_STANDBY, "E_standby", |m| m.outputs().E_standby)
        .describe("Standby energy since startTime"),
    energy(vr::E_NET, "E_net", |m| m.outputs().E_net).describe("E_bio - E_drive - E_standby"),
    output(vr::T_OVER, "t_over", "s", |m| m.outputs().t_over)
        .describe("Time with I_eff > bio.I_sat"),
    output(vr::T_MOVING, "t_moving", "s", |m| m.outputs().t_moving)
        .describe("Time the tilt axis moved"),
];

impl FmuModel for Plant {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn validate(&self) -> Vec<Problem> {
        Plant::validate(self)
    }

    fn initialize(&mut self, start_time: f64) {
        Plant::initialize(self, start_time);
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), StepError> {
        Plant::do_step(self, t, h);
        Ok(())
    }
}

#[cfg(test)]
mod tests;
