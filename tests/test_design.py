"""MODEL.md v3: strategy 3 (section 8.2) and the deadband (8.3) in the coupled FMUs, sleep
when idle (section 7) through the FMI state functions, the ceiling and the best fixed
tilt (section 13) against brute force and the FMU runs, and ``make design``'s summary."""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from experiments.__main__ import main
from experiments.common import WEATHER_FMU
from experiments.engine.master import FmuFiles, Options, run
from experiments.studies import ceiling, design, year

ROOT = Path(__file__).resolve().parent.parent
SUMMER = 171 * 86400.0  # 21 June 00:00 in a weather file's time (t = 0 is 1 January)


@pytest.fixture(scope="module")
def weather():
    return year.read_weather(WEATHER_FMU, year.default_weather())


@pytest.fixture(scope="module")
def paths() -> dict[str, Path]:
    cargo = (
        os.environ.get("CARGO") or shutil.which("cargo") or str(Path.home() / ".cargo/bin/cargo")
    )
    subprocess.run(
        [cargo, "build", "--release", "--quiet", "-p", "cosim", "--bin", "year"],
        cwd=ROOT,
        check=True,
    )
    return year.default_paths()


# --------------------------------------------------------------------------- strategy 3


def test_strategy_three_without_diffuse_light_is_dual_mode(fmu_files):
    """Section 8.2: with I_dif = 0 strategy 3 gives strategy 1's design day."""
    dual = run(fmu_files, "dual", None, Options())
    three = run(fmu_files, "diffopt", None, Options())
    assert dual.switches == three.switches == 2
    assert three.E_net == pytest.approx(dual.E_net, rel=1e-9, abs=0)
    assert three.mode2_time == dual.mode2_time
    assert np.array_equal(three.traj["beta_ref"], dual.traj["beta_ref"])


def _csv_weather(path: Path, dni: float, dhi: float) -> dict:
    """A plain CSV weather file (section 11, format 3) with constant DNI and DHI around the
    design day, and the weather overrides that place it at the paper's site."""
    rows = ["time,dni,dhi,ghi,t_amb,wind_speed"]
    for t in np.arange(SUMMER - 3600.0, SUMMER + 86400.0 + 3600.0, 600.0):
        rows.append(f"{t:.0f},{dni},{dhi},{dni + dhi},25,1")
    path.write_text("\n".join(rows) + "\n")
    return {
        "file": str(path),
        "format": 3,
        "csv.latitude": 23.5,
        "csv.longitude": 120.0,
        "csv.utc_offset": 8.0,
    }


@pytest.fixture(scope="module")
def weather_files(plant_fmu, controller_fmu, tmp_path_factory):
    files = FmuFiles(
        plant_fmu, controller_fmu, weather=WEATHER_FMU, root=tmp_path_factory.mktemp("fmus_w")
    )
    yield files
    files.cleanup()


def _day(files, config, over, tmp_path, dni, dhi, extra=None):
    w = _csv_weather(tmp_path / f"w_{dni}_{dhi}.csv", dni, dhi)
    return run(
        files,
        config,
        {"weather": w, **(extra or {})},
        Options(start=SUMMER + 28800.0, stop=SUMMER + 64800.0),
    )


def test_strategy_three_holds_i_sat_under_constant_diffuse_light(weather_files, tmp_path):
    """Mode II with constant diffuse light: strategy 3 holds I_eff at I_sat (steady state
    within 0.5 W/m2), strategy 1 (which defocuses by the beam alone) does not."""
    held = {}
    for config in ("diffopt", "dual"):
        r = _day(weather_files, config, None, tmp_path, 900.0, 200.0)
        tr = r.traj
        t = tr["time"] - SUMMER
        # Mode II from the morning switch, steady from an hour later to an hour before noon
        # (the tilt then moves slowly; the noon hours sit on the linkage clamp).
        mode2 = tr["mode"] == 2
        window = mode2 & (t > t[mode2][0] + 3600.0) & (t < 11.0 * 3600.0)
        assert window.sum() > 3600, config
        held[config] = (
            float(np.mean(tr["I_eff"][window])),
            float(np.max(np.abs(tr["I_eff"][window] - 450.0))),
        )
    mean3, _ = held["diffopt"]
    mean1, _ = held["dual"]
    assert abs(mean3 - 450.0) < 0.5, held
    assert abs(mean1 - 450.0) > 0.5, held


def test_strategy_three_stows_flat_under_pure_diffuse_light(weather_files, tmp_path):
    r = _day(weather_files, "diffopt", None, tmp_path, 0.0, 150.0)
    beta = r.traj["beta"]
    assert np.all(np.abs(beta[600:]) < 0.5), float(np.max(np.abs(beta[600:])))
    b = _day(weather_files, "dual", None, tmp_path, 0.0, 150.0)
    # Strategy 1 points at the sun, which under overcast sees less of the sky.
    assert np.mean(np.abs(b.traj["beta"][600:])) > 10.0
    assert r.E_bio > b.E_bio


def test_deadband_moves_the_tracker_in_steps(fmu_files):
    """Section 8.3: a 2 deg deadband cuts t_moving on the summer design day; between moves
    the axis is at rest."""
    base = run(fmu_files, "dual", None, Options())
    stepped = run(fmu_files, "dual", {"controller": {"deadband": 2.0}}, Options())
    assert stepped.t_moving < 0.5 * base.t_moving, (stepped.t_moving, base.t_moving)
    omega = stepped.traj["omega"]
    moving = omega != 0.0
    # Count moves (runs of nonzero rate) and the rest between them.
    edges = np.flatnonzero(np.diff(moving.astype(int)) == 1)
    assert 10 < len(edges) < 1000, len(edges)
    rest = np.diff(np.flatnonzero(np.diff(moving.astype(int)) != 0))[1::2]
    assert np.median(rest) > 60, np.median(rest)
    assert stepped.switches == base.switches == 2


# --------------------------------------------------------------------------- sleep


def test_sleep_state_round_trip_through_fmi(fmu_files):
    """Section 7 mode 3: a state taken mid-sleep, serialized and restored, continues
    identically; E_standby is P_standby t_awake + P_sleep (run - t_awake)."""
    from experiments.engine.master import instance

    pf = fmu_files.plant
    vr = [pf.vr(n) for n in ("E_standby", "t_awake", "P_standby", "E_net")]
    values = {"mech.standby_mode": 3, "mech.sleep_delay": 120.0}
    with instance(pf, "sleep", values, Options(start=36000.0, stop=40000.0)) as p:
        t = 36000.0
        for _ in range(300):  # idle: awake 120 s, then asleep
            p.doStep(t, 1.0)
            t += 1.0
        blob = p.serializeFMUstate(p.getFMUstate())
        for _ in range(600):
            p.doStep(t, 1.0)
            t += 1.0
        after = p.getReal(vr)
    e_standby, t_awake, p_now, _ = after
    assert t_awake == pytest.approx(120.0, abs=1e-9)
    assert p_now == 0.35
    assert e_standby == pytest.approx(3.5 * t_awake + 0.35 * (900.0 - t_awake), rel=1e-12)
    with instance(pf, "restored", values, Options(start=36000.0, stop=40000.0)) as q:
        q.setFMUstate(q.deSerializeFMUstate(blob))
        t = 36300.0
        for _ in range(600):
            q.doStep(t, 1.0)
            t += 1.0
        assert q.getReal(vr) == after


# --------------------------------------------------------------------------- the ceiling


def test_best_tracker_tilt_is_the_brute_force_optimum():
    rng = np.random.default_rng(13)
    n = 400
    zen = rng.uniform(0.0, 89.0, n)
    sn = ceiling.Sun(
        cos_z=np.cos(np.radians(zen)), sin_z=np.sin(np.radians(zen)), azimuth=np.full(n, 180.0)
    )
    li = ceiling.Light(
        beam=rng.uniform(0.0, 1000.0, n), sky=rng.uniform(0.0, 400.0, n), has_beam=np.ones(n, bool)
    )
    for limits in ((-55.6, 55.6), (-20.0, 20.0), (0.0, 10.0)):
        beta = ceiling.best_tracker_tilt(li, sn, 450.0, limits)
        f = ceiling.steele(ceiling.tracker_i_eff(li, sn, beta), 450.0)
        grid = np.linspace(*limits, 4001)
        brute = np.max(
            [ceiling.steele(ceiling.tracker_i_eff(li, sn, np.full(n, b)), 450.0) for b in grid],
            axis=0,
        )
        assert np.all(f >= brute - 1e-9), limits
        assert np.all((beta >= limits[0]) & (beta <= limits[1]))


def test_interpolation_is_the_weather_fmus(weather, tmp_path):
    """The ceiling's weather between hour midpoints is what BpvWeather outputs there."""
    from fmpy import simulate_fmu

    r = simulate_fmu(
        str(WEATHER_FMU),
        start_time=SUMMER,
        stop_time=SUMMER + 7200.0,
        output_interval=60.0,
        start_values={"file": str(year.default_weather())},
        output=["dni", "dhi"],
    )
    ours = ceiling.periodic_interp(r["time"], weather["dni"])
    assert np.allclose(ours, r["dni"], rtol=1e-12, atol=1e-9)
    ours = ceiling.periodic_interp(r["time"], weather["dhi"])
    assert np.allclose(ours, r["dhi"], rtol=1e-12, atol=1e-9)


def test_sun_is_the_reference_models(weather):
    from experiments.reference import model as reference

    t = np.array(
        [1800.0, 36000.0, SUMMER + 43200.0, 200 * 86400.0 + 30000.0, 364 * 86400.0 + 50000.0]
    )
    lat, lon, utc = 36.1, -79.95, -5.0
    sn = ceiling.sun(t, lat, lon, utc)
    for i, ti in enumerate(t):
        z, az, _ = reference.sun_position(float(ti), lat, lon, utc, 1)
        assert sn.zenith[i] == pytest.approx(z, abs=1e-9)
        assert sn.azimuth[i] == pytest.approx(az, abs=1e-9)


def test_sixty_second_ceiling_is_within_five_hundredths_of_a_percent_of_ten_seconds(weather):
    limits = ceiling.linkage_limits()
    coarse = ceiling.Site(weather, step=60.0, limits=limits).ceiling()
    fine = ceiling.Site(weather, step=10.0, limits=limits).ceiling()
    assert abs(coarse / fine - 1.0) < 5e-4, (coarse, fine)


def test_ceiling_bounds_every_strategy_and_a_star_matches_the_fmu_on_a_week(weather, paths):
    """On a summer week (days 180-186) at the paper's spacing: no strategy's E_bio beats
    the ceiling, and the FMU's fixed mount at A*'s tilt gives the quasi-static E_bio
    within 0.3 %."""
    days = (180, 187)
    site = ceiling.Site(weather, days=days)
    e_star = site.ceiling()
    tilt, e_astar = site.best_fixed()
    base = {"days": 7, "start_day": 180}
    for config, extra, mode in design.TRACKERS.values():
        r = year.year_task({**base, "config": config, "standby_mode": mode, "set": extra}, paths)
        e_bio = sum(r["daily"]["E_bio"])
        assert e_bio <= e_star, (config, extra, e_bio, e_star)
    r = year.year_task({**base, "config": "A", "set": [f"plant.mount.fixed_tilt={tilt!r}"]}, paths)
    e_fmu = sum(r["daily"]["E_bio"])
    assert abs(e_fmu / e_astar - 1.0) < 3e-3, (e_fmu, e_astar, tilt)
    # A* is the optimum: either neighbour a degree away gives no more.
    assert e_astar >= max(site.fixed(max(tilt - 1.0, 0.0)), site.fixed(min(tilt + 1.0, 90.0)))


# --------------------------------------------------------------------------- make design


def _walk(x, path=""):
    if isinstance(x, dict):
        for k, v in x.items():
            yield from _walk(v, f"{path}.{k}")
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from _walk(v, f"{path}[{i}]")
    else:
        yield path, x


def test_committed_design_summary_has_every_figure_finite():
    s = json.loads((ROOT / "results" / "design" / "summary.json").read_text())
    bad = [p for p, v in _walk(s) if v is None or (isinstance(v, float) and not math.isfinite(v))]
    assert not bad, bad
    assert {c["weather_file"] for c in s["cases"]} == {"723170TYA.CSV", "703165TY.csv"}
    assert sorted({round(c["spacing"], 3) for c in s["cases"]}) == [0.3, 0.5, 0.725]
    for c in s["cases"]:
        assert set(c["quasi_static_MJ"]) >= {
            "ceiling_J",
            "net_ceiling_J",
            "astar_J",
            "horizontal_J",
            "latitude_J",
        }
        assert set(c["strategies"]) == {"Astar", *design.TRACKERS}
        assert not c["exceeding_the_ceiling"]
        assert abs(c["astar_fmu_vs_quasi_static_pct"]) < 0.3
        for name in design.TRACKERS:
            x = c["strategies"][name]
            for key in (
                "E_bio_MJ",
                "E_drive_MJ",
                "E_net_MJ",
                "E_standby_MJ",
                "H_over_kJ_m2",
                "t_moving_h",
                "switches",
                "pct_of_ceiling",
                "gain_over_Astar_pct",
                "breakeven_P_standby_W",
                "E_net_per_m2_culture_MJ",
                "E_net_per_m2_land_MJ",
            ):
                assert key in x, (name, key)
            assert x["pct_of_ceiling"] <= 100.0
            assert {"sun_up", "whole_run"} <= set(x["breakeven_P_standby_W"])
        assert "sleep_when_idle" in c["strategies"]["diffopt_db_sleep"]["breakeven_P_standby_W"]
    chk = s["breakeven_check"]
    assert "note" in chk or chk["rel_diff"] < 1e-9


def test_design_study_on_three_days(paths, tmp_path):
    out = tmp_path / "design"
    weather = str(year.default_weather())
    args = ["design", "--days", "3", "--spacing", repr(design.PAPER_SPACING), "--out", str(out)]
    assert main([*args, "--weather", weather]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert (out / "REPORT.md").is_file() and (out / "tracking_gain_vs_spacing.png").is_file()
    c = s["cases"][0]
    assert c["strategies"]["Astar"]["E_bio_MJ"] <= c["quasi_static_MJ"]["ceiling_J"] * 1.0005
    text = (out / "REPORT.md").read_text()
    assert "canyon" in text and "A*" in text
    # The summary and report made again from the runs' record, nothing run, are the same.
    before = {f: (out / f).read_text() for f in ("summary.json", "REPORT.md")}
    assert main(["design", "--report-only", "--out", str(out)]) == 0
    assert {f: (out / f).read_text() for f in before} == before
    with pytest.raises(ValueError, match="array.P"):
        main(["design", "--days", "1", "--set", "plant.array.P=75", "--out", str(out)])
    with pytest.raises(ValueError, match="D/P"):
        main(["design", "--days", "1", "--spacing", "1.2", "--out", str(out)])
