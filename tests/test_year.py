"""The year-round study: `python -m experiments year` on 7 days, the site check, the Rust
year master against the FMPy reference master on sample days, its exact night steps and
the standby-mode derivation the report relies on."""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from experiments.engine.executor import execute
from experiments.engine.master import FmuFiles, Options, run
from experiments.studies import year

ROOT = Path(__file__).resolve().parent.parent
WEATHER = year.default_weather()


@pytest.fixture(scope="module")
def master() -> Path:
    """Build (or reuse) the Rust year master, release: a year in debug would take long."""
    cargo = (
        os.environ.get("CARGO") or shutil.which("cargo") or str(Path.home() / ".cargo/bin/cargo")
    )
    subprocess.run(
        [cargo, "build", "--release", "--quiet", "-p", "cosim", "--bin", "year"],
        cwd=ROOT,
        check=True,
    )
    exe = year.year_master()  # where cargo puts it, CARGO_TARGET_DIR too
    assert exe.is_file()
    return exe


@pytest.fixture(scope="module")
def paths(master) -> dict[str, Path]:
    for p in (year.WEATHER_FMU, year.PLANT_FMU, year.CONTROLLER_FMU):
        if not p.is_file():
            pytest.fail(f"{p} missing: run `cargo run --release -p build-fmu` first")
    return {**year.default_paths(WEATHER), "year_master": master}


def _task(paths, **item):
    return year.year_task({"days": 1, "start_day": 0, **item}, paths)


def test_year_study_on_seven_days(master, tmp_path):
    out = tmp_path / "year"
    proc = subprocess.run(
        [sys.executable, "-m", "experiments", "year", "--days", "7", "--out", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    assert re.search(r"\b(\d+)/\1 days", proc.stderr), proc.stderr  # the bar, at its end
    s = json.loads((out / "summary.json").read_text())
    assert s["days"] == 7 and s["weather_file"] == "723170TYA.CSV"
    assert s["site"]["latitude"] == pytest.approx(36.1)
    for c in ("A", "B", "dual"):
        r = s["strategies"][c]
        for key in (
            "E_bio_MJ",
            "E_drive_MJ",
            "t_over_h",
            "t_over_band_h",
            "H_over_MJm2",
            "mode2_h",
        ):
            assert math.isfinite(r[key]), (c, key)
        for mode in ("whole_day", "sun_up"):
            assert math.isfinite(r["E_net_MJ"][mode]) and math.isfinite(r["E_standby_MJ"][mode])
        assert r["E_bio_MJ"] > 0
        assert math.isfinite(r["diffuse"]["E_bio_MJ_from_diffuse"])
        assert r["switches_per_day"]["max"] >= 0
    for c in ("B", "dual"):  # a tracker: standby all day costs 3.5 W x 24 h x 7 days
        assert s["strategies"][c]["E_standby_MJ"]["whole_day"] == pytest.approx(
            3.5 * 86400 * 7 / 1e6
        )
        assert (
            s["strategies"][c]["E_standby_MJ"]["sun_up"]
            < s["strategies"][c]["E_standby_MJ"]["whole_day"]
        )
    for k in ("dual_over_A", "dual_over_B"):
        assert all(math.isfinite(v) for v in s["gains_pct"][k].values())
    # First week of January at 36.1 N: the noon sun stays below 35.9 deg, no direct light.
    assert s["canyon"]["days_without_direct_light"] == 7
    report = (out / "REPORT.md").read_text()
    assert "no direct light reaches the culture" in report and "ours" in report
    for fig in (
        "monthly_net_energy.png",
        "monthly_gain.png",
        "monthly_exposure.png",
        "switches_histogram.png",
        "energy_budget.png",
        "canyon_months.png",
    ):
        assert (out / fig).stat().st_size > 1000, fig


def test_site_check_refuses_a_mismatch(master, tmp_path):
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "experiments",
            "year",
            "--days",
            "1",
            "--out",
            str(tmp_path),
            "--set",
            "plant.site.latitude=23.5",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert proc.returncode != 0
    assert "site.latitude = 23.5" in proc.stderr and "36.1" in proc.stderr, proc.stderr
    assert not (tmp_path / "summary.json").exists()
    # The master itself refuses it too, with both values.
    with pytest.raises(RuntimeError, match=r"site.longitude = 120 does not match .* -79.95"):
        _task(
            year.default_paths(WEATHER) | {"year_master": master},
            config="A",
            set=["plant.site.longitude=120"],
        )


def test_site_matching_the_header_is_accepted(paths):
    res = _task(paths, config="A", set=["plant.site.latitude=36.1"])
    assert res["site"]["latitude"] == 36.1 and len(res["daily"]["E_net"]) == 1


@pytest.mark.parametrize("config", ["A", "dual"])
def test_night_long_steps_are_exact(paths, config):
    """Long night steps give the bits of 1 s steps over two days (June, when the tracker
    moves most)."""
    kw = dict(config=config, days=2, start_day=170, weeks=[0])
    fast, slow = _task(paths, **kw), _task(paths, long_steps=False, **kw)
    # A week recorded from the start day: no long step inside it.
    assert fast["long_step_s"] == 0
    fast2 = _task(paths, config=config, days=2, start_day=170)
    assert fast2["long_step_s"] > 8 * 3600  # most of two nights
    assert fast2["daily"] == slow["daily"] == fast["daily"]


def test_standby_modes_differ_only_in_the_standby_account(paths):
    """The study derives standby-all-day figures from the sun-up run; a mode-1 run gives
    exactly those figures."""
    for day in (0, 171):
        m2 = _task(paths, config="dual", start_day=day, standby_mode=2)
        m1 = _task(paths, config="dual", start_day=day, standby_mode=1)
        for k in (
            "E_bio",
            "E_drive",
            "t_over",
            "t_over_band",
            "H_over",
            "t_moving",
            "switches",
            "mode2_time",
        ):
            assert m1["daily"][k] == m2["daily"][k], k
        derived = year._with_whole_day_standby(m2)
        assert m1["daily"]["E_standby"][0] == derived["E_standby_whole"][0] == 3.5 * 86400
        assert m1["daily"]["E_net"][0] == pytest.approx(
            derived["E_net_whole"][0], rel=1e-12, abs=1e-6
        )
        assert m2["daily"]["E_standby"][0] < m1["daily"]["E_standby"][0]


@pytest.mark.parametrize("config,day", [("dual", 171), ("B", 200), ("A", 100)])
def test_rust_year_master_matches_fmpy(paths, config, day):
    """A sample day of the year through the Rust master and through the FMPy reference
    master (experiments.engine.master with the weather FMU), same coupling order: 1e-9."""
    rust = _task(paths, config=config, start_day=day, standby_mode=2)["daily"]
    files = FmuFiles(weather=year.WEATHER_FMU)
    try:
        ref = run(
            files,
            config,
            {"weather": {"file": str(WEATHER)}, "plant": {"mech.standby_mode": 2}},
            Options(start=day * 86400.0, stop=(day + 1) * 86400.0, record=True),
        )
    finally:
        files.cleanup()
    assert ref.E_bio > 0
    for key, value in (
        ("E_bio", ref.E_bio),
        ("E_drive", ref.E_drive),
        ("E_standby", ref.E_standby),
        ("E_net", ref.E_net),
        ("t_over", ref.t_over),
        ("t_over_band", ref.t_over_band),
        ("H_over", ref.H_over),
        ("t_moving", ref.t_moving),
        ("switches", ref.switches),
        ("mode2_time", ref.mode2_time),
    ):
        got = rust[key][0]
        assert got == pytest.approx(value, rel=1e-9, abs=1e-9), (key, got, value)
    assert rust["I_eff_peak"][0] == pytest.approx(ref.I_eff_peak, rel=1e-9)


def test_rust_year_master_matches_fmpy_with_thermal(paths):
    """The four-FMU system (f_T -> bio_scale, cooling on) on a July day: Rust vs FMPy."""
    rust = _task(
        paths, config="dual", start_day=190, thermal=True, set=["thermal.cool.enabled=true"]
    )["daily"]
    files = FmuFiles(weather=year.WEATHER_FMU, thermal=year.THERMAL_FMU)
    try:
        ref = run(
            files,
            "dual",
            {
                "weather": {"file": str(WEATHER)},
                "plant": {"mech.standby_mode": 2},
                "thermal": {"cool.enabled": "true"},
            },
            Options(start=190 * 86400.0, stop=191 * 86400.0, record=True),
        )
    finally:
        files.cleanup()
    assert ref.E_cool > 0
    for key, value in (
        ("E_bio", ref.E_bio),
        ("E_net", ref.E_net),
        ("E_cool", ref.E_cool),
        ("t_above_T_max", ref.t_above_T_max),
        ("T_peak", ref.T_peak),
        ("switches", ref.switches),
        ("mode2_time", ref.mode2_time),
    ):
        got = rust[key][0]
        assert got == pytest.approx(value, rel=1e-9, abs=1e-9), (key, got, value)


def test_year_study_thermal_section(master, tmp_path):
    out = tmp_path / "thermal"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "experiments",
            "year",
            "--days",
            "2",
            "--strategies",
            "A,dual",
            "--no-diffuse-runs",
            "--thermal",
            "--cooling",
            "--out",
            str(out),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    s = json.loads((out / "summary.json").read_text())
    for c in ("A", "dual"):
        th = s["thermal"][c]
        assert th["cooling"] is True and th["E_cool_MJ"] >= 0
        assert math.isfinite(th["T_peak_C"]) and 0 < th["mean_f_T"] <= 1
        assert th["system_E_net_MJ_sun_up"] == pytest.approx(
            th["E_net_MJ_sun_up"] - th["E_cool_MJ"]
        )
        assert th["E_bio_MJ_without_thermal"] == s["strategies"][c]["E_bio_MJ"]
    assert "## Thermal coupling" in (out / "REPORT.md").read_text()
    assert (out / "thermal_monthly.png").is_file()


def test_sites_study(master, tmp_path):
    files = [str(p) for p in year.pvlib_tmy3_files()]
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "experiments",
            "sites",
            "--days",
            "2",
            "--out",
            str(tmp_path),
            "--weather",
            *files,
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert [x["weather_file"] for x in s["sites"]] == ["723170TYA.CSV", "703165TY.csv"]
    lats = [x["site"]["latitude"] for x in s["sites"]]
    assert lats[0] == pytest.approx(36.1) and lats[1] != lats[0]
    for x in s["sites"]:
        for c in ("A", "B", "dual"):
            assert math.isfinite(x["strategies"][c]["E_net_MJ"]["sun_up"])
        assert all(math.isfinite(v) for v in x["gains_pct"]["dual_over_A"].values())
    assert "703165TY.csv" in (tmp_path / "REPORT.md").read_text()


def test_fixed_mount_in_chunks_matches_the_continuous_run(paths):
    """Baseline A run as two chunks gives the continuous run's days; a recorded week is
    never cut. The days differ by the round-off of the running totals, which the plant
    accumulates per 0.1 s substep: the ulp of the total (a fresh chunk's is smaller),
    random-walked over 864,000 additions a day, is about 1e-12 of a day's energy after
    two weeks and 1e-10 after a year, inside the 1e-9 the year master is held to."""
    item = {"config": "A", "days": 16, "start_day": 160, "weeks": [5]}
    chunks = year.split_fixed_mount(item, workers=2)
    assert [(c["start_day"], c["days"]) for c in chunks] == [(160, 12), (172, 4)]
    merged = year.merge_chunks(item, [year.year_task(c, paths) for c in chunks])
    whole = year.year_task(item, paths)
    assert merged["days"] == 16 and [w["start_day"] for w in merged["weeks"]] == [5]
    assert merged["weeks"][0]["I_eff"] == whole["weeks"][0]["I_eff"]
    for k, v in whole["daily"].items():
        assert merged["daily"][k] == pytest.approx(v, rel=1e-10, abs=1e-9), k
    assert year.split_fixed_mount({**item, "config": "dual"}, 2) == [{**item, "config": "dual"}]
    assert year.split_fixed_mount(item, 1) == [item]


def test_year_tasks_on_a_dask_cluster_give_the_same_results(paths, tmp_path):
    # The same tasks through the studies' executor on local:2 (FMUs, weather file and the
    # year master shipped to the workers), resumable, as on the local threads.
    items = [
        {"config": c, "days": 2, "start_day": 170, "standby_mode": 2, "set": []}
        for c in ("A", "dual")
    ]
    local = execute(year.year_task, items, files=paths, label="local", threads=True)
    resume = tmp_path / "year.jsonl"
    dask = execute(
        year.year_task, items, files=paths, label="dask", scheduler="local:2", resume=resume
    )
    for r in local + dask:
        assert r.pop("wall_s") > 0  # the only field that may differ
    assert json.dumps(dask, sort_keys=True) == json.dumps(local, sort_keys=True)
    assert len(resume.read_text().splitlines()) == len(items)


def test_site_of_a_plain_csv_comes_from_the_weather_parameters(tmp_path):
    # A plain CSV has no header: its site is BpvWeather's csv.* (as `--set weather.csv.*`
    # gives it to the year master), and the site check compares against that.
    csv = tmp_path / "year.csv"
    csv.write_text("time,dni,dhi,ghi,t_amb,wind_speed\n0,0,0,0,10,1\n31536000,0,0,0,10,1\n")
    w = year.read_weather(
        year.WEATHER_FMU,
        csv,
        {"csv.latitude": "40", "csv.longitude": "-105.25", "csv.utc_offset": "-7"},
    )
    assert (w["site"]["latitude"], w["site"]["longitude"], w["site"]["utc_offset"]) == (
        40.0,
        -105.25,
        -7.0,
    )
    year.check_site({"site.latitude": "40", "site.utc_offset": "-7"}, w["site"], csv)
    with pytest.raises(ValueError, match="site.latitude = 40 does not match .* 23.5"):
        year.check_site(
            {"site.latitude": "40"}, year.read_weather(year.WEATHER_FMU, csv)["site"], csv
        )
    with pytest.raises(ValueError, match="no variable 'csv.lat'"):
        year.read_weather(year.WEATHER_FMU, csv, {"csv.lat": "40"})
