"""Things the reference model, the FMU master and the reports share: the FMU paths, the
result record, the three configurations, the paper's numbers (MODEL.md section 10), and
the reference model's own copy of the interface constants it needs.  The FMU side reads
the interface from the model descriptions (``experiments.engine.interface``)."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
FMU_DIR = REPO / "target" / "fmu"
PLANT_FMU = FMU_DIR / "BpvPlant.fmu"
CONTROLLER_FMU = FMU_DIR / "BpvController.fmu"
WEATHER_FMU = FMU_DIR / "BpvWeather.fmu"
THERMAL_FMU = FMU_DIR / "BpvThermal.fmu"

#: The reference model's own copy of part of the interface: reference.py imports these and
#: stays independent of the FMUs on purpose.  The FMU side reads the same things from the
#: model descriptions (experiments.engine.interface); tests/test_interface.py checks they agree.
#: Design day window (21 June, 08:00-18:00 local clock) and solar noon, s.
START, STOP = 28800.0, 64800.0
NOON = 43200.0
TRACKER, FIXED = 1, 2  # plant mount.type
DUAL_MODE, TRACKING = 1, 2  # controller strategy
CLEAR_SKY, EXTERNAL = 1, 2  # plant sky.source
#: Plant and controller outputs the reference model records.
PLANT_OUTPUTS = (
    "beta",
    "omega",
    "s_actuator",
    "sun_zenith",
    "sun_azimuth",
    "sun_altitude",
    "dni",
    "xi",
    "I_av",
    "I_eff",
    "f_bio",
    "P_bio",
    "P_drive",
    "P_standby",
    "P_net",
    "E_bio",
    "E_drive",
    "E_standby",
    "E_net",
    "t_over",
    "t_moving",
    "t_over_band",
    "H_over",
)
CONTROLLER_OUTPUTS = ("u_cmd", "beta_ref", "I_filt", "error", "mode", "switches")

#: Configurations (MODEL.md section 9) by choice name: plant choices, controller choices
#: (None = no controller), applied on top of any user overrides.  The FMU master looks the
#: values up in the model descriptions; CONFIGS holds the reference model's values.
CONFIGURATIONS: dict[str, tuple[dict[str, str], dict[str, str] | None]] = {
    "A": ({"mount.type": "fixed"}, None),
    "B": ({"mount.type": "tracker"}, {"strategy": "tracking"}),
    "dual": ({"mount.type": "tracker"}, {"strategy": "dual_mode"}),
    # MODEL.md section 8.2, beyond the paper (the reference model does not have it).
    "diffopt": ({"mount.type": "tracker"}, {"strategy": "diffuse_optimal"}),
}
#: The paper's three configurations (the design day, the reference model).
PAPER_CONFIGS = ("A", "B", "dual")
_REFERENCE_VALUES = {
    "tracker": TRACKER,
    "fixed": FIXED,
    "dual_mode": DUAL_MODE,
    "tracking": TRACKING,
}
CONFIGS: dict[str, tuple[dict, dict | None]] = {
    c: (
        {k: _REFERENCE_VALUES[v] for k, v in plant.items()},
        None if ctrl is None else {k: _REFERENCE_VALUES[v] for k, v in ctrl.items()},
    )
    for c, (plant, ctrl) in CONFIGURATIONS.items()
    if c in PAPER_CONFIGS
}
LABELS = {
    "A": "Baseline A (fixed mount)",
    "B": "Baseline B (tracking)",
    "dual": "Dual-mode",
    "diffopt": "Diffuse-optimal dual-mode (strategy 3)",
}


@dataclass
class Result:
    """Outcome of one day simulation, from either the reference model or the FMUs.

    Energies in J, times in s, the exposure dose ``H_over`` in J/m² (MODEL.md section 7:
    ``t_over`` is the knife-edge count of time above I_sat, ``t_over_band`` the time above
    I_sat + bio.exposure_band, ``H_over`` the integral of max(0, I_eff - I_sat)).  ``traj``
    maps signal names (``"time"``, plant and controller outputs) to arrays sampled at the
    communication points; empty when the run was not recorded.
    """

    config: str
    E_bio: float
    E_drive: float
    E_standby: float
    E_net: float
    t_over: float
    t_moving: float
    t_over_band: float
    H_over: float
    switches: int
    mode2_time: float
    I_eff_peak: float
    P_drive_peak: float
    run_length: float
    #: The plant's linkage limits (beta_min, beta_max) in deg, for plots.
    limits: tuple[float, float] = (float("nan"), float("nan"))
    #: Thermal totals (MODEL.md section 12) when a thermal FMU was coupled, else NaN:
    #: highest culture temperature (°C), time at or above T_max (s), the mean of the
    #: f_T held over the communication steps, and the cooling electricity (J).
    T_peak: float = float("nan")
    t_above_T_max: float = float("nan")
    f_T_mean: float = float("nan")
    E_cool: float = float("nan")
    traj: dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    @property
    def thermal(self) -> bool:
        """Whether a thermal FMU was coupled."""
        return self.E_cool == self.E_cool

    @property
    def E_system(self) -> float:
        """Net energy of the coupled system: the plant's E_net minus the cooling
        electricity (MODEL.md section 12); E_net without a thermal FMU."""
        return self.E_net - self.E_cool if self.thermal else self.E_net

    @property
    def duty_cycle(self) -> float:
        """Fraction of the run with the axis moving."""
        return self.t_moving / self.run_length

    def summary(self) -> dict[str, float]:
        """The scalar figures in report units (kJ, h)."""
        return {
            "E_net_kJ": self.E_net / 1e3,
            "E_bio_kJ": self.E_bio / 1e3,
            "E_drive_kJ": self.E_drive / 1e3,
            "E_standby_kJ": self.E_standby / 1e3,
            "t_over_h": self.t_over / 3600.0,
            "t_moving_s": self.t_moving,
            "t_over_band_h": self.t_over_band / 3600.0,
            "H_over_kJm2": self.H_over / 1e3,
            "switches": int(self.switches),
            "mode2_h": self.mode2_time / 3600.0,
            "I_eff_peak": self.I_eff_peak,
            "P_drive_peak_W": self.P_drive_peak,
            "duty_cycle_pct": 100.0 * self.duty_cycle,
        } | (
            {
                "T_peak_C": self.T_peak,
                "t_above_T_max_h": self.t_above_T_max / 3600.0,
                "f_T_mean": self.f_T_mean,
                "E_cool_kJ": self.E_cool / 1e3,
                "E_system_kJ": self.E_system / 1e3,
            }
            if self.thermal
            else {}
        )


def gain_pct(new: float, base: float) -> float:
    """Relative gain of ``new`` over ``base`` in percent; NaN over a base that is not
    positive (no percentage of nothing, and over a loss a better result would show as
    a negative gain)."""
    if not (base > 0.0 and math.isfinite(base)):
        return math.nan
    return 100.0 * (new / base - 1.0)


def fmt_or_na(x: float, fmt: str) -> str:
    """``fmt.format(x)``, or "n/a" where a ratio has no value (NaN, infinite)."""
    return fmt.format(x) if math.isfinite(x) else "n/a"


def write_atomic(path: Path, data: str | bytes) -> Path:
    """Write ``path`` through a temporary file beside it and ``os.replace``: an
    interrupted run (Ctrl-C) leaves the old file or none, never a truncated one."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        if isinstance(data, bytes):
            tmp.write_bytes(data)
        else:
            tmp.write_text(data)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


#: The paper's numbers (MODEL.md section 10): value, absolute tolerance, unit.  Where
#: each comes from is in PROVENANCE.
PAPER = {
    "E_net_A_implied": (1394.7, 0.01 * 1394.7, "kJ"),
    # This model's Baseline A (the paper prints none), checked tighter than the implied row.
    "E_net_A": (1393.7, 0.005 * 1393.7, "kJ"),
    "t_over_A": (4.24, 0.05, "h"),
    "E_net_dual": (1482.6, 0.01 * 1482.6, "kJ"),
    "gain_vs_A": (6.3, 1.0, "%"),
    "gain_vs_B": (14.9, 2.0, "%"),
    "E_standby": (126.0, 0.5, "kJ"),
    "t_over_B": (5.28, 0.15, "h"),
    "t_over_dual": (3.08, 0.2, "h"),
    "mode2": (5.28, 0.2, "h"),
    "switches": (2, 0, ""),
    "switches_noise": (2, 0, ""),
    "I_eff_peak": (571.0, 15.0, "W/m²"),
    "grid_best": (1554.2, 0.01 * 1554.2, "kJ"),
    "mc_vs_A_mean": (6.3, 1.0, "%"),
    "mc_vs_B_mean": (14.9, 2.5, "%"),
    "pmax_dual": (-13.9, 2.0, "kJ"),
    "pmax_B": (-27.1, 2.0, "kJ"),
    "pmax_A": (98.1, 2.0, "kJ"),
    # Reported side by side only; MODEL.md says this model's servo differs here.
    "duty_cycle": (0.21, None, "%"),
    "P_mech_peak": (9.5, None, "W"),
}
#: Where a PAPER figure comes from (MODEL.md section 10): "paper" = printed in the paper,
#: "implied" = follows from printed figures (the paper prints no Baseline A energy; its
#: +6.3 % over A implies 1482.6 / 1.063 = 1394.7 kJ), "ours" = this model's own figure,
#: which the paper does not print (Baseline A's 1393.7 kJ and 4.24 h), kept as checks.
PROVENANCE = {k: "paper" for k in PAPER} | {
    "E_net_A_implied": "implied",
    "E_net_A": "ours",
    "t_over_A": "ours",
}
PROVENANCE_TEXT = {"paper": "paper", "implied": "implied by the paper", "ours": "ours"}
