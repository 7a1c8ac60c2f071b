//! Typed views of the declared parameters (the physics modules' structs) and the
//! constants derived from them once per initialisation.

use serde::{Deserialize, Serialize};

use crate::physics::biology::Biology;
use crate::physics::dynamics::{Mechanics, Stiction};
use crate::physics::linkage::Linkage;
use crate::physics::noise::SensorNoise;
use crate::physics::sun::Site;

use super::PlantParams;

fmu_export::declare_choices! {
    /// Where the DNI comes from (`sky.source`).
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
    pub enum SkySource {
        /// Clear-sky Meinel model (§3).
        ClearSky = 1 => "clear_sky",
            "clear-sky Meinel DNI, normalised to sky.I_peak at solar noon";
        /// The `dni_in` input (measured or TMY data).
        Input = 2 => "input", "DNI from the dni_in input (measured or TMY data)";
    }
}

fmu_export::declare_choices! {
    /// What carries the array (`mount.type`).
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
    pub enum MountType {
        /// Single-axis tilt tracker with the linkage and servo (the azimuth follows the sun).
        Tracker = 1 => "tracker", "tilt tracker on the linkage, azimuth following the sun";
        /// Fixed plane (Baseline A): no dynamics, no actuator losses.
        Fixed = 2 => "fixed", "fixed plane (Baseline A): no dynamics, no actuator losses";
    }
}

fmu_export::declare_choices! {
    /// When the tracker draws its standby power (`mech.standby_mode`, §7).
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
    pub enum StandbyMode {
        /// The whole run (the paper).
        WholeRun = 1 => "whole_run", "the whole run (the paper)";
        /// Only while the sun is above the horizon (electronics that sleep at night).
        SunUp = 2 => "sun_up",
            "only while the sun is above the horizon (electronics that sleep at night)";
        /// While awake; `mech.P_sleep` once the axis has been idle for `mech.sleep_delay`.
        SleepWhenIdle = 3 => "sleep_when_idle",
            "mech.P_standby while awake, mech.P_sleep once the axis has been idle (u_cmd = 0, \
             omega = 0) for mech.sleep_delay";
    }
}

impl PlantParams {
    /// The site of the sun calculation.
    pub fn site(&self) -> Site {
        Site {
            latitude: self.site.latitude,
            longitude: self.site.longitude,
            utc_offset: self.site.utc_offset,
            day_of_year: self.site.day_of_year,
        }
    }

    /// The linkage geometry.
    pub fn linkage(&self) -> Linkage {
        Linkage {
            l: self.linkage.l,
            stroke: self.linkage.stroke,
            e: self.linkage.e,
            beta_offset: self.linkage.beta_offset,
            beta_hw: self.linkage.beta_hw,
        }
    }

    /// The mechanical parameters of the tilt axis.
    pub fn mechanics(&self) -> Mechanics {
        Mechanics {
            j: self.mech.j,
            k_v: self.mech.k_v,
            tau_s: self.mech.tau_s,
            tau_c: self.mech.tau_c,
            omega_s: self.mech.omega_s,
            b: self.mech.b,
            eta_drive: self.mech.eta_drive,
        }
    }

    /// When the standby power is drawn; an invalid value reads as the default.
    pub fn standby_mode(&self) -> StandbyMode {
        StandbyMode::try_from(self.mech.standby_mode).unwrap_or(StandbyMode::WholeRun)
    }

    /// The stick-slip rule; an invalid value reads as the default (validation reports it).
    pub fn stiction(&self) -> Stiction {
        Stiction::try_from(self.mech.stiction).unwrap_or(Stiction::EventLocated)
    }

    /// The culture on the aperture.
    pub fn biology(&self) -> Biology {
        Biology {
            i_sat: self.bio.i_sat,
            p_max: self.bio.p_max,
            area: self.array.area,
            eta_ext: self.bio.eta_ext,
        }
    }

    /// The sensor-noise parameters.
    pub fn noise(&self) -> SensorNoise {
        SensorNoise {
            sigma: self.sensor.noise_sigma,
            seed: self.sensor.noise_seed,
            start: self.sensor.noise_start,
            stop: self.sensor.noise_stop,
            period: self.sensor.noise_period,
        }
    }

    /// The mount; an invalid value reads as the tracker (validation reports it).
    pub fn mount(&self) -> MountType {
        MountType::try_from(self.mount.kind).unwrap_or(MountType::Tracker)
    }

    /// The DNI source; an invalid value reads as clear sky (validation reports it).
    pub fn source(&self) -> SkySource {
        SkySource::try_from(self.sky.source).unwrap_or(SkySource::ClearSky)
    }
}

/// Constants derived from the parameters once, in [`Plant::initialize`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Derived {
    pub(super) start_time: f64,
    pub(super) h: f64,
    pub(super) mount: MountType,
    pub(super) source: SkySource,
    pub(super) site: Site,
    pub(super) linkage: Linkage,
    pub(super) mech: Mechanics,
    pub(super) noise: SensorNoise,
    pub(super) beta_min: f64,
    pub(super) beta_max: f64,
    /// D/P of the canyon factor.
    pub(super) d_over_p: f64,
    pub(super) bio: Biology,
    /// `sky.diffuse_factor`.
    pub(super) diffuse_factor: f64,
    /// `array.glass_transmittance` on I_eff.
    pub(super) glass: f64,
    pub(super) standby_mode: StandbyMode,
    /// bio.I_sat + bio.exposure_band: the threshold of t_over_band.
    pub(super) i_band: f64,
    pub(super) stiction: Stiction,
    pub(super) p_standby: f64,
    /// `mech.P_sleep` (tracker only) and `mech.sleep_delay` (§7, standby_mode 3).
    pub(super) p_sleep: f64,
    pub(super) sleep_delay: f64,
    /// sin, cos of the fixed plane's tilt β_f and azimuth γ_f.
    pub(super) sin_cos_tilt: (f64, f64),
    pub(super) sin_cos_gamma: (f64, f64),
}

impl Derived {
    pub(super) fn new(p: &PlantParams, start_time: f64) -> Self {
        let linkage = p.linkage();
        let mount = p.mount();
        Self {
            start_time,
            h: p.mech.h,
            mount,
            source: p.source(),
            site: p.site(),
            linkage,
            mech: p.mechanics(),
            noise: p.noise(),
            beta_min: linkage.beta_min(),
            beta_max: linkage.beta_max(),
            d_over_p: p.array.d / p.array.p,
            bio: p.biology(),
            diffuse_factor: p.sky.diffuse_factor,
            glass: p.array.glass_transmittance,
            standby_mode: p.standby_mode(),
            i_band: p.bio.i_sat + p.bio.exposure_band,
            stiction: p.stiction(),
            // §7: the fixed mount has no actuator losses at all.
            sin_cos_tilt: p.mount.fixed_tilt.to_radians().sin_cos(),
            sin_cos_gamma: p.mount.fixed_azimuth.to_radians().sin_cos(),
            p_standby: if mount == MountType::Tracker {
                p.mech.p_standby
            } else {
                0.0
            },
            p_sleep: if mount == MountType::Tracker {
                p.mech.p_sleep
            } else {
                0.0
            },
            sleep_delay: p.mech.sleep_delay,
        }
    }
}
