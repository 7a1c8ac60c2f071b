"""``python -m experiments year``: Baseline A, Baseline B and dual-mode for a year on a real
site, driven by a weather file through BpvWeather, into ``results/year/``.

The engine is the Rust co-simulation master ``tests/importer/src/bin/year.rs`` (weather +
plant + controller [+ thermal], Gauss-Seidel at 1 s, night in exact long steps); the
study is ``tasks`` (the items and ``year_task``, one run of that master) ->
``summary`` -> ``figures`` and ``report``, driven by :func:`run_study` on the studies'
executor (threads around the master's subprocesses, one bar of days done).

Standby (MODEL.md section 7): the tracker runs are simulated with ``mech.standby_mode =
2`` (electronics asleep at night). The plant's standby mode changes nothing but the
standby accumulator and the outputs computed from it (``E_standby``, ``P_standby``,
``E_net``): the state's other fields and ``E_bio``, ``E_drive`` are the same bits in both
modes, and in mode 1 the plant's ``E_standby`` is ``mech.P_standby * (t - startTime)``.
So the whole-day figures are derived exactly: E_standby = P_standby * 86400 s per day,
E_net = E_bio - E_drive - that (tests/test_year.py checks it against a mode-1 run).

Diffuse light: what it contributes is measured by a second run of each strategy with the
plant's ``dhi_in`` held at 0 (``--no-diffuse`` of the master), not inferred.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

from ...common import write_atomic
from .figures import _figures
from .report import report
from .summary import _clean, _with_whole_day_standby, monthly, summarise
from .tasks import (
    CONTROLLER_FMU,
    DAY,
    MONTH_START,
    MONTHS,
    OURS,
    OUT,
    PLANT_FMU,
    STRATEGIES,
    THERMAL_FMU,
    WEATHER_FMU,
    YEAR_PACKAGE,
    build_master,
    check_site,
    default_paths,
    default_weather,
    merge_chunks,
    pick_weeks,
    pvlib_data,
    pvlib_tmy3_files,
    read_weather,
    run_tasks,
    split_fixed_mount,
    task_days,
    tasks,
    year_master,
    year_task,
)

#: The study's parts, for the design and sites studies, the bench and the tests.
__all__ = [
    "CONTROLLER_FMU",
    "DAY",
    "MONTHS",
    "MONTH_START",
    "OURS",
    "OUT",
    "PLANT_FMU",
    "STRATEGIES",
    "THERMAL_FMU",
    "WEATHER_FMU",
    "YEAR_PACKAGE",
    "_clean",
    "_figures",
    "_with_whole_day_standby",
    "build_master",
    "check_site",
    "task_days",
    "default_paths",
    "default_weather",
    "main",
    "merge_chunks",
    "monthly",
    "pick_weeks",
    "pvlib_data",
    "pvlib_tmy3_files",
    "read_weather",
    "report",
    "run_log",
    "run_study",
    "run_tasks",
    "split_fixed_mount",
    "summarise",
    "tasks",
    "year_master",
    "year_task",
]


def run_study(
    weather_file: Path | str | None = None,
    strategies=STRATEGIES,
    days: int = 365,
    plant_set: list[str] | None = None,
    out: Path = OUT,
    workers: int = 2,
    diffuse_runs: bool = True,
    thermal: bool = False,
    cooling: bool = False,
    paths: dict[str, Path] | None = None,
    write: bool = True,
    label: str = "year",
    scheduler: str | None = None,
    resume: Path | None = None,
) -> dict:
    """Run the study and (unless ``write`` is false) write REPORT.md, summary.json and the
    figures into ``out``. Returns the summary."""
    t0 = time.perf_counter()
    paths = paths or default_paths(weather_file)
    weather_file = paths["weather_file"]
    if not Path(weather_file).is_file():
        raise FileNotFoundError(f"weather file not found: {weather_file}")
    if not (1 <= days <= 365):
        raise ValueError(f"--days = {days}: 1 to 365")
    sets = list(plant_set or [])
    plant_over, weather_over = {}, {}
    for item in sets:
        key, sep, value = item.partition("=")
        if not sep or "." not in key:
            raise ValueError(f"--set expects FMU.NAME=VALUE, got {item!r}")
        fmu, _, name = key.partition(".")
        if fmu == "plant":
            plant_over[name] = value
        elif fmu == "weather":
            weather_over[name] = value
    weather = read_weather(paths["weather"], weather_file, weather_over)
    check_site(plant_over, weather["site"], weather_file)
    if not Path(paths["year_master"]).is_file():
        build_master()
    weeks = pick_weeks(weather, days)
    astar = None
    if "A" in strategies:
        # MODEL.md section 9: the year's fair fixed baseline is the best fixed tilt A*
        # (section 13's quasi-static optimum), run through the FMUs beside A.
        from .. import ceiling

        tilt, e_quasi = ceiling.Site(weather, plant_over, days=(0, days)).best_fixed()
        astar = {"tilt_deg": tilt, "E_bio_MJ_quasi_static": e_quasi / 1e6}
    main_items, extra = tasks(
        strategies,
        days,
        sets,
        weeks,
        None if astar is None else astar["tilt_deg"],
        diffuse_runs,
        thermal,
        cooling,
    )
    t1 = time.perf_counter()
    results = run_tasks(main_items + extra, paths, workers, label, scheduler, resume)
    wall_runs = time.perf_counter() - t1
    n = len(main_items)
    main = {r["item"].get("name", r["config"]): r for r in results[:n]}
    no_diffuse = {r["config"]: r for r in results[n:] if not r["item"].get("diffuse", True)}
    therm = {r["config"]: r for r in results[n:] if r["item"].get("thermal")}
    s = summarise(main, no_diffuse, therm, weather_file, weather["site"], weeks)
    if astar is not None:
        s["Astar"] = {**astar, "E_bio_MJ_fmu": s["strategies"]["Astar"]["E_bio_MJ"]}
    s["command"] = (
        " ".join(["python -m experiments year"] + sys.argv[2:]) if sys.argv[1:2] == ["year"] else ""
    )
    s["workers"] = workers
    if write:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        figures = _figures(s, main, out)
        write_atomic(out / "summary.json", json.dumps(_clean(s), indent=1) + "\n")
        write_atomic(out / "REPORT.md", report(s, figures))
        write_atomic(out / "run.log", run_log(s, results, wall_runs, time.perf_counter() - t0))
    return s


def run_log(s: dict, results: list[dict], wall_runs: float, wall: float) -> str:
    """The run's wall times and the machine's load, which change with every run: for
    ``run.log`` beside the results, not for the committed summary and report."""
    tasks = ", ".join(
        f"{r['config']}{'' if r['item'].get('diffuse', True) else ' no-diffuse'}"
        f"{' thermal' if r['item'].get('thermal') else ''} {r['wall_s']:.0f} s"
        for r in results
    )
    load = " ".join(f"{x:.1f}" for x in os.getloadavg())
    return (
        f"{s.get('command') or 'python -m experiments year'}: wall time {wall:.0f} s, the runs "
        f"{wall_runs:.0f} s, on {os.cpu_count()} cores with {s['workers']} runs in parallel "
        f"(load average at the end {load}); each run's own wall time: {tasks}\n"
    )


def main(args) -> int:
    t0 = time.perf_counter()
    strategies = tuple(s.strip() for s in args.strategies.split(",") if s.strip())
    bad = [s for s in strategies if s not in STRATEGIES]
    if bad:
        raise SystemExit(f"--strategies: unknown {bad} (A, B, dual)")
    try:
        s = run_study(
            args.weather,
            strategies,
            args.days,
            args.set,
            Path(args.out or OUT),
            args.workers,
            diffuse_runs=not args.no_diffuse_runs,
            thermal=args.thermal,
            cooling=args.cooling,
            scheduler=args.scheduler,
            resume=args.resume,
        )
    except (ValueError, FileNotFoundError) as err:
        print(f"year: {err}", file=sys.stderr)
        return 2
    for c, r in s["strategies"].items():
        print(
            f"{c:5s} E_net {r['E_net_MJ']['whole_day']:8.1f} MJ (standby all day) "
            f"{r['E_net_MJ']['sun_up']:8.1f} MJ (sun up)"
        )
    for k, v in s["gains_pct"].items():
        print(f"{k}: {v['whole_day']:+.1f} % (all day), {v['sun_up']:+.1f} % (sun up)")
    print(f"wall time {time.perf_counter() - t0:.1f} s -> {args.out or OUT}")
    return 0
