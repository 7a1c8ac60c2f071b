//! Every variable of INTERFACE.md's BpvController table declared once: the input and
//! parameter structs the controller reads, and the table its FMI face serves.

use serde::{Deserialize, Serialize};

use super::{Controller, Strategy};

// Value references: inputs 1–9, parameters 100–199, outputs 300–399. Held outputs
// change only at samples, inside `fmi2DoStep`: discrete, and with no direct dependency
// on any input.
fmu_export::declare_variables! {
    model Controller;

    /// Inputs, read at each sample (held between samples by the master).
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct ControllerInputs at (inputs) {
        /// Reference-sensor beam irradiance inside the array (the switching signal)
        I_AV = 1 => i_av: f64 = 0.0, "I_av" .unit("W/m2").input();
        /// Encoder tilt of the array
        BETA = 2 => beta: f64 = 0.0, "beta" .unit("deg").input();
        /// Solar zenith angle, the Mode I target
        SUN_ZENITH = 3 => sun_zenith: f64 = 0.0, "sun_zenith" .unit("deg").input();
        /// Diffuse share of I_av, from the plant's I_dif_av: tilting attenuates only the
        /// rest (0: the paper's clear-sky law)
        I_DIF = 4 => i_dif: f64 = 0.0, "I_dif" .unit("W/m2").range(0.0, 1e4).input();
    }

    /// Parameters. `I_sat`, `dI_hys`, `K_p`, `K_i`, `K_d` and `omega_max` are tunable:
    /// they are read at every sample, so a change takes effect at the next one.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct ControllerParams at (params) {
        /// Control law
        STRATEGY = 100 => strategy: i32 = 1, "strategy" .choices(Strategy::CHOICES).parameter();
        /// Saturation irradiance: the defocusing setpoint (must be > 0)
        I_SAT = 101 => i_sat: f64 = 450.0, "I_sat" .unit("W/m2").range(1.0, 1e4).tunable();
        /// Hysteresis half-band: Mode II above I_sat + dI_hys, Mode I below I_sat - dI_hys
        DI_HYS = 102 => di_hys: f64 = 20.0, "dI_hys" .unit("W/m2").range(0.0, 1e4).tunable();
        /// Proportional gain
        K_P = 103 => k_p: f64 = 1.25, "K_p" .unit("1/s").range(0.0, MAX_GAIN).tunable();
        /// Integral gain
        K_I = 104 => k_i: f64 = 0.05, "K_i" .unit("1/s2").range(0.0, MAX_GAIN).tunable();
        /// Derivative gain (derivative on the measured tilt)
        K_D = 105 => k_d: f64 = 0.10, "K_d" .unit("1").range(0.0, MAX_GAIN).tunable();
        /// Sample period; samples at startTime + k*Ts (at least 1 ms: the work of a step
        /// grows with 1/Ts)
        TS = 106 => ts: f64 = 1.0, "Ts" .unit("s").range(1e-3, 86_400.0).parameter();
        /// Time constant of the first-order filter on I_av (0: no filter)
        TAU_F = 107 => tau_f: f64 = 15.0, "tau_f" .unit("s").range(0.0, 1e6).parameter();
        /// Slew-rate limit on the commanded tilt rate (must be > 0)
        OMEGA_MAX = 108 => omega_max: f64 = 1.4, "omega_max"
            .unit("deg/s").range(0.0, 1000.0).above(0.0).tunable();
        /// Lower clamp on beta_ref: the plant's linkage.beta_min (within -beta_hw)
        // The plant's linkage limits at L = 300 mm, stroke = 280 mm (MODEL.md §5).
        BETA_MIN = 109 => beta_min: f64 = -55.636, "beta_min"
            .unit("deg").range(-90.0, 90.0).parameter();
        /// Upper clamp on beta_ref: the plant's linkage.beta_max (within beta_hw)
        BETA_MAX = 110 => beta_max: f64 = 55.636, "beta_max"
            .unit("deg").range(-90.0, 90.0).parameter();
        /// Rigid dead zone: the command never takes the tilt beyond +-beta_hw (must be > 0)
        BETA_HW = 111 => beta_hw: f64 = 70.0, "beta_hw"
            .unit("deg").range(0.0, 90.0).above(0.0).parameter();
        /// Hold the axis (u_cmd = 0, no integral update) while |beta_ref - beta| <
        /// deadband, so the tracker moves in steps (0: the paper's PID)
        DEADBAND = 112 => deadband: f64 = 0.0, "deadband"
            .unit("deg").range(0.0, 90.0).tunable();
    }

    computed {
        /// Commanded tilt rate, held between samples (0 before the first sample)
        U_CMD = 300 => f64 |m| m.u_cmd(), "u_cmd"
            .unit("deg/s").output().discrete().depends_on(&[]);
        /// 1 tracking (Mode I), 2 defocusing (Mode II)
        MODE = 301 => i32 |m| m.mode().value(), "mode"
            .int_range(1, 2).output().discrete().depends_on(&[]);
        /// Target tilt at the last sample (0 before the first sample)
        BETA_REF = 302 => f64 |m| m.beta_ref(), "beta_ref"
            .unit("deg").output().discrete().depends_on(&[]);
        /// Filtered irradiance at the last sample (0 before the first sample)
        I_FILT = 303 => f64 |m| m.i_filt(), "I_filt"
            .unit("W/m2").output().discrete().depends_on(&[]);
        /// Mode switches so far
        SWITCHES = 304 => i32 |m| i32::try_from(m.switches()).unwrap_or(i32::MAX), "switches"
            .int_range(0, i32::MAX).output().discrete().depends_on(&[]);
        /// beta_ref - beta at the last sample (0 before the first sample)
        ERROR = 305 => f64 |m| m.error(), "error"
            .unit("deg").output().discrete().depends_on(&[]);
        /// The most light any tilt gives at the last sample (strategy 3; strategies 1, 2:
        /// I_filt; 0 before the first sample)
        I_MAX = 306 => f64 |m| m.i_max(), "I_max"
            .unit("W/m2").output().discrete().depends_on(&[]);
        /// The tilt that gives I_max at the last sample (strategy 3; strategies 1, 2:
        /// sun_zenith; 0 before the first sample)
        BETA_OPT = 307 => f64 |m| m.beta_opt(), "beta_opt"
            .unit("deg").output().discrete().depends_on(&[]);
    }
}

/// Ceiling for the PID gains: far beyond any tuning, and low enough that no product of a
/// gain with a tilt, rate or integral can overflow.
const MAX_GAIN: f64 = 1e6;
