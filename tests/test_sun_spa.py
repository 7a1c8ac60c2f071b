"""Sun position of MODEL.md section 2 against NREL SPA (pvlib), design day, every 10 min.

Why the geometric `zenith` and not `apparent_zenith`: the model has no atmospheric
refraction (its zenith is the geometric angle from declination, equation of time and
hour angle), and pvlib's `zenith` is SPA's topocentric zenith without the refraction
correction.  `apparent_zenith` adds up to ~0.15 deg at 18:00 (sun ~10 deg high), a
term the model deliberately omits, so comparing against it would test refraction,
not the implementation.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pvlib
import pytest

from experiments.engine.master import Options, plant_only
from experiments.reference import model as reference

LAT, LON, UTC, DOY = 23.5, 120.0, 8.0, 172
START, STOP, EVERY = 28800.0, 64800.0, 600.0
MAX_ERROR_DEG = 0.1


@pytest.fixture(scope="module")
def spa():
    """SPA zenith and azimuth, 21 June (day 172 of a non-leap year) 08:00-18:00 UTC+8."""
    times = pd.date_range("2026-06-21 08:00", "2026-06-21 18:00", freq="10min", tz="Etc/GMT-8")
    pos = pvlib.solarposition.get_solarposition(times, LAT, LON, method="nrel_numpy")
    t = START + EVERY * np.arange(len(times))
    assert t[-1] == STOP
    return t, pos["zenith"].to_numpy(), pos["azimuth"].to_numpy()


def angular_error(z1, a1, z2, a2) -> np.ndarray:
    """Great-circle angle (deg) between two sun directions given as zenith/azimuth.

    Uses the chord length (well conditioned for small angles, unlike acos of a dot
    product).  Near noon the azimuth is ill-conditioned (sun close to the zenith), so
    comparing azimuths alone would be meaningless; the angle between directions is not.
    """

    def vec(z, a):
        z, a = np.radians(z), np.radians(a)
        return np.stack([np.sin(z) * np.sin(a), np.sin(z) * np.cos(a), np.cos(z)])

    chord = np.linalg.norm(vec(z1, a1) - vec(z2, a2), axis=0)
    return np.degrees(2 * np.arcsin(chord / 2))


def test_angular_error_helper():
    assert (
        angular_error(np.array([10.0]), np.array([90.0]), np.array([10.0]), np.array([90.0]))[0]
        == 0
    )
    assert angular_error(np.array([0.0]), np.array([0.0]), np.array([1.0]), np.array([123.0]))[
        0
    ] == pytest.approx(1.0, rel=1e-9)


def test_reference_sun_against_spa(spa):
    t, z_spa, a_spa = spa
    z, a, _ = reference.sun_position_array(t, LAT, LON, UTC, DOY)
    err = angular_error(z, a, z_spa, a_spa)
    assert err.max() < MAX_ERROR_DEG, (
        f"max angular error {err.max():.3f} deg at t = {t[err.argmax()]}"
    )


def test_plant_fmu_sun_against_spa(fmu_files, spa):
    t, z_spa, a_spa = spa
    res = plant_only(fmu_files, {}, Options(START, STOP, comm_step=EVERY, record=True))
    np.testing.assert_allclose(res.traj["time"], t)
    z, a = res.traj["sun_zenith"], res.traj["sun_azimuth"]
    err = angular_error(z, a, z_spa, a_spa)
    assert err.max() < MAX_ERROR_DEG, (
        f"max angular error {err.max():.3f} deg at t = {t[err.argmax()]}"
    )
    # Altitude is the complement of zenith.
    np.testing.assert_allclose(res.traj["sun_altitude"], 90.0 - z, atol=1e-9)
