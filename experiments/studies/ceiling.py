"""The ceiling and the best fixed tilt (MODEL.md section 13), vectorised with NumPy.

Quasi-static and with perfect knowledge: at each instant the array sits at the tilt that
gives it the most biology, with no dynamics and no drive energy.  For the tracker that
tilt comes from the closed form of section 8.2, ``I_eff(beta) = R_m cos(beta - beta_opt)
+ D_h/2``: the best Steele response over the three candidates ``beta_opt`` and
``beta_opt -+ delta`` (``delta`` the tilt off the optimum that gives exactly I_sat), each
clamped to the linkage limits, evaluated with the plant's own optics (section 3).  A
fixed mount uses the same integral with its own incidence; the best fixed tilt A* is its
maximum over tilt in [0, 90] deg facing the equator (golden section to 0.1 deg).

The weather comes through BpvWeather (the file's values at its hour midpoints, read by
:func:`experiments.studies.year.read_weather`) and is interpolated here exactly as the FMU does
(section 11: linearly between the midpoints (k - 0.5) * 3600 s, periodic over the
8760-hour year), then evaluated at the midpoints of ``step``-second intervals.  The
plant's parameters are the FMU's defaults (read from its model description) with the
caller's overrides, and its linkage limits come from the plant FMU itself.

Everything is a pure function of arrays, so a year at 60 s (525,600 instants) takes a
fraction of a second per evaluation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..engine import interface

DAY = 86400.0
YEAR_DAYS = 365
HOURS = 8760
#: The plant parameters the quasi-static integral reads.
PARAMS = (
    "site.latitude",
    "site.longitude",
    "site.utc_offset",
    "array.D",
    "array.P",
    "array.area",
    "array.glass_transmittance",
    "sky.diffuse_factor",
    "bio.I_sat",
    "bio.P_max",
    "bio.eta_ext",
    "mech.P_standby",
    "mech.P_sleep",
)
#: Golden-section tolerance on the fixed tilt, deg (section 13).
TILT_TOL = 0.1
_GOLD = (math.sqrt(5.0) - 1.0) / 2.0


@dataclass
class Sky:
    """The weather on the evaluation grid: instants ``t`` (s from 1 January 00:00 local
    standard time, the midpoints of intervals of length ``dt``), DNI and DHI (W/m2)."""

    t: np.ndarray
    dt: float
    dni: np.ndarray
    dhi: np.ndarray


def periodic_interp(t: np.ndarray, hourly: np.ndarray) -> np.ndarray:
    """Section 11's interpolation of hourly values placed at their hour midpoints,
    periodic over the 8760-hour year."""
    hourly = np.asarray(hourly, dtype=float)
    if hourly.shape != (HOURS,):
        raise ValueError(f"hourly series of {hourly.shape} values; a TMY year has {HOURS}")
    mid = (np.arange(HOURS) + 0.5) * 3600.0
    xp = np.concatenate(([mid[-1] - HOURS * 3600.0], mid, [mid[0] + HOURS * 3600.0]))
    fp = np.concatenate(([hourly[-1]], hourly, [hourly[0]]))
    return np.interp(np.mod(t, HOURS * 3600.0), xp, fp)


def sky(weather: dict, step: float = 60.0, days: tuple[int, int] = (0, YEAR_DAYS)) -> Sky:
    """The weather (``read_weather``'s hourly ``dni``, ``dhi``) at the midpoints of
    ``step``-second intervals over days ``[days[0], days[1])`` of the year."""
    n_per_day = DAY / step
    if step <= 0 or abs(n_per_day - round(n_per_day)) > 1e-9:
        raise ValueError(f"step = {step} s: must divide a day")
    n = int(round((days[1] - days[0]) * n_per_day))
    t = days[0] * DAY + (np.arange(n) + 0.5) * step
    return Sky(
        t=t, dt=step, dni=periodic_interp(t, weather["dni"]), dhi=periodic_interp(t, weather["dhi"])
    )


def plant_params(overrides: dict | None = None) -> dict[str, float]:
    """The plant parameters the integral needs: the FMU's defaults, then ``overrides``."""
    values = {name: float(interface.default("plant", name)) for name in PARAMS}
    for name, value in (overrides or {}).items():
        if name in values:
            values[name] = float(value)
    return values


def linkage_limits(overrides: dict | None = None) -> tuple[float, float]:
    """The plant FMU's linkage limits (its calculated parameters) for these overrides."""
    from ..engine.master import FmuFiles, Options, instance

    files = FmuFiles()
    try:
        pf = files.plant
        with instance(pf, "limits", dict(overrides or {}), Options()) as plant:
            return tuple(plant.getReal([pf.vr("linkage.beta_min"), pf.vr("linkage.beta_max")]))
    finally:
        files.cleanup()


@dataclass
class Sun:
    """Sun position (section 2) on a grid: cosine and sine of the zenith, azimuth (deg,
    clockwise from north)."""

    cos_z: np.ndarray
    sin_z: np.ndarray
    azimuth: np.ndarray

    @property
    def zenith(self) -> np.ndarray:
        return np.degrees(np.arctan2(self.sin_z, self.cos_z))


def sun(t: np.ndarray, lat: float, lon: float, utc_offset: float, day_of_year: int = 1) -> Sun:
    """Section 2's sun at simulation times ``t`` (section 1: the day wraps every 365 days)."""
    days = np.floor(t / DAY)
    clock = t - days * DAY
    n = np.mod(day_of_year - 1 + days, YEAR_DAYS) + 1
    delta = np.radians(23.45 * np.sin(np.radians(360.0 * (284.0 + n) / 365.0)))
    b = np.radians(360.0 * (n - 81.0) / 364.0)
    eot = 9.87 * np.sin(2.0 * b) - 7.53 * np.cos(b) - 1.5 * np.sin(b)
    t_s = clock / 3600.0 + (4.0 * (lon - 15.0 * utc_offset) + eot) / 60.0
    omega = np.radians(15.0 * (t_s - 12.0))
    phi = math.radians(lat)
    sin_a = np.clip(
        math.sin(phi) * np.sin(delta) + math.cos(phi) * np.cos(delta) * np.cos(omega), -1.0, 1.0
    )
    cos_a = np.sqrt(1.0 - sin_a * sin_a)
    denom = cos_a * math.cos(phi)
    with np.errstate(divide="ignore", invalid="ignore"):
        cos_gs = np.clip((sin_a * math.sin(phi) - np.sin(delta)) / denom, -1.0, 1.0)
    gamma = np.where(denom > 1e-12, np.sign(omega) * np.arccos(cos_gs), 0.0)
    return Sun(cos_z=sin_a, sin_z=cos_a, azimuth=180.0 + np.degrees(gamma))


def steele(i: np.ndarray, i_sat: float) -> np.ndarray:
    """Section 4's response, peak 1 at I_sat."""
    x = i / i_sat
    return x * np.exp(1.0 - x)


@dataclass
class Light:
    """What the array can use at each instant: the beam B = xi * DNI and the sky
    D_h = diffuse_factor * DHI (W/m2), both after the glass, and where there is a beam."""

    beam: np.ndarray
    sky: np.ndarray
    has_beam: np.ndarray


def light(s: Sky, p: dict, sn: Sun) -> Light:
    """Section 3's beam and diffuse light on the grid (the canyon factor xi applied to the
    beam alike for every mount)."""
    d_over_p = p["array.D"] / p["array.P"]
    sin_a, cos_a = sn.cos_z, sn.sin_z
    with np.errstate(divide="ignore", invalid="ignore"):
        xi = np.where(sin_a > 0.0, np.clip(1.0 - d_over_p * cos_a / sin_a, 0.0, 1.0), 0.0)
    beam = xi * np.maximum(s.dni, 0.0)
    g = p["array.glass_transmittance"]
    return Light(
        beam=g * beam, sky=g * p["sky.diffuse_factor"] * np.maximum(s.dhi, 0.0), has_beam=beam > 0.0
    )


def tracker_i_eff(li: Light, sn: Sun, beta: np.ndarray) -> np.ndarray:
    """I_eff on the tracker at tilt ``beta`` (deg): beam at incidence theta_z - beta, sky
    on a plane tilted by |beta| (section 3)."""
    br = np.radians(beta)
    cos_inc = sn.cos_z * np.cos(br) + sn.sin_z * np.sin(br)
    return li.beam * np.maximum(0.0, cos_inc) + li.sky * (1.0 + np.cos(br)) / 2.0


def best_tracker_tilt(li: Light, sn: Sun, i_sat: float, limits: tuple[float, float]) -> np.ndarray:
    """The feasible tilt with the highest f_bio (section 13's three clamped candidates)."""
    c = li.beam * sn.cos_z + li.sky / 2.0
    s = li.beam * sn.sin_z
    r_m = np.hypot(c, s)
    beta_opt = np.where(r_m > 0.0, np.degrees(np.arctan2(s, c)), sn.zenith)
    i_max = r_m + li.sky / 2.0
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.clip((i_sat - li.sky / 2.0) / r_m, -1.0, 1.0)
    delta = np.where((i_max > i_sat) & (r_m > 0.0), np.degrees(np.arccos(ratio)), 0.0)
    lo, hi = limits
    best_f, best_beta = None, None
    for cand in (beta_opt, beta_opt - delta, beta_opt + delta):
        b = np.clip(cand, lo, hi)
        f = steele(tracker_i_eff(li, sn, b), i_sat)
        if best_f is None:
            best_f, best_beta = f, b
        else:
            better = f > best_f
            best_f = np.where(better, f, best_f)
            best_beta = np.where(better, b, best_beta)
    return best_beta


def fixed_i_eff(li: Light, sn: Sun, tilt: float, azimuth: float) -> np.ndarray:
    """I_eff on a fixed plane (section 3's incidence)."""
    bt, ga = math.radians(tilt), math.radians(azimuth)
    cos_inc = sn.cos_z * math.cos(bt) + sn.sin_z * math.sin(bt) * np.cos(
        np.radians(sn.azimuth) - ga
    )
    return li.beam * np.maximum(0.0, cos_inc) + li.sky * (1.0 + math.cos(bt)) / 2.0


def equator_azimuth(latitude: float) -> float:
    """Facing the equator (section 9)."""
    return 180.0 if latitude >= 0 else 0.0


class Site:
    """One weather file and one plant parameter set on one evaluation grid: the sun and
    light computed once, then any number of mounts evaluated on them."""

    def __init__(
        self,
        weather: dict,
        overrides: dict | None = None,
        step: float = 60.0,
        days: tuple[int, int] = (0, YEAR_DAYS),
        limits: tuple[float, float] | None = None,
    ):
        self.p = plant_params(
            {**{f"site.{k}": v for k, v in weather["site"].items()}, **(overrides or {})}
        )
        self.sky = sky(weather, step, days)
        self.sun = sun(
            self.sky.t, self.p["site.latitude"], self.p["site.longitude"], self.p["site.utc_offset"]
        )
        self.light = light(self.sky, self.p, self.sun)
        self.limits = limits if limits is not None else linkage_limits(overrides)
        self.power = self.p["bio.P_max"] * self.p["array.area"] * self.p["bio.eta_ext"]
        self.run = len(self.sky.t) * self.sky.dt

    def _energy(self, i_eff: np.ndarray) -> float:
        return float(self.power * steele(i_eff, self.p["bio.I_sat"]).sum() * self.sky.dt)

    def ceiling(self) -> float:
        """E_bio*, J: the tracker at its best feasible tilt at every instant."""
        beta = best_tracker_tilt(self.light, self.sun, self.p["bio.I_sat"], self.limits)
        return self._energy(tracker_i_eff(self.light, self.sun, beta))

    def beam_time(self) -> float:
        """Time with a beam (xi * DNI > 0), s: when pointing can matter."""
        return float(self.light.has_beam.sum() * self.sky.dt)

    def net_ceiling(
        self,
        e_bio_star: float | None = None,
        p_standby: float | None = None,
        p_sleep: float | None = None,
    ) -> float:
        """E_bio* minus the least standby a tracker pays: P_standby while there is a beam,
        P_sleep for the rest (section 13)."""
        e = self.ceiling() if e_bio_star is None else e_bio_star
        ps = self.p["mech.P_standby"] if p_standby is None else p_standby
        pz = self.p["mech.P_sleep"] if p_sleep is None else p_sleep
        t_beam = self.beam_time()
        return e - ps * t_beam - pz * (self.run - t_beam)

    def fixed(self, tilt: float, azimuth: float | None = None) -> float:
        """E_bio of a fixed plane, J (facing the equator unless ``azimuth`` is given)."""
        az = equator_azimuth(self.p["site.latitude"]) if azimuth is None else azimuth
        return self._energy(fixed_i_eff(self.light, self.sun, tilt, az))

    def best_fixed(
        self, lo: float = 0.0, hi: float = 90.0, tol: float = TILT_TOL
    ) -> tuple[float, float]:
        """(A*'s tilt in deg, its E_bio in J): golden section on [lo, hi] to ``tol``."""
        a, b = lo, hi
        c, d = b - _GOLD * (b - a), a + _GOLD * (b - a)
        fc, fd = self.fixed(c), self.fixed(d)
        while b - a > tol:
            if fc >= fd:
                b, d, fd = d, c, fc
                c = b - _GOLD * (b - a)
                fc = self.fixed(c)
            else:
                a, c, fc = c, d, fd
                d = a + _GOLD * (b - a)
                fd = self.fixed(d)
        tilt = 0.5 * (a + b)
        # The ends are candidates too: the optimum may sit on one (horizontal).
        best = max((self.fixed(x), x) for x in (lo, tilt, hi))
        return best[1], best[0]
