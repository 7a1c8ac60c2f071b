//! Every variable of INTERFACE.md's BpvThermal table declared once (field, default,
//! value reference, table row, bounds, description): the input and parameter structs
//! the model reads, and the table its FMI face serves.

use serde::{Deserialize, Serialize};

use super::{H_RANGE, I_EFF_RANGE, T_AMB_RANGE, T_PARAM_RANGE, Thermal, WIND_RANGE};

const T_LO: f64 = T_PARAM_RANGE.0;
const T_HI: f64 = T_PARAM_RANGE.1;
/// Ceiling of the heat capacity, J/K; with the other ceilings it keeps every flow and
/// rate far from overflow (Q_sun ≤ 10⁹ W, dT/dt ≤ 10⁹ K/s).
const MAX_C: f64 = 1e12;
/// Ceiling of the cooling gain (W/K) and capacity (W).
const MAX_COOL: f64 = 1e9;
/// Physical floors: the least COP of any cooler (thermoelectric ones reach 0.3; with
/// this floor and cool.Q_max, P_cool stays below 1e10 W), the smallest aperture, tube
/// diameter (mm) and length (m) of a photobioreactor. They keep the surface, hence
/// every loss, from vanishing against the absorbed sunlight.
const MIN_COP: f64 = 0.1;
const MIN_AREA: f64 = 0.01;
const MIN_D: f64 = 1.0;
const MIN_L_TUBE: f64 = 0.01;

// Value references: inputs 1–9, parameters 100–199 (by group in tens), outputs
// 300–399.
fmu_export::declare_variables! {
    model Thermal;

    /// The inputs, held over a communication step.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct ThermalInputs at (inputs) {
        /// Effective irradiance on the array, from the plant's I_eff
        I_EFF = 1 => i_eff: f64 = 0.0, "I_eff"
            .unit("W/m2").range(I_EFF_RANGE.0, I_EFF_RANGE.1).input();
        /// Ambient (dry-bulb) air temperature, from the weather FMU
        T_AMB = 2 => t_amb: f64 = 25.0, "t_amb"
            .unit("degC").range(T_AMB_RANGE.0, T_AMB_RANGE.1).input();
        /// Wind speed, from the weather FMU
        WIND_SPEED = 3 => wind_speed: f64 = 1.0, "wind_speed"
            .unit("m/s").range(WIND_RANGE.0, WIND_RANGE.1).input();
    }

    /// Every parameter of INTERFACE.md's BpvThermal table, in its units there (°C, mm,
    /// m, …); `cool.*` are the `cool_` fields.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct ThermalParams at (params) {
        /// Initial culture temperature, used when start_at_ambient is false
        T_START = 100 => t_start: f64 = 25.0, "T_start"
            .unit("degC").range(T_LO, T_HI).parameter();
        /// Start at the input t_amb (at the start time) instead of T_start
        START_AT_AMBIENT = 101 => start_at_ambient: bool = true, "start_at_ambient"
            .parameter();
        /// Heat capacity of culture, tubes and manifold
        C = 102 => c: f64 = 1.0e6, "C" .unit("J/K").range(1.0, MAX_C).parameter();
        /// Solar absorptance of the culture (0 < absorptance <= 1)
        ABSORPTANCE = 103 => absorptance: f64 = 0.80, "absorptance"
            .unit("1").range(0.0, 1.0).above(0.0).parameter();
        /// Long-wave emissivity of the tube surface (0 < emissivity <= 1)
        EMISSIVITY = 104 => emissivity: f64 = 0.90, "emissivity"
            .unit("1").range(0.0, 1.0).above(0.0).parameter();
        /// View factor from the tube surface to the sky
        F_SKY = 105 => f_sky: f64 = 0.5, "F_sky" .unit("1").range(0.0, 1.0).parameter();
        /// Aperture area A that receives I_eff (>= 0.01 m2)
        AREA = 106 => area: f64 = 8.0, "area"
            .unit("m2").range(MIN_AREA, 1e5).parameter();
        /// Number of tubes N (outer surface A_s = N pi D L_tube)
        TUBES = 107 => tubes: i32 = 77, "tubes" .int_range(1, 1_000_000).parameter();
        /// Tube outer diameter (>= 1 mm)
        D = 108 => d: f64 = 50.0, "D" .unit("mm").range(MIN_D, 1e4).parameter();
        /// Tube length (>= 0.01 m)
        L_TUBE = 109 => l_tube: f64 = 1.5, "L_tube"
            .unit("m").range(MIN_L_TUBE, 1e4).parameter();
        /// Minimum cardinal temperature: f_T = 0 at and below it
        T_MIN = 110 => t_min: f64 = 5.0, "T_min" .unit("degC").range(T_LO, T_HI).parameter();
        /// Optimum temperature: f_T = 1 (T_min < T_opt < T_max, T_opt >= (T_min + T_max)/2)
        T_OPT = 111 => t_opt: f64 = 30.0, "T_opt" .unit("degC").range(T_LO, T_HI).parameter();
        /// Maximum cardinal temperature: f_T = 0 at and above it
        T_MAX = 112 => t_max: f64 = 42.0, "T_max" .unit("degC").range(T_LO, T_HI).parameter();
        /// Proportional cooling on
        COOL_ENABLED = 120 => cool_enabled: bool = false, "cool.enabled" .parameter();
        /// Cooling set point: Q_cool = min(cool.Q_max, max(0, cool.K (T - cool.T_set)))
        COOL_T_SET = 121 => cool_t_set: f64 = 32.0, "cool.T_set"
            .unit("degC").range(T_LO, T_HI).parameter();
        /// Cooling gain
        COOL_K = 122 => cool_k: f64 = 2000.0, "cool.K"
            .unit("W/K").range(0.0, MAX_COOL).parameter();
        /// Cooling capacity
        COOL_Q_MAX = 123 => cool_q_max: f64 = 5000.0, "cool.Q_max"
            .unit("W").range(0.0, MAX_COOL).parameter();
        /// Coefficient of performance: P_cool = Q_cool / cool.COP (>= 0.1)
        COOL_COP = 124 => cool_cop: f64 = 3.0, "cool.COP"
            .unit("1").range(MIN_COP, 100.0).parameter();
        /// RK4 substep, aligned to startTime + k h (within RK4's stability limit)
        H = 130 => h: f64 = 1.0, "h" .unit("s").range(H_RANGE.0, H_RANGE.1).parameter();
    }

    // T and the integrals change only in fmi2DoStep; the heat flows are evaluated at
    // the current T with the current inputs, so Q_sun, Q_conv and Q_rad follow an
    // input set after the step (direct feedthrough), while Q_cool, P_cool and f_T are
    // functions of T alone.
    computed {
        /// Culture temperature
        T = 300 => f64 |m| m.outputs().temp, "T" .unit("degC").output().depends_on(&[]);
        /// Highest culture temperature so far (at substep ends)
        T_PEAK = 301 => f64 |m| m.outputs().t_peak, "T_peak"
            .unit("degC").output().depends_on(&[]);
        /// Cardinal temperature factor f_T(T), for the plant's bio_scale
        F_T = 302 => f64 |m| m.outputs().f_t, "f_T" .unit("1").output().depends_on(&[]);
        /// Absorbed sunlight, absorptance * area * I_eff
        Q_SUN = 310 => f64 |m| m.outputs().q_sun, "Q_sun"
            .unit("W").output().depends_on(&[vr::I_EFF]);
        /// Convection to the air, McAdams h_c = 5.7 + 3.8 wind_speed over A_s
        Q_CONV = 311 => f64 |m| m.outputs().q_conv, "Q_conv"
            .unit("W").output().depends_on(&[vr::T_AMB, vr::WIND_SPEED]);
        /// Long-wave exchange with the Swinbank sky
        Q_RAD = 312 => f64 |m| m.outputs().q_rad, "Q_rad"
            .unit("W").output().depends_on(&[vr::T_AMB]);
        /// Heat removed by cooling (0 unless cool.enabled)
        Q_COOL = 313 => f64 |m| m.outputs().q_cool, "Q_cool"
            .unit("W").output().depends_on(&[]);
        /// Cooling electricity Q_cool / cool.COP
        P_COOL = 314 => f64 |m| m.outputs().p_cool, "P_cool"
            .unit("W").output().depends_on(&[]);
        /// Cooling electricity since startTime (subtract from the plant's E_net)
        E_COOL = 320 => f64 |m| m.outputs().e_cool, "E_cool"
            .unit("J").display_unit("kJ").output().depends_on(&[]);
        /// Time with T >= T_max (culture at risk), counted by substep
        T_ABOVE_T_MAX = 330 => f64 |m| m.outputs().t_above_t_max, "t_above_T_max"
            .unit("s").output().depends_on(&[]);
    }
}
