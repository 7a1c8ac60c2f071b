"""``python -m experiments year``: Baseline A, Baseline B and dual-mode for a year on a real
site, driven by a weather file through BpvWeather, into ``results/year/``.

The engine is the Rust co-simulation master ``cosim/src/bin/year/`` (weather +
plant + controller [+ thermal], Gauss-Seidel at 1 s, night in exact long steps); the
study is :data:`STUDY`: ``plan`` (the weather read, the weeks to record, the best fixed
tilt) -> ``tasks`` (the items and ``year_task``, one run of that master) -> ``summary`` ->
``figures`` and ``report``, driven by :func:`experiments.engine.runner.run` on the
studies' executor (threads around the master's subprocesses, one bar of days done).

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
import sys
from dataclasses import dataclass
from pathlib import Path

from ...common import write_atomic
from ...engine.runner import Done, Study, UsageError, executor_arguments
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
    master_batch,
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
    "STUDY",
    "Plan",
    "master_batch",
    "merge_chunks",
    "monthly",
    "pick_weeks",
    "pvlib_data",
    "pvlib_tmy3_files",
    "read_weather",
    "report",
    "run_tasks",
    "keyed_tasks",
    "year_arguments",
    "site_plan",
    "study_summary",
    "study_tasks",
    "split_fixed_mount",
    "summarise",
    "tasks",
    "year_master",
    "year_task",
]


@dataclass
class Plan:
    """A year study at one site: the files, the weather read and what to run."""

    paths: dict[str, Path]
    weather: dict
    strategies: tuple
    days: int
    sets: list[str]
    weeks: dict[str, int]
    #: The best fixed tilt A* and its quasi-static E_bio (MODEL.md section 9), when A runs.
    astar: dict | None
    diffuse_runs: bool
    thermal: bool
    cooling: bool
    label: str = "year"
    out: Path | None = None
    command: str = ""


def site_plan(
    weather_file: Path | str | None = None,
    strategies=STRATEGIES,
    days: int = 365,
    sets: list[str] | None = None,
    diffuse_runs: bool = True,
    thermal: bool = False,
    cooling: bool = False,
    paths: dict[str, Path] | None = None,
    label: str = "year",
) -> Plan:
    """The study at the site of ``weather_file``: the file read through BpvWeather, the
    site checked against the plant's, the weeks to record and, with A, the best fixed tilt."""
    paths = paths or default_paths(weather_file)
    weather_file = paths["weather_file"]
    if not Path(weather_file).is_file():
        raise FileNotFoundError(f"weather file not found: {weather_file}")
    if not (1 <= days <= 365):
        raise ValueError(f"--days = {days}: 1 to 365")
    sets = list(sets or [])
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
    astar = None
    if "A" in strategies:
        # MODEL.md section 9: the year's fair fixed baseline is the best fixed tilt A*
        # (section 13's quasi-static optimum), run through the FMUs beside A.
        from .. import ceiling

        tilt, e_quasi = ceiling.Site(weather, plant_over, days=(0, days)).best_fixed()
        astar = {"tilt_deg": tilt, "E_bio_MJ_quasi_static": e_quasi / 1e6}
    weeks = pick_weeks(weather, days)
    return Plan(
        paths,
        weather,
        tuple(strategies),
        days,
        sets,
        weeks,
        astar,
        diffuse_runs,
        thermal,
        cooling,
        label,
    )


def keyed_tasks(plan: Plan, prefix: tuple = ()) -> list[tuple]:
    """The plan's runs as ``(key, item)``: keys ``prefix + ("main", name)`` for the main
    runs, ``prefix + ("no_diffuse" | "thermal", strategy)`` for the extra ones."""
    main, extra = tasks(
        plan.strategies,
        plan.days,
        plan.sets,
        plan.weeks,
        None if plan.astar is None else plan.astar["tilt_deg"],
        plan.diffuse_runs,
        plan.thermal,
        plan.cooling,
    )
    keyed = [((*prefix, "main", it.get("name", it["config"])), it) for it in main]
    for it in extra:
        kind = "thermal" if it.get("thermal") else "no_diffuse"
        keyed.append(((*prefix, kind, it["config"]), it))
    return keyed


def study_summary(plan: Plan, done: Done, prefix: tuple = ()) -> dict:
    """The summary of the plan's runs in ``done`` (under ``prefix``)."""

    def runs(kind: str) -> dict:
        n = len(prefix)
        return {k[n + 1]: r for k, r in done.items() if k[:n] == prefix and k[n : n + 1] == (kind,)}

    weather_file = plan.paths["weather_file"]
    s = summarise(
        runs("main"),
        runs("no_diffuse"),
        runs("thermal"),
        weather_file,
        plan.weather["site"],
        plan.weeks,
    )
    if plan.astar is not None:
        s["Astar"] = {**plan.astar, "E_bio_MJ_fmu": s["strategies"]["Astar"]["E_bio_MJ"]}
    s["command"] = plan.command
    s["workers"] = done.runs.workers
    return s


def year_arguments(p, out: str, many: bool = False, sets: str | None = None) -> None:
    """The options the studies on the year master share: the weather file (``many``:
    files), ``--set`` (``sets`` names the FMUs it reaches), the days, the output directory
    (default ``out``), the parallel runs and the executor's."""
    if many:
        p.add_argument(
            "--weather",
            nargs="+",
            metavar="FILE",
            help="weather files (default: the TMY3 files pvlib ships)",
        )
    else:
        p.add_argument(
            "--weather",
            metavar="FILE",
            help="TMY3, EPW or plain CSV (default: pvlib's 723170TYA.CSV)",
        )
    if sets:
        p.add_argument(
            "--set",
            action="append",
            default=[],
            metavar="FMU.NAME=VALUE",
            help=f"override a parameter ({sets})",
        )
    p.add_argument("--days", type=int, default=365, help="days from 1 January (default 365)")
    p.add_argument("--out", metavar="DIR", help=f"output directory (default {out})")
    p.add_argument("--workers", type=int, default=2, help="parallel runs (default 2)")
    executor_arguments(p)


def arguments(p) -> None:
    year_arguments(p, "results/year", sets="plant., controller., weather., thermal.")
    p.add_argument("--strategies", default="A,B,dual", help="comma-separated subset of A,B,dual")
    p.add_argument(
        "--no-diffuse-runs",
        action="store_true",
        help="skip the runs with dhi_in = 0 that measure the diffuse contribution",
    )
    p.add_argument("--thermal", action="store_true", help="also run with BpvThermal coupled")
    p.add_argument(
        "--cooling", action="store_true", help="with --thermal: thermal.cool.enabled=true"
    )


def plan(args) -> Plan:
    """The command line's year study at the weather file's site."""
    strategies = tuple(s.strip() for s in args.strategies.split(",") if s.strip())
    bad = [s for s in strategies if s not in STRATEGIES]
    if bad:
        raise UsageError(f"--strategies: unknown {bad} (A, B, dual)")
    p = site_plan(
        args.weather,
        strategies,
        args.days,
        args.set,
        diffuse_runs=not args.no_diffuse_runs,
        thermal=args.thermal,
        cooling=args.cooling,
    )
    p.out = Path(args.out or OUT)
    p.command = (
        " ".join(["python -m experiments year"] + sys.argv[2:]) if sys.argv[1:2] == ["year"] else ""
    )
    return p


def study_tasks(plan: Plan):
    """One batch: every run of the plan."""
    yield master_batch(keyed_tasks(plan), plan.paths, plan.label)


def write_report(plan: Plan, s: dict, done: Done) -> None:
    """REPORT.md, summary.json and the figures into ``plan.out``; the totals printed."""
    out = Path(plan.out)
    out.mkdir(parents=True, exist_ok=True)
    figures = _figures(s, {k[1]: r for k, r in done.items() if k[0] == "main"}, out)
    write_atomic(out / "summary.json", json.dumps(_clean(s), indent=1) + "\n")
    write_atomic(out / "REPORT.md", report(s, figures))
    for c, r in s["strategies"].items():
        print(
            f"{c:5s} E_net {r['E_net_MJ']['whole_day']:8.1f} MJ (standby all day) "
            f"{r['E_net_MJ']['sun_up']:8.1f} MJ (sun up)"
        )
    for k, v in s["gains_pct"].items():
        print(f"{k}: {v['whole_day']:+.1f} % (all day), {v['sun_up']:+.1f} % (sun up)")
    print(f"-> {out}")


def run_notes(done: dict) -> str:
    """Each run's own wall time, for ``run.log``."""
    return "each run's own wall time: " + ", ".join(
        f"{' '.join(str(x) for x in k)} {r['wall_s']:.0f} s" for k, r in done.items()
    )


STUDY = Study(
    name="year",
    help="A, B and dual-mode for a year on a weather file: results/year/",
    arguments=arguments,
    plan=plan,
    tasks=study_tasks,
    summarise=study_summary,
    report=write_report,
    notes=run_notes,
)
