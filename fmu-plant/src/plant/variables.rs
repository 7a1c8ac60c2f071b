//! Every variable of INTERFACE.md's BpvPlant table declared once (field, default,
//! value reference, table row, bounds, description): the parameter, input and output
//! structs the plant is built from, and the table its FMI face serves.

use serde::{Deserialize, Serialize};

use super::{MountType, Plant, SkySource, StandbyMode};
use crate::physics::dynamics::Stiction;

const INF: f64 = f64::INFINITY;
/// Ceiling for irradiances and areal power densities (W/m²): seven times the solar
/// constant. With the other ceilings below it keeps every power and energy of an
/// accepted parameter set far from overflow, so a typo such as `1e308` is refused at
/// `fmi2SetReal` with its name instead of turning into an infinite output.
const MAX_IRRADIANCE: f64 = 1e4;
/// Ceiling for inertia, servo stiffness, friction torques and viscous coefficient.
const MAX_MECH: f64 = 1e9;
/// Ceiling for tube and linkage lengths (mm): a kilometre, so no sum or product of them
/// can overflow (a typo such as 1e308 is refused naming the variable).
const MAX_LENGTH: f64 = 1e6;
/// The lowest saturation irradiance accepted (W/m²): the Steele response divides by it,
/// and a vanishing I_sat overflows the exponential at the first light.
const MIN_I_SAT: f64 = 1.0;
/// The shortest RK4 substep and noise hold period (s): a day at this substep is 8.6e8
/// substeps, and the work of one step is bounded anyway (`step_work`).
const MIN_SUBSTEP: f64 = 1e-4;

// Value references: inputs 1–9, parameters 100–199 (by group in tens), calculated
// parameters 200–209, outputs 300–399.
fmu_export::declare_variables! {
    model Plant;

    /// The inputs, held over a communication step.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct PlantInputs at (inputs) {
        /// Commanded tilt rate (velocity-servo set point)
        // Generous: no drive comes near; bounds keep K_v·u finite.
        U_CMD = 1 => u_cmd: f64 = 0.0, "u_cmd"
            .unit("deg/s").range(-1000.0, 1000.0).input();
        /// External DNI, used when sky.source = 2 (input); a negative value reads as 0
        DNI_IN = 2 => dni_in: f64 = 0.0, "dni_in"
            .unit("W/m2").range(-INF, MAX_IRRADIANCE).input();
        /// External torque on the tilt axis (wind, imbalance)
        TAU_EXT = 3 => tau_ext: f64 = 0.0, "tau_ext" .unit("N.m").range(-1e6, 1e6).input();
        /// Multiplier on the biological power (from a thermal or electrochemical model)
        BIO_SCALE = 4 => bio_scale: f64 = 1.0, "bio_scale"
            .unit("1").range(0.0, 1000.0).input();
        /// Diffuse horizontal irradiance: isotropic sky, I_dif(tilt) = sky.diffuse_factor
        /// dhi_in (1 + cos tilt) / 2 on the aperture and on the sun-facing sensor
        DHI_IN = 5 => dhi_in: f64 = 0.0, "dhi_in"
            .unit("W/m2").range(0.0, MAX_IRRADIANCE).input();
    }

    /// Where the array stands and how its clock counts (`site.*`).
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct SiteParams at (params.site) {
        /// Latitude, north positive
        SITE_LATITUDE = 100 => latitude: f64 = 23.5, "site.latitude"
            .unit("deg").range(-90.0, 90.0).parameter();
        /// Longitude, east positive
        SITE_LONGITUDE = 101 => longitude: f64 = 120.0, "site.longitude"
            .unit("deg").range(-180.0, 180.0).parameter();
        /// UTC offset of the clock that simulation time counts (s since local midnight)
        SITE_UTC_OFFSET = 102 => utc_offset: f64 = 8.0, "site.utc_offset"
            .unit("h").range(-14.0, 14.0).parameter();
        /// Day of year at t = 0 (later days follow for runs past midnight)
        SITE_DAY_OF_YEAR = 103 => day_of_year: i32 = 172, "site.day_of_year"
            .int_range(1, 366).parameter();
    }

    /// The sky model (`sky.*`).
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct SkyParams at (params.sky) {
        /// Where the DNI comes from
        SKY_SOURCE = 110 => source: i32 = 1, "sky.source" .choices(SkySource::CHOICES).parameter();
        /// DNI at solar noon; <= 0 selects raw Meinel (sky.I_sc times transmittance)
        SKY_I_PEAK = 111 => i_peak: f64 = 1000.0, "sky.I_peak"
            .unit("W/m2").range(-INF, MAX_IRRADIANCE).parameter();
        /// Solar constant for raw Meinel (> 0)
        SKY_I_SC = 112 => i_sc: f64 = 1353.0, "sky.I_sc"
            .unit("W/m2").range(0.0, MAX_IRRADIANCE).above(0.0).parameter();
        /// Share of the isotropic sky the tubes see between their neighbours (calibration)
        SKY_DIFFUSE_FACTOR = 113 => diffuse_factor: f64 = 1.0, "sky.diffuse_factor"
            .unit("1").range(0.0, 10.0).parameter();
    }

    /// The tube array (`array.*`).
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct ArrayParams at (params.array) {
        /// Tube outer diameter (> 0)
        ARRAY_D = 120 => d: f64 = 50.0, "array.D"
            .unit("mm").range(0.0, MAX_LENGTH).above(0.0).parameter();
        /// Tube centre-to-centre pitch (must exceed array.D)
        ARRAY_P = 121 => p: f64 = 69.0, "array.P"
            .unit("mm").range(0.0, MAX_LENGTH).above(0.0).parameter();
        /// Aperture area A (> 0)
        ARRAY_AREA = 122 => area: f64 = 8.0, "array.area"
            .unit("m2").range(0.0, 1e6).above(0.0).parameter();
        /// Glass transmittance on I_eff, beam and diffuse (not on the sensor); 1: none
        ARRAY_GLASS_TRANSMITTANCE = 123 => glass_transmittance: f64 = 1.0,
            "array.glass_transmittance" .unit("1").range(0.0, 1.0).parameter();
    }

    /// The tilt linkage (`linkage.*`).
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct LinkageParams at (params.linkage) {
        /// Link length (> 0)
        LINKAGE_L = 130 => l: f64 = 300.0, "linkage.L"
            .unit("mm").range(0.0, MAX_LENGTH).above(0.0).parameter();
        /// Actuator stroke each way (0 < stroke <= 2 linkage.L)
        LINKAGE_STROKE = 131 => stroke: f64 = 280.0, "linkage.stroke"
            .unit("mm").range(0.0, MAX_LENGTH).above(0.0).parameter();
        /// Eccentricity (stroke + |e| <= 2 linkage.L)
        LINKAGE_E = 132 => e: f64 = 0.0, "linkage.e"
            .unit("mm").range(-MAX_LENGTH, MAX_LENGTH).parameter();
        /// Mounting angle added to the linkage tilt
        LINKAGE_BETA_OFFSET = 133 => beta_offset: f64 = 0.0, "linkage.beta_offset"
            .unit("deg").range(-90.0, 90.0).parameter();
        /// Rigid hardware tilt limit (0 < beta_hw <= 90)
        LINKAGE_BETA_HW = 134 => beta_hw: f64 = 70.0, "linkage.beta_hw"
            .unit("deg").range(0.0, 90.0).above(0.0).parameter();
    }

    /// What carries the array (`mount.*`).
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct MountParams at (params.mount) {
        /// Tracker or fixed plane (Baseline A)
        MOUNT_TYPE = 140 => kind: i32 = 1, "mount.type" .choices(MountType::CHOICES).parameter();
        /// Tilt of the fixed plane (mount.type = 2, fixed)
        MOUNT_FIXED_TILT = 141 => fixed_tilt: f64 = 23.5, "mount.fixed_tilt"
            .unit("deg").range(0.0, 90.0).parameter();
        /// Facing of the fixed plane, clockwise from north (180 = south)
        MOUNT_FIXED_AZIMUTH = 142 => fixed_azimuth: f64 = 180.0, "mount.fixed_azimuth"
            .unit("deg").range(0.0, 360.0).parameter();
    }

    /// The culture (`bio.*`).
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct BioParams at (params.bio) {
        /// Saturation irradiance of the Steele response (> 0)
        BIO_I_SAT = 150 => i_sat: f64 = 450.0, "bio.I_sat"
            .unit("W/m2").range(MIN_I_SAT, MAX_IRRADIANCE).parameter();
        /// Peak areal electrical power density of the biofilm
        BIO_P_MAX = 151 => p_max: f64 = 7.7, "bio.P_max"
            .unit("W/m2").range(0.0, MAX_IRRADIANCE).parameter();
        /// Band above bio.I_sat for t_over_band (the paper's +-20 W/m2 regulation band)
        BIO_EXPOSURE_BAND = 152 => exposure_band: f64 = 20.0, "bio.exposure_band"
            .unit("W/m2").range(0.0, MAX_IRRADIANCE).parameter();
        /// Electrode extraction efficiency on P_bio (the paper's text: 0.82; 1: none)
        BIO_ETA_EXT = 153 => eta_ext: f64 = 1.0, "bio.eta_ext"
            .unit("1").range(0.0, 1.0).parameter();
    }

    /// The tilt axis and its drive (`mech.*`).
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct MechParams at (params.mech) {
        /// Inertia of the tilting array (> 0)
        MECH_J = 160 => j: f64 = 770.0, "mech.J"
            .unit("kg.m2").range(0.0, MAX_MECH).above(0.0).parameter();
        /// Velocity-servo stiffness, tau_drive = K_v (u_cmd - omega) (> 0)
        MECH_K_V = 161 => k_v: f64 = 100.0, "mech.K_v"
            .unit("N.m.s/deg").range(0.0, MAX_MECH).above(0.0).parameter();
        /// Static (break-away) friction torque (>= mech.tau_c)
        MECH_TAU_S = 162 => tau_s: f64 = 65.0, "mech.tau_s"
            .unit("N.m").range(0.0, MAX_MECH).parameter();
        /// Coulomb friction torque
        MECH_TAU_C = 163 => tau_c: f64 = 40.0, "mech.tau_c"
            .unit("N.m").range(0.0, MAX_MECH).parameter();
        /// Stribeck velocity (> 0)
        MECH_OMEGA_S = 164 => omega_s: f64 = 0.1, "mech.omega_s"
            .unit("deg/s").range(1e-6, 1000.0).parameter();
        /// Viscous friction coefficient
        MECH_B = 165 => b: f64 = 5.0, "mech.b" .unit("N.m.s/deg").range(0.0, MAX_MECH).parameter();
        /// Drive-chain efficiency (0 < eta <= 1)
        MECH_ETA_DRIVE = 166 => eta_drive: f64 = 0.6, "mech.eta_drive"
            .unit("1").range(0.0, 1.0).above(0.0).parameter();
        /// Standby power of the tracker electronics (tracker only)
        MECH_P_STANDBY = 167 => p_standby: f64 = 3.5, "mech.P_standby"
            .unit("W").range(0.0, 1e6).parameter();
        /// RK4 substep, aligned to startTime + k h (> 0, within RK4's stability limit)
        MECH_H = 168 => h: f64 = 0.1, "mech.h" .unit("s").range(MIN_SUBSTEP, INF).parameter();
        /// Start with the tilt aligned to the sun (clamped to the limits), else mech.beta_start
        MECH_START_ALIGNED = 169 => start_aligned: bool = true, "mech.start_aligned"
            .parameter();
        /// Start tilt when mech.start_aligned = false (within the linkage limits)
        MECH_BETA_START = 170 => beta_start: f64 = 0.0, "mech.beta_start"
            .unit("deg").range(-90.0, 90.0).parameter();
        /// Stick-slip rule of the tilt axis
        MECH_STICTION = 171 => stiction: i32 = 2, "mech.stiction"
            .choices(Stiction::CHOICES).parameter();
        /// When the tracker electronics draw mech.P_standby
        MECH_STANDBY_MODE = 172 => standby_mode: i32 = 1, "mech.standby_mode"
            .choices(StandbyMode::CHOICES).parameter();
        /// Draw of the tracker electronics while asleep (mech.standby_mode = 3)
        MECH_P_SLEEP = 173 => p_sleep: f64 = 0.35, "mech.P_sleep"
            .unit("W").range(0.0, 1e6).parameter();
        /// Idle time after the last command or motion before the electronics sleep
        /// (mech.standby_mode = 3)
        MECH_SLEEP_DELAY = 174 => sleep_delay: f64 = 300.0, "mech.sleep_delay"
            .unit("s").range(0.0, 1e9).parameter();
    }

    /// Noise on the reference sensor (`sensor.*`).
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct SensorParams at (params.sensor) {
        /// Standard deviation of the Gaussian noise on I_av (0: none)
        SENSOR_NOISE_SIGMA = 180 => noise_sigma: f64 = 0.0, "sensor.noise_sigma"
            .unit("W/m2").range(0.0, MAX_IRRADIANCE).parameter();
        /// Seed of the counter-based noise generator
        SENSOR_NOISE_SEED = 181 => noise_seed: i32 = 7, "sensor.noise_seed" .parameter();
        /// Start of the noise window
        SENSOR_NOISE_START = 182 => noise_start: f64 = 43200.0, "sensor.noise_start"
            .unit("s").parameter();
        /// End of the noise window (exclusive, >= sensor.noise_start)
        SENSOR_NOISE_STOP = 183 => noise_stop: f64 = 45000.0, "sensor.noise_stop"
            .unit("s").parameter();
        /// Hold period of a noise draw (> 0)
        SENSOR_NOISE_PERIOD = 184 => noise_period: f64 = 1.0, "sensor.noise_period"
            .unit("s").range(MIN_SUBSTEP, 86_400.0).parameter();
    }

    /// Every output of INTERFACE.md's BpvPlant table at the current time, and the
    /// calculated parameters. Always finite. Outputs change only in `fmi2DoStep`: no
    /// direct dependency on any input.
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    pub struct PlantOutputs at (outputs) {
        /// Lower tilt limit g(-stroke), clamped to -beta_hw
        LINKAGE_BETA_MIN = 200 => beta_min: f64, "linkage.beta_min"
            .unit("deg").calculated_parameter();
        /// Upper tilt limit g(+stroke), clamped to +beta_hw
        LINKAGE_BETA_MAX = 201 => beta_max: f64, "linkage.beta_max"
            .unit("deg").calculated_parameter();
        /// Tilt (encoder)
        BETA = 300 => beta: f64, "beta" .unit("deg").output().depends_on(&[]);
        /// Tilt rate
        OMEGA = 301 => omega: f64, "omega" .unit("deg/s").output().depends_on(&[]);
        /// Actuator displacement for the current tilt (inverse of the linkage)
        S_ACTUATOR = 302 => s_actuator: f64, "s_actuator" .unit("mm").output().depends_on(&[]);
        /// The tracker sits on a linkage limit
        AT_LIMIT = 303 => at_limit: bool, "at_limit" .output().depends_on(&[]);
        /// Solar zenith angle
        SUN_ZENITH = 310 => sun_zenith: f64, "sun_zenith" .unit("deg").output().depends_on(&[]);
        /// Solar azimuth, clockwise from north
        SUN_AZIMUTH = 311 => sun_azimuth: f64, "sun_azimuth"
            .unit("deg").output().depends_on(&[]);
        /// Solar altitude (negative at night)
        SUN_ALTITUDE = 312 => sun_altitude: f64, "sun_altitude"
            .unit("deg").output().depends_on(&[]);
        /// Direct normal irradiance
        DNI = 320 => dni: f64, "dni" .unit("W/m2").output().depends_on(&[]);
        /// Canyon-effect factor of the tube array
        XI = 321 => xi: f64, "xi" .unit("1").output().depends_on(&[]);
        /// Reference-sensor irradiance xi DNI + I_dif_av plus sensor noise (the switching
        /// signal)
        I_AV = 322 => i_av: f64, "I_av" .unit("W/m2").output().depends_on(&[]);
        /// Effective irradiance on the array
        I_EFF = 323 => i_eff: f64, "I_eff" .unit("W/m2").output().depends_on(&[]);
        /// Steele response f_bio(I_eff)
        F_BIO = 324 => f_bio: f64, "f_bio" .unit("1").output().depends_on(&[]);
        /// Diffuse irradiance on the sun-facing sensor, I_dif(theta_z) (to the controller's
        /// I_dif)
        I_DIF_AV = 325 => i_dif_av: f64, "I_dif_av" .unit("W/m2").output().depends_on(&[]);
        /// Biological electrical power
        P_BIO = 330 => p_bio: f64, "P_bio" .unit("W").output().depends_on(&[]);
        /// Drive electrical power
        P_DRIVE = 331 => p_drive: f64, "P_drive" .unit("W").output().depends_on(&[]);
        /// Standby power (tracker only)
        P_STANDBY = 332 => p_standby: f64, "P_standby" .unit("W").output().depends_on(&[]);
        /// P_bio - P_drive - P_standby
        P_NET = 333 => p_net: f64, "P_net" .unit("W").output().depends_on(&[]);
        /// Biological energy since startTime
        E_BIO = 340 => e_bio: f64, "E_bio" .unit("J").display_unit("kJ").output().depends_on(&[]);
        /// Drive energy since startTime
        E_DRIVE = 341 => e_drive: f64, "E_drive"
            .unit("J").display_unit("kJ").output().depends_on(&[]);
        /// Standby energy since startTime
        E_STANDBY = 342 => e_standby: f64, "E_standby"
            .unit("J").display_unit("kJ").output().depends_on(&[]);
        /// E_bio - E_drive - E_standby
        E_NET = 343 => e_net: f64, "E_net" .unit("J").display_unit("kJ").output().depends_on(&[]);
        /// Time with I_eff > bio.I_sat at substep starts (a knife-edge count in Mode II,
        /// where the controller holds I_eff at I_sat: judge exposure by H_over and
        /// t_over_band)
        T_OVER = 350 => t_over: f64, "t_over" .unit("s").output().depends_on(&[]);
        /// Time the tilt axis slipped (the slipping pieces of the substeps)
        T_MOVING = 351 => t_moving: f64, "t_moving" .unit("s").output().depends_on(&[]);
        /// Time with I_eff > bio.I_sat + bio.exposure_band at substep starts
        T_OVER_BAND = 352 => t_over_band: f64, "t_over_band"
            .unit("s").output().depends_on(&[]);
        /// Exposure dose above saturation, the integral of max(0, I_eff - bio.I_sat)
        H_OVER = 353 => h_over: f64, "H_over"
            .unit("J/m2").display_unit("kJ/m2").output().depends_on(&[]);
        /// Time the tracker electronics drew mech.P_standby (standby_mode 1: the whole
        /// run; 2: sun-up time; 3: time awake; fixed mount: 0)
        T_AWAKE = 354 => t_awake: f64, "t_awake" .unit("s").output().depends_on(&[]);
    }
}

/// Every parameter of INTERFACE.md's BpvPlant table, by group (`site.latitude` is
/// `params.site.latitude`). Units as in the interface (degrees, mm, …).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// `site.*`.
    pub site: SiteParams,
    /// `sky.*`.
    pub sky: SkyParams,
    /// `array.*`.
    pub array: ArrayParams,
    /// `linkage.*`.
    pub linkage: LinkageParams,
    /// `mount.*`.
    pub mount: MountParams,
    /// `bio.*`.
    pub bio: BioParams,
    /// `mech.*`.
    pub mech: MechParams,
    /// `sensor.*`.
    pub sensor: SensorParams,
}
