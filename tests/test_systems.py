"""The coupled systems through the FMPy master (experiments/engine/master.py): plant + controller
with BpvWeather (MODEL.md section 11) and BpvThermal (section 12).

- a thermal FMU whose f_T is held at exactly 1 leaves the plant bit for bit as without it;
- the order of the steps: weather at t reaches the plant's inputs held over [t, t+dt)
  and the thermal FMU's inputs at t, f_T at t is the plant's bio_scale over [t, t+dt),
  the thermal FMU steps from the plant's I_eff at t, and the design day's constant ambient
  (30 °C, 2 m/s) is used
  without a weather FMU;
- the weather file's site is copied into the plant, Baseline A faces the equator at
  tilt |latitude|, and the thermal totals come back in the Result.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pvlib
import pytest

from experiments.common import THERMAL_FMU, WEATHER_FMU
from experiments.engine import interface
from experiments.engine.master import (
    DESIGN_DAY_AMBIENT,
    FmuFiles,
    Options,
    baseline_a_mount,
    run,
    weather_site,
)

TMY3 = Path(pvlib.__file__).parent / "data" / "723170TYA.CSV"
#: 21 June 08:00-18:00 local standard time in the weather FMU's year (t = 0: 1 January).
JUNE21 = 171 * 86400.0
DAY = Options(start=JUNE21 + 28800.0, stop=JUNE21 + 64800.0)
#: A culture that exchanges no heat it could notice: the increments of T round away
#: against T = T_opt, so f_T is exactly f_T(T_opt) = 1 at every step. (The geometry at
#: its physical floors; no sky exchange, and convection to the design day's 30 degC air
#: vanishes at T = 30 degC.)
F_T_ONE = {
    "T_start": 30.0,
    "T_opt": 30.0,
    "start_at_ambient": False,
    "C": 1e12,
    "area": 0.01,
    "D": 1.0,
    "L_tube": 0.01,
    "absorptance": 1e-12,
    "F_sky": 0.0,
}


def _require(path: Path) -> Path:
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `cargo run --release -p build-fmu`", pytrace=False)
    return path


@pytest.fixture(scope="module")
def files(plant_fmu, controller_fmu, tmp_path_factory):
    f = FmuFiles(
        plant_fmu,
        controller_fmu,
        root=tmp_path_factory.mktemp("sys"),
        weather=_require(WEATHER_FMU),
        thermal=_require(THERMAL_FMU),
    )
    yield f
    f.cleanup()


@pytest.fixture(scope="module")
def thermal_only(plant_fmu, controller_fmu, tmp_path_factory):
    f = FmuFiles(
        plant_fmu,
        controller_fmu,
        root=tmp_path_factory.mktemp("thermal"),
        thermal=_require(THERMAL_FMU),
    )
    yield f
    f.cleanup()


@pytest.fixture(scope="module")
def thermal_day(thermal_only):
    """The design day (the plant's DefaultExperiment) with the thermal FMU at defaults."""
    return {c: run(thermal_only, c) for c in ("A", "dual")}


@pytest.mark.parametrize("config", ["A", "B", "dual"])
def test_thermal_with_f_T_one_leaves_the_plant_bit_for_bit(fmu_day, thermal_only, config):
    res = run(thermal_only, config, {"thermal": F_T_ONE})
    assert np.all(res.traj["thermal.f_T"] == 1.0) and np.all(res.traj["thermal.T"] == 30.0)
    base = fmu_day[config]
    for k in (
        "E_bio",
        "E_drive",
        "E_standby",
        "E_net",
        "t_over",
        "t_moving",
        "t_over_band",
        "H_over",
        "switches",
        "mode2_time",
    ):
        assert getattr(res, k) == getattr(base, k), k
    for k, v in base.traj.items():
        assert np.array_equal(res.traj[k], v), k
    assert res.f_T_mean == 1.0 and res.E_cool == 0.0 and res.E_system == res.E_net


def test_f_T_at_t_is_the_plants_bio_scale_over_the_step(fmu_day, thermal_day):
    """bio_scale does not act on the tilt, so the plant's P_bio with the thermal FMU is
    P_bio without it times f_T at the start of the step that ends there."""
    for c in ("A", "dual"):
        tr, base = thermal_day[c].traj, fmu_day[c].traj
        assert np.array_equal(tr["beta"], base["beta"]), c
        f_t = tr["thermal.f_T"]
        assert f_t.min() < 0.99, "the default culture leaves T_opt on the design day"
        np.testing.assert_allclose(
            tr["P_bio"][1:], f_t[:-1] * base["P_bio"][1:], rtol=1e-12, atol=1e-12
        )


def test_thermal_steps_from_I_eff_at_t_and_the_design_day_ambient(thermal_day):
    p = {
        k: interface.default("thermal", k) for k in ("absorptance", "area", "tubes", "D", "L_tube")
    }
    a_s = p["tubes"] * math.pi * p["D"] / 1000.0 * p["L_tube"]
    t_amb, wind = DESIGN_DAY_AMBIENT["t_amb"], DESIGN_DAY_AMBIENT["wind_speed"]
    assert (t_amb, wind) == (30.0, 2.0)
    tr = thermal_day["dual"].traj
    # The thermal FMU's inputs at t (recorded with its outputs at t) are the plant's I_eff at t.
    np.testing.assert_allclose(
        tr["thermal.Q_sun"], p["absorptance"] * p["area"] * tr["I_eff"], rtol=1e-12, atol=1e-9
    )
    np.testing.assert_allclose(
        tr["thermal.Q_conv"],
        (5.7 + 3.8 * wind) * a_s * (tr["thermal.T"] - t_amb),
        rtol=1e-9,
        atol=1e-9,
    )
    # start_at_ambient (default): the culture starts at the 30 °C ambient.
    assert tr["thermal.T"][0] == t_amb


def test_thermal_totals_in_the_result(thermal_day):
    for r in thermal_day.values():
        tr = r.traj
        assert r.thermal
        assert r.T_peak == pytest.approx(tr["thermal.T"].max(), abs=1e-9)
        assert r.T_peak == tr["thermal.T_peak"][-1]
        assert r.E_cool == tr["thermal.E_cool"][-1] == 0.0  # cooling off by default
        assert r.t_above_T_max == tr["thermal.t_above_T_max"][-1]
        assert r.f_T_mean == pytest.approx(tr["thermal.f_T"][:-1].mean(), rel=1e-12)
        s = r.summary()
        assert s["T_peak_C"] == r.T_peak and s["E_system_kJ"] == r.E_net / 1e3


def test_cooling_costs_electricity(thermal_only):
    opt = Options(start=39600.0, stop=46800.0)
    hot = {"thermal": {"cool.enabled": "true", "cool.T_set": "30.5"}}
    r = run(thermal_only, "A", hot, opt)
    assert r.E_cool > 0 and r.T_peak < run(thermal_only, "A", None, opt).T_peak
    assert r.E_system == r.E_net - r.E_cool
    assert r.traj["thermal.P_cool"].max() > 0


def test_weather_reaches_the_plant_and_the_thermal_fmu(files):
    res = run(files, "dual", {"weather": {"file": str(TMY3)}}, DAY)
    tr = res.traj
    # dni_in and dhi_in held over [t, t+dt) are the weather's at t; the plant's outputs
    # at t + dt are computed with them (no direct feedthrough).
    assert np.array_equal(tr["dni"][1:], tr["weather.dni"][:-1])
    assert tr["weather.dni"].max() > 500 and tr["weather.dhi"].max() > 50
    # The controller's I_dif is the plant's I_dif_av: with diffuse light the sensor sees it.
    assert tr["I_dif_av"].max() > 10
    assert np.all(tr["I_av"] >= tr["I_dif_av"] - 1e-12)
    # The thermal FMU sees the weather's wind and ambient: Q_conv from h_c(wind) (T - t_amb).
    p = {k: interface.default("thermal", k) for k in ("tubes", "D", "L_tube")}
    a_s = p["tubes"] * math.pi * p["D"] / 1000.0 * p["L_tube"]
    q = (5.7 + 3.8 * tr["weather.wind_speed"]) * a_s * (tr["thermal.T"] - tr["weather.t_amb"])
    assert np.abs(q).max() > 100
    np.testing.assert_allclose(tr["thermal.Q_conv"], q, rtol=1e-9, atol=1e-9)
    assert res.thermal


def test_weather_site_is_copied_into_the_plant(files):
    meta = pvlib.iotools.read_tmy3(str(TMY3), map_variables=True)[1]
    weather = files.weather.instantiate("site")
    try:
        weather.setupExperiment(startTime=0.0)
        weather.enterInitializationMode()
        weather.setString([files.weather.vr("file")], [str(TMY3)])
        weather.exitInitializationMode()
        dual = weather_site(files, weather, "dual")
        a = weather_site(files, weather, "A")
    finally:
        weather.terminate()
        weather.freeInstance()
    assert dual["site.latitude"] == pytest.approx(meta["latitude"], abs=1e-9)
    assert dual["site.longitude"] == pytest.approx(meta["longitude"], abs=1e-9)
    assert dual["site.utc_offset"] == pytest.approx(meta["TZ"], abs=1e-9)
    assert dual["site.day_of_year"] == 1
    assert dual["sky.source"] == interface.choice("plant", "sky.source", "input")
    assert "mount.fixed_tilt" not in dual
    assert a["mount.fixed_tilt"] == pytest.approx(abs(meta["latitude"]))
    assert a["mount.fixed_azimuth"] == 180.0


def test_baseline_a_faces_the_equator():
    assert baseline_a_mount(23.5) == {"mount.fixed_tilt": 23.5, "mount.fixed_azimuth": 180.0}
    assert baseline_a_mount(-33.9) == {"mount.fixed_tilt": 33.9, "mount.fixed_azimuth": 0.0}
    # The plant's defaults are Baseline A at its default site.
    assert baseline_a_mount(interface.default("plant", "site.latitude")) == {
        "mount.fixed_tilt": interface.default("plant", "mount.fixed_tilt"),
        "mount.fixed_azimuth": interface.default("plant", "mount.fixed_azimuth"),
    }


def test_overrides_for_a_missing_fmu_are_refused(fmu_files):
    with pytest.raises(ValueError, match="thermal overrides"):
        run(fmu_files, "A", {"thermal": {"C": 2e6}}, Options(start=43200, stop=43210))
    with pytest.raises(ValueError, match="weather overrides"):
        run(fmu_files, "A", {"weather": {"file": "x.epw"}}, Options(start=43200, stop=43210))


def test_ambient_from_overrides_only_without_weather(files, thermal_only):
    opt = Options(start=43200, stop=43260)
    r = run(thermal_only, "A", {"thermal": {"t_amb": 20, "wind_speed": 0}}, opt)
    assert r.traj["thermal.T"][0] == 20.0
    with pytest.raises(ValueError, match="come from the weather FMU"):
        run(files, "A", {"weather": {"file": str(TMY3)}, "thermal": {"t_amb": 20}}, opt)
