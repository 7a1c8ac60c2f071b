"""The reference model's closed-form pieces (MODEL.md sections 1-7): sun position,
irradiance, canyon, Steele biology, Stribeck friction, linkage, sensor noise.  Plain
scalar :mod:`math`, as the model's loop calls them per substep (see ``model``)."""

from __future__ import annotations

import math

import numpy as np

DEG = math.pi / 180.0
RAD = 180.0 / math.pi
#: Relative tolerance for "this time lies on the sampling/substep grid": the FMI master
#: computes communication points as floating-point sums, so exact equality is fragile.
GRID_EPS = 1e-9
#: Days in the model's year (section 1): multi-year runs repeat it.
YEAR_DAYS = 365


def sgn(x: float) -> float:
    """Sign with sgn(0) = 0 (MODEL.md section 6)."""
    return (x > 0.0) - (x < 0.0)


# --------------------------------------------------------------------------- sun (section 1, 2)


def day_and_clock(t: float, day_of_year: int) -> tuple[int, float]:
    """Day of year and clock seconds for simulation time t (section 1): the day number
    wraps every 365 days, n = ((day_of_year - 1 + floor(t/86400)) mod 365) + 1."""
    days = math.floor(t / 86400.0)
    return (day_of_year - 1 + days) % YEAR_DAYS + 1, t - 86400.0 * days


def declination(n: float) -> float:
    """Cooper's declination in degrees for day of year n."""
    return 23.45 * math.sin(DEG * 360.0 * (284.0 + n) / 365.0)


def equation_of_time(n: float) -> float:
    """Equation of time in minutes."""
    b = DEG * 360.0 * (n - 81.0) / 364.0
    return 9.87 * math.sin(2.0 * b) - 7.53 * math.cos(b) - 1.5 * math.sin(b)


def sun_position(
    t: float, lat: float, lon: float, utc_offset: float, day_of_year: int
) -> tuple[float, float, float]:
    """(zenith, azimuth, altitude) in degrees at simulation time t.

    Azimuth clockwise from north, as pvlib.
    """
    n, clock = day_and_clock(t, day_of_year)
    delta = declination(n) * DEG
    t_solar = clock / 3600.0 + (4.0 * (lon - 15.0 * utc_offset) + equation_of_time(n)) / 60.0
    omega = 15.0 * (t_solar - 12.0) * DEG
    phi = lat * DEG
    sin_alt = math.sin(phi) * math.sin(delta) + math.cos(phi) * math.cos(delta) * math.cos(omega)
    sin_alt = min(1.0, max(-1.0, sin_alt))
    alt = math.asin(sin_alt)
    denom = math.cos(alt) * math.cos(phi)
    if denom > 1e-12:
        cos_gs = (sin_alt * math.sin(phi) - math.sin(delta)) / denom
        gamma_s = sgn(omega) * math.acos(min(1.0, max(-1.0, cos_gs)))
    else:  # sun in the zenith (or at a pole): azimuth undefined, take south
        gamma_s = 0.0
    return 90.0 - alt * RAD, 180.0 + gamma_s * RAD, alt * RAD


def sun_position_array(
    t: np.ndarray, lat: float, lon: float, utc_offset: float, day_of_year: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vectorised :func:`sun_position` for plotting and tests."""
    out = np.array([sun_position(float(ti), lat, lon, utc_offset, day_of_year) for ti in t])
    return out[:, 0], out[:, 1], out[:, 2]


# --------------------------------------------------------------------------- irradiance (section 3)


def meinel(zenith: float) -> float:
    """Meinel clear-sky transmittance with Kasten-Young air mass; 0 below the horizon."""
    if zenith >= 90.0:
        return 0.0
    am = 1.0 / (math.cos(zenith * DEG) + 0.50572 * (96.07995 - zenith) ** -1.6364)
    return 0.7 ** (am**0.678)


def noon_transmittance(lat: float, n: float) -> float:
    """Meinel transmittance at the day's solar noon (zenith |phi - delta|); 0 in polar night."""
    theta_noon = abs(lat - declination(n))
    return meinel(theta_noon) if theta_noon < 90.0 else 0.0


def canyon_factor(altitude: float, d: float, p: float) -> float:
    """Canyon-effect factor xi (eq. 4)."""
    if altitude <= 0.0:
        return 0.0
    return max(0.0, 1.0 - (d / p) / math.tan(altitude * DEG))


def steele(i: float, i_sat: float) -> float:
    """Steele photoresponse, peak 1 at I = I_sat."""
    x = i / i_sat
    return x * math.exp(1.0 - x)


def stribeck_g(x: float) -> float:
    """Stribeck shape on a slip branch (section 6): exp(-x) for x >= 0, 2 - exp(x) below."""
    return math.exp(-x) if x >= 0.0 else 2.0 - math.exp(x)


# --------------------------------------------------------------------------- linkage (section 5)


def linkage_tilt(s: float, length: float, e: float, beta_offset: float) -> float:
    """Tilt beta (deg) for actuator displacement s (mm)."""
    return beta_offset + 2.0 * math.asin((s - e) / (2.0 * length)) * RAD


def linkage_displacement(beta: float, length: float, e: float, beta_offset: float) -> float:
    """Inverse of :func:`linkage_tilt`: actuator displacement s (mm) for tilt beta."""
    return e + 2.0 * length * math.sin((beta - beta_offset) * DEG / 2.0)


def linkage_limits(p: dict) -> tuple[float, float]:
    """(beta_min, beta_max): tilt at -stroke/+stroke, clamped to +-beta_hw."""
    length, stroke, e, off, hw = (
        p["linkage.L"],
        p["linkage.stroke"],
        p["linkage.e"],
        p["linkage.beta_offset"],
        p["linkage.beta_hw"],
    )
    lo = linkage_tilt(-stroke, length, e, off)
    hi = linkage_tilt(+stroke, length, e, off)
    return max(lo, -hw), min(hi, hw)


# --------------------------------------------------------------------------- noise (section 7)


def noise_value(p: dict, t: float) -> float:
    """Sensor noise added to I_av at time t: N(0, sigma) drawn per hold period.

    The draw for hold period j is a pure function of (seed, j), so the sequence does not
    depend on how the master slices time.  (It is not bit-identical to the Rust plant's
    hash-based generator; only its statistics matter for the reference.)
    """
    sigma = p["sensor.noise_sigma"]
    start, stop = p["sensor.noise_start"], p["sensor.noise_stop"]
    if sigma <= 0.0 or not (start <= t < stop):
        return 0.0
    j = math.floor((t - start) / p["sensor.noise_period"] + GRID_EPS)
    rng = np.random.default_rng([int(p["sensor.noise_seed"]), int(j)])
    return sigma * float(rng.standard_normal())
