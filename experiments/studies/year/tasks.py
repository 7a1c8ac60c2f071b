"""The year study's tasks: the weather file read through BpvWeather, the items, and
``year_task(item, paths) -> dict``, one run of the Rust year master (module-level,
picklable, JSON in and out; ``paths`` names the local files "plant", "controller",
"weather", "thermal", "year_master", "weather_file", so any executor can ship them).
"""

from __future__ import annotations

import calendar
import functools
import json
import os
import subprocess
import threading
from pathlib import Path

import numpy as np

from ...common import CONTROLLER_FMU, FMU_DIR, PLANT_FMU, REPO
from ...engine.executor import execute, report_progress
from ...engine.runner import Batch, Runs

OUT = REPO / "results" / "year"
WEATHER_FMU = FMU_DIR / "BpvWeather.fmu"
THERMAL_FMU = FMU_DIR / "BpvThermal.fmu"
#: The cargo package whose binary ``year`` is the year master: the one place to change
#: when the binary moves to another package.
YEAR_PACKAGE = "cosim"
STRATEGIES = ("A", "B", "dual")
DAY = 86400.0
#: Day-of-year index (0-based) at which each month of the 365-day year starts.
MONTH_DAYS = [calendar.monthrange(2001, m)[1] for m in range(1, 13)]
MONTH_START = np.concatenate(([0], np.cumsum(MONTH_DAYS)))
MONTHS = [calendar.month_abbr[m] for m in range(1, 13)]
OURS = "ours: this model's year-round study (not in the paper)"


def pvlib_data(name: str) -> Path:
    """A file of the installed pvlib's data folder (nothing is downloaded)."""
    import pvlib

    path = Path(pvlib.__file__).parent / "data" / name
    if not path.is_file():
        raise FileNotFoundError(f"pvlib {pvlib.__version__} has no data file {name} ({path})")
    return path


def default_weather() -> Path:
    """pvlib's bundled TMY3 file for Greensboro, NC."""
    return pvlib_data("723170TYA.CSV")


def pvlib_tmy3_files() -> list[Path]:
    """The TMY3 files pvlib ships."""
    return [pvlib_data("723170TYA.CSV"), pvlib_data("703165TY.csv")]


def year_master() -> Path:
    """Where cargo puts the release year master: ``$CARGO_TARGET_DIR/release/year`` when
    CARGO_TARGET_DIR is set (relative to the repository, as cargo run there takes it),
    else ``<repo>/target/release/year``."""
    return REPO / (os.environ.get("CARGO_TARGET_DIR") or "target") / "release" / "year"


def default_paths(weather_file: Path | str | None = None) -> dict[str, Path]:
    return {
        "plant": PLANT_FMU,
        "controller": CONTROLLER_FMU,
        "weather": WEATHER_FMU,
        "thermal": THERMAL_FMU,
        "year_master": year_master(),
        "weather_file": Path(weather_file or default_weather()).resolve(),
    }


def build_master() -> Path:
    """Build the Rust year master (release) if cargo is there; return its path."""
    cargo = os.environ.get("CARGO", "cargo")
    subprocess.run(
        [cargo, "build", "--release", "-q", "-p", YEAR_PACKAGE, "--bin", "year"],
        cwd=REPO,
        check=True,
    )
    return year_master()


# --------------------------------------------------------------------------- weather


def read_weather(weather_fmu: Path, weather_file: Path, values: dict | None = None) -> dict:
    """The weather file through BpvWeather (FMPy), with the weather parameters ``values``
    (``--set weather.NAME=VALUE``, e.g. a plain CSV's ``csv.latitude``) as the year
    master sets them: its site and the hourly values at the hour midpoints
    (k - 0.5) * 3600 s, k = 1..8760."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(weather_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzip = extract(str(weather_fmu))
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzip,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="weather",
    )
    try:
        fmu.instantiate(loggingOn=False)
        fmu.setupExperiment(startTime=0.0)
        fmu.setString([vr["file"]], [str(weather_file)])
        fmu.enterInitializationMode()
        types = {v.name: v.type for v in md.modelVariables}
        for name, value in (values or {}).items():
            if name not in vr:
                raise ValueError(f"--set weather.{name}: BpvWeather has no variable {name!r}")
            if types[name] == "Real":
                fmu.setReal([vr[name]], [float(value)])
            elif types[name] == "Integer":
                fmu.setInteger([vr[name]], [int(value)])
            else:
                raise ValueError(f"--set weather.{name}: set {types[name]} variables otherwise")
        fmu.exitInitializationMode()
        names = ("site.latitude", "site.longitude", "site.utc_offset", "site.elevation")
        site = dict(
            zip((n.split(".")[1] for n in names), fmu.getReal([vr[n] for n in names]), strict=False)
        )
        outs = ("dni", "dhi", "ghi", "t_amb")
        rows, t = [], 0.0
        for k in range(8760):
            mid = (k + 0.5) * 3600.0
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=mid - t)
            t = mid
            rows.append(fmu.getReal([vr[n] for n in outs]))
        fmu.terminate()
    finally:
        fmu.freeInstance()
        import shutil

        shutil.rmtree(unzip, ignore_errors=True)
    hourly = np.array(rows)
    return {"site": site, **{n: hourly[:, i] for i, n in enumerate(outs)}}


def check_site(plant_overrides: dict, site: dict, weather_file: Path | str) -> None:
    """Refuse plant ``site.*`` overrides that disagree with the weather file's header."""
    for key in ("latitude", "longitude", "utc_offset"):
        name = f"site.{key}"
        if name in plant_overrides:
            given = float(plant_overrides[name])
            if given != site[key]:
                raise ValueError(
                    f"plant {name} = {given:g} does not match the weather file's "
                    f"{name} = {site[key]:g} ({weather_file}); a year run takes "
                    "its site from the weather file"
                )
    if (
        "site.day_of_year" in plant_overrides
        and int(float(plant_overrides["site.day_of_year"])) != 1
    ):
        raise ValueError(
            f"plant site.day_of_year = {plant_overrides['site.day_of_year']}: a year "
            "run starts on 1 January (site.day_of_year = 1)"
        )


def pick_weeks(weather: dict, days: int) -> dict[str, int]:
    """Start days (0-based) of the clearest and the cloudiest week inside the run, by the
    week's DNI sum, among weeks of April-September when the run reaches them (similar sun
    heights, so the difference is the weather)."""
    dni_day = weather["dni"].reshape(365, 24).sum(axis=1)
    starts = [d for d in range(0, days - 6, 7)]
    if not starts:
        return {}
    summer = [d for d in starts if MONTH_START[3] <= d < MONTH_START[9] - 6]
    pool = summer or starts
    sums = {d: dni_day[d : d + 7].sum() for d in pool}
    return {"clear": max(pool, key=sums.get), "cloudy": min(pool, key=sums.get)}


# --------------------------------------------------------------------------- tasks


def year_task(item: dict, paths: dict[str, Path]) -> dict:
    """One year (or ``item["days"]`` days) of one strategy through the Rust master.

    ``item``: config ("A", "B", "dual"), days, start_day, standby_mode, diffuse (bool),
    thermal (bool), weeks (list of 0-based start days), set (list of "fmu.name=value"),
    long_steps (bool)."""
    exe = Path(paths["year_master"])
    if not os.access(exe, os.X_OK):  # shipped to a worker as a plain file
        exe.chmod(exe.stat().st_mode | 0o111)
    cmd = [
        str(exe),
        "--plant",
        str(paths["plant"]),
        "--weather",
        str(paths["weather"]),
        "--weather-file",
        str(paths["weather_file"]),
        "--config",
        item["config"],
        "--days",
        str(item.get("days", 365)),
        "--start-day",
        str(item.get("start_day", 0)),
        "--standby-mode",
        str(item.get("standby_mode", 2)),
        "--progress",
    ]
    if item["config"] != "A":
        cmd += ["--controller", str(paths["controller"])]
    if item.get("thermal"):
        cmd += ["--thermal", str(paths["thermal"])]
    if not item.get("diffuse", True):
        cmd.append("--no-diffuse")
    if not item.get("long_steps", True):
        cmd.append("--no-long-steps")
    for w in item.get("weeks", []):
        cmd += ["--week", str(w)]
    for s in item.get("set", []):
        cmd += ["--set", s]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out_chunks: list[str] = []
    reader = threading.Thread(target=lambda: out_chunks.append(proc.stdout.read()), daemon=True)
    reader.start()
    err_lines = []
    for line in proc.stderr:
        if line.startswith("day "):
            report_progress(1)  # one day done: the executor's bar counts days
        else:
            err_lines.append(line.rstrip())
    proc.wait()
    reader.join()
    if proc.returncode != 0:
        raise RuntimeError(f"year master failed for {item}: " + " / ".join(err_lines))
    res = json.loads(out_chunks[0])
    res["item"] = item
    return res


def tasks(
    strategies,
    days: int,
    sets: list[str],
    weeks: dict[str, int],
    astar_tilt: float | None,
    diffuse_runs: bool,
    thermal: bool,
    cooling: bool,
) -> tuple[list[dict], list[dict]]:
    """The study's items: the main runs (each strategy with the recorded weeks, and A* at
    ``astar_tilt`` when given), and the extra runs (without diffuse light, with BpvThermal)."""
    base = {"days": days, "start_day": 0, "standby_mode": 2, "set": sets}
    main = [{**base, "config": c, "weeks": sorted(set(weeks.values()))} for c in strategies]
    if astar_tilt is not None:
        astar_set = sets + [f"plant.mount.fixed_tilt={astar_tilt!r}"]
        main.append({**base, "config": "A", "name": "Astar", "set": astar_set})
    extra = []
    if diffuse_runs:
        extra += [{**base, "config": c, "diffuse": False} for c in strategies]
    if thermal:
        cool = ["thermal.cool.enabled=true"] if cooling else []
        extra += [
            {**base, "config": c, "thermal": True, "cooling": cooling, "set": sets + cool}
            for c in strategies
        ]
    return main, extra


def master_batch(
    tasks: list[tuple], paths: dict[str, Path], label: str, fn=None, split: bool = True
) -> Batch:
    """Runs ``(key, item)`` of the year master (``fn``, default :func:`year_task`) as a
    study's batch, on the files ``paths``; ``split``: Baseline A in halves side by side."""
    return Batch(label, tasks, functools.partial(_master_runs, paths, fn or year_task, split))


def _master_runs(paths, fn, split: bool, tasks: list, runs: Runs, label: str) -> dict:
    items = [item for _, item in tasks]
    results = run_tasks(
        items, paths, runs.workers, label, runs.scheduler, runs.resume, fn=fn, split=split
    )
    runs.sims += len(items)
    return {key: r for (key, _), r in zip(tasks, results, strict=True)}


def run_tasks(
    items: list[dict],
    paths: dict[str, Path],
    workers: int,
    label: str,
    scheduler: str | None = None,
    resume: Path | None = None,
    fn=None,
    split: bool = True,
) -> list[dict]:
    """Every item through the studies' executor, one result per item in order: each task
    a thread around its master's subprocess (``fn``, default :func:`year_task`), one bar
    of the days done; ``split``: Baseline A in halves side by side
    (:func:`split_fixed_mount`)."""
    chunks = [split_fixed_mount(it, workers) if split else [it] for it in items]
    flat = execute(
        fn or year_task,
        [c for cs in chunks for c in cs],
        files=paths,
        workers=workers,
        scheduler=scheduler,
        label=label,
        resume=resume,
        threads=True,  # each task is a subprocess: a thread apiece runs them side by side
        units=task_days,
        unit="days",
    )
    results, i = [], 0
    for item, cs in zip(items, chunks, strict=False):
        results.append(merge_chunks(item, flat[i : i + len(cs)]))
        i += len(cs)
    return results


def task_days(item: dict) -> int:
    """The days a task simulates: its share of the progress bar."""
    return int(item.get("days", 365))


def split_fixed_mount(item: dict, workers: int) -> list[dict]:
    """Baseline A in two halves that run in parallel, else the item itself.

    The fixed mount has no dynamic state but its running totals (no controller, the tilt
    never moves), so a run started fresh at midnight of day d gives day d's figures as
    the continuous run does, up to the round-off of the running totals (about 1e-10 of a
    day's figures over a year; tests/test_year.py). Trackers (the controller's integral carries over
    the night) and thermal runs (the culture's temperature does) are never split."""
    days, start = int(item.get("days", 365)), int(item.get("start_day", 0))
    if item["config"] != "A" or item.get("thermal") or workers < 2 or days < 14:
        return [item]
    weeks = list(item.get("weeks", []))
    h = days // 2
    for w in weeks:  # no recorded week across the cut
        if w < h < w + 7:
            h = w + 7 if w + 7 < days else w
    if not 0 < h < days:
        return [item]
    return [
        {**item, "days": h, "weeks": [w for w in weeks if w < h]},
        {
            **item,
            "start_day": start + h,
            "days": days - h,
            "weeks": [w - h for w in weeks if w >= h],
        },
    ]


def merge_chunks(item: dict, parts: list[dict]) -> dict:
    """One result from consecutive chunks of a run: daily series joined, weeks back on the
    run's day numbering, steps and times added."""
    if len(parts) == 1:
        return parts[0]
    out = dict(parts[0])
    out["item"], out["days"] = item, sum(p["days"] for p in parts)
    out["daily"] = {k: [x for p in parts for x in p["daily"][k]] for k in parts[0]["daily"]}
    out["weeks"] = [
        {**w, "start_day": w["start_day"] + p["start_day"] - parts[0]["start_day"]}
        for p in parts
        for w in p["weeks"]
    ]
    for k in ("steps", "wall_s", "long_steps", "long_step_s"):
        out[k] = sum(p.get(k, 0) for p in parts)
    out["chunks"] = [
        {"start_day": p["start_day"], "days": p["days"], "wall_s": p["wall_s"]} for p in parts
    ]
    return out
