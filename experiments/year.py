"""``python -m experiments year``: Baseline A, Baseline B and dual-mode for a year on a real
site, driven by a weather file through BpvWeather, into ``results/year/``.

The engine is the Rust co-simulation master ``tests/importer/src/bin/year.rs`` (weather +
plant + controller [+ thermal], Gauss-Seidel at 1 s, night in exact long steps); this
module builds its tasks, runs them, and writes REPORT.md, summary.json and the figures.

Tasks are ``year_task(item, paths) -> dict`` (module-level, picklable, JSON in and out),
``paths`` naming the local files ("plant", "controller", "weather", "thermal",
"year_master", "weather_file"), so any executor can ship them.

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

import calendar
import json
import math
import os
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from .common import CONTROLLER_FMU, FMU_DIR, PLANT_FMU, REPO, write_atomic
from .executor import execute

OUT = REPO / "results" / "year"
WEATHER_FMU = FMU_DIR / "BpvWeather.fmu"
THERMAL_FMU = FMU_DIR / "BpvThermal.fmu"
YEAR_MASTER = REPO / (os.environ.get("CARGO_TARGET_DIR") or "target") / "release" / "year"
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


def default_paths(weather_file: Path | str | None = None) -> dict[str, Path]:
    return {"plant": PLANT_FMU, "controller": CONTROLLER_FMU, "weather": WEATHER_FMU,
            "thermal": THERMAL_FMU, "year_master": YEAR_MASTER,
            "weather_file": Path(weather_file or default_weather()).resolve()}


def build_master() -> Path:
    """Build the Rust year master (release) if cargo is there; return its path."""
    cargo = os.environ.get("CARGO", "cargo")
    subprocess.run([cargo, "build", "--release", "-q", "-p", "cosim", "--bin", "year"],
                   cwd=REPO, check=True)
    return YEAR_MASTER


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
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="weather")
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
        site = dict(zip((n.split(".")[1] for n in names), fmu.getReal([vr[n] for n in names])))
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
                raise ValueError(f"plant {name} = {given:g} does not match the weather file's "
                                 f"{name} = {site[key]:g} ({weather_file}); a year run takes "
                                 "its site from the weather file")
    if "site.day_of_year" in plant_overrides and int(float(plant_overrides["site.day_of_year"])) != 1:
        raise ValueError(f"plant site.day_of_year = {plant_overrides['site.day_of_year']}: a year "
                         "run starts on 1 January (site.day_of_year = 1)")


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
    sums = {d: dni_day[d:d + 7].sum() for d in pool}
    return {"clear": max(pool, key=sums.get), "cloudy": min(pool, key=sums.get)}


# --------------------------------------------------------------------------- tasks

#: Called with the number of days a task has just finished (set by ``_execute``).
_progress_hook = None


def year_task(item: dict, paths: dict[str, Path]) -> dict:
    """One year (or ``item["days"]`` days) of one strategy through the Rust master.

    ``item``: config ("A", "B", "dual"), days, start_day, standby_mode, diffuse (bool),
    thermal (bool), weeks (list of 0-based start days), set (list of "fmu.name=value"),
    long_steps (bool)."""
    exe = Path(paths["year_master"])
    if not os.access(exe, os.X_OK):     # shipped to a worker as a plain file
        exe.chmod(exe.stat().st_mode | 0o111)
    cmd = [str(exe), "--plant", str(paths["plant"]),
           "--weather", str(paths["weather"]), "--weather-file", str(paths["weather_file"]),
           "--config", item["config"], "--days", str(item.get("days", 365)),
           "--start-day", str(item.get("start_day", 0)),
           "--standby-mode", str(item.get("standby_mode", 2)), "--progress"]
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
        if line.startswith("day ") and _progress_hook is not None:
            _progress_hook(1)
        elif not line.startswith("day "):
            err_lines.append(line.rstrip())
    proc.wait()
    reader.join()
    if proc.returncode != 0:
        raise RuntimeError(f"year master failed for {item}: " + " / ".join(err_lines))
    res = json.loads(out_chunks[0])
    res["item"] = item
    return res


class _Bar:
    """A one-line progress bar on stderr: units done / total, elapsed, ETA."""

    def __init__(self, total: int, label: str):
        self.total, self.label, self.done = max(total, 1), label, 0
        self.t0 = time.perf_counter()
        self.lock = threading.Lock()
        self.tty = sys.stderr.isatty()
        self._last = -1

    def add(self, n: int = 1) -> None:
        with self.lock:
            self.done += n
            pct = int(100 * self.done / self.total)
            if not self.tty and pct // 10 == self._last // 10 and self.done < self.total:
                return
            self._last = pct
            el = time.perf_counter() - self.t0
            eta = el / self.done * (self.total - self.done) if self.done else float("nan")
            width = 30
            fill = int(width * self.done / self.total)
            msg = (f"{self.label} [{'#' * fill}{'.' * (width - fill)}] {self.done}/{self.total} "
                   f"days  {el:5.0f} s  ETA {eta:4.0f} s")
            sys.stderr.write(("\r" if self.tty else "") + msg + ("" if self.tty else "\n"))
            if self.tty and self.done >= self.total:
                sys.stderr.write("\n")
            sys.stderr.flush()


def _execute(fn, items: list[dict], files: dict[str, Path], workers: int, label: str,
             scheduler: str | None = None, resume: Path | None = None) -> list:
    """Run ``fn(item, files)`` for every item, results in item order.

    With a ``scheduler`` or a ``resume`` file the tasks go through the studies' executor
    (:func:`executor.execute`: Dask or local processes, files shipped to the workers,
    retries, a bar of tasks). Otherwise, the usual case on one machine, they run on
    ``workers`` threads: each task is a subprocess, so threads run them in parallel, and
    its stderr gives a bar of days done, which a handful of year-long tasks needs."""
    if scheduler is not None or resume is not None:
        return execute(fn, items, files=files, workers=workers, scheduler=scheduler,
                       label=label, resume=resume)
    global _progress_hook
    bar = _Bar(sum(int(i.get("days", 365)) for i in items), label)
    _progress_hook = bar.add
    try:
        with ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
            return list(pool.map(lambda it: fn(it, files), items))
    finally:
        _progress_hook = None


# --------------------------------------------------------------------------- aggregation

def _arr(res: dict, key: str) -> np.ndarray:
    return np.array([np.nan if x is None else x for x in res["daily"][key]], dtype=float)


def _with_whole_day_standby(res: dict) -> dict[str, np.ndarray]:
    """Daily E_standby and E_net under both standby modes (see the module docstring)."""
    e_bio, e_drive = _arr(res, "E_bio"), _arr(res, "E_drive")
    if res["config"] == "A":
        zero = np.zeros_like(e_bio)
        return {"E_standby_sun": zero, "E_net_sun": e_bio - e_drive,
                "E_standby_whole": zero, "E_net_whole": e_bio - e_drive}
    whole = np.full_like(e_bio, res["P_standby"] * DAY)
    return {"E_standby_sun": _arr(res, "E_standby"), "E_net_sun": _arr(res, "E_net"),
            "E_standby_whole": whole, "E_net_whole": e_bio - e_drive - whole}


def monthly(x: np.ndarray, start_day: int = 0, how=np.sum) -> np.ndarray:
    """Monthly aggregate of a daily series that starts on ``start_day``; NaN for months
    the run does not reach."""
    day = start_day + np.arange(len(x))
    month = np.searchsorted(MONTH_START, day % 365, side="right") - 1
    return np.array([how(x[month == m]) if np.any(month == m) else np.nan for m in range(12)])


def _gain(a: float, b: float) -> float:
    """Gain of a over b in percent; NaN where b <= 0, where a percentage would mislead
    (over a loss, a better result would show as a negative gain)."""
    return 100.0 * (a / b - 1.0) if b > 0 else math.nan


def summarise(main: dict[str, dict], no_diffuse: dict[str, dict], thermal: dict[str, dict],
              weather_file: Path, site: dict, weeks: dict[str, int]) -> dict:
    s: dict = {"weather_file": Path(weather_file).name, "site": site, "days": None,
               "strategies": {}, "gains_pct": {}, "monthly": {}, "weeks": weeks,
               "provenance": OURS}
    for c, r in main.items():
        s["days"] = r["days"]
        sb = _with_whole_day_standby(r)
        sw = _arr(r, "switches")
        row = {
            "E_bio_MJ": float(_arr(r, "E_bio").sum() / 1e6),
            "E_drive_MJ": float(_arr(r, "E_drive").sum() / 1e6),
            "E_standby_MJ": {"whole_day": float(sb["E_standby_whole"].sum() / 1e6),
                             "sun_up": float(sb["E_standby_sun"].sum() / 1e6)},
            "E_net_MJ": {"whole_day": float(sb["E_net_whole"].sum() / 1e6),
                         "sun_up": float(sb["E_net_sun"].sum() / 1e6)},
            "t_over_h": float(_arr(r, "t_over").sum() / 3600),
            "t_over_band_h": float(_arr(r, "t_over_band").sum() / 3600),
            "H_over_MJm2": float(_arr(r, "H_over").sum() / 1e6),
            "mode2_h": float(_arr(r, "mode2_time").sum() / 3600),
            "switches_per_day": {"median": float(np.median(sw)), "max": int(sw.max()),
                                 "mean": float(sw.mean()), "total": int(sw.sum())},
            "wall_s": r["wall_s"], "long_step_s": r.get("long_step_s", 0),
        }
        if c in no_diffuse:
            nd = no_diffuse[c]
            nsb = _with_whole_day_standby(nd)
            row["diffuse"] = {
                "E_bio_MJ_without": float(_arr(nd, "E_bio").sum() / 1e6),
                "E_bio_MJ_from_diffuse": row["E_bio_MJ"] - float(_arr(nd, "E_bio").sum() / 1e6),
                "E_net_MJ_without": {"whole_day": float(nsb["E_net_whole"].sum() / 1e6),
                                     "sun_up": float(nsb["E_net_sun"].sum() / 1e6)},
                "share_of_E_bio_pct": 100.0 * (1 - _arr(nd, "E_bio").sum() / _arr(r, "E_bio").sum()),
                "method": "a second run with the plant's dhi_in held at 0",
            }
        s["strategies"][c] = row
        start = r["start_day"]
        s["monthly"][c] = {
            "E_net_MJ_whole_day": (monthly(sb["E_net_whole"], start) / 1e6).tolist(),
            "E_net_MJ_sun_up": (monthly(sb["E_net_sun"], start) / 1e6).tolist(),
            "E_bio_MJ": (monthly(_arr(r, "E_bio"), start) / 1e6).tolist(),
            "H_over_MJm2": (monthly(_arr(r, "H_over"), start) / 1e6).tolist(),
            "t_over_band_h": (monthly(_arr(r, "t_over_band"), start) / 3600).tolist(),
            "t_over_h": (monthly(_arr(r, "t_over"), start) / 3600).tolist(),
            "switches": monthly(_arr(r, "switches"), start).tolist(),
        }
    any_r = next(iter(main.values()))
    start = any_r["start_day"]
    xi_max = _arr(any_r, "xi_max")
    s["canyon"] = {
        "days_without_direct_light": int(np.sum(xi_max == 0.0)),
        "monthly_days_blocked": monthly((xi_max == 0.0).astype(float), start).tolist(),
        "monthly_days": monthly(np.ones_like(xi_max), start).tolist(),
        "monthly_beam_passed_pct": (100 * monthly(_arr(any_r, "H_beam_av"), start)
                                    / monthly(_arr(any_r, "H_dni"), start)).tolist(),
        "months_all_blocked": [MONTHS[m] for m in range(12)
                               if monthly((xi_max == 0.0).astype(float), start)[m]
                               == monthly(np.ones_like(xi_max), start)[m]],
    }
    for other in ("A", "Astar", "B"):
        if "dual" in main and other in main:
            d, o = s["strategies"]["dual"], s["strategies"][other]
            s["gains_pct"][f"dual_over_{other}"] = {
                m: _gain(d["E_net_MJ"][m], o["E_net_MJ"][m]) for m in ("whole_day", "sun_up")}
            if other == "Astar" and "B" in main:
                b = s["strategies"]["B"]
                s["gains_pct"]["B_over_Astar"] = {
                    m: _gain(b["E_net_MJ"][m], o["E_net_MJ"][m]) for m in ("whole_day", "sun_up")}
            s["monthly"][f"gain_dual_over_{other}_pct"] = {
                m: [_gain(a, b) for a, b in zip(s["monthly"]["dual"][f"E_net_MJ_{m}"],
                                                s["monthly"][other][f"E_net_MJ_{m}"])]
                for m in ("whole_day", "sun_up")}
    if thermal:
        s["thermal"] = _summarise_thermal(main, thermal)
    return s


def _summarise_thermal(main: dict[str, dict], thermal: dict[str, dict]) -> dict:
    out = {}
    for c, r in thermal.items():
        start = r["start_day"]
        e_cool = _arr(r, "E_cool")
        sb = _with_whole_day_standby(r)
        out[c] = {
            "T_peak_C": float(np.nanmax(_arr(r, "T_peak"))),
            "hours_above_T_max": float(_arr(r, "t_above_T_max").sum() / 3600),
            "mean_f_T": float(np.nanmean(_arr(r, "f_T_mean"))),
            "E_bio_MJ_with_thermal": float(_arr(r, "E_bio").sum() / 1e6),
            "E_bio_MJ_without_thermal": float(_arr(main[c], "E_bio").sum() / 1e6) if c in main else None,
            "E_cool_MJ": float(e_cool.sum() / 1e6),
            "E_net_MJ_sun_up": float(sb["E_net_sun"].sum() / 1e6),
            "system_E_net_MJ_sun_up": float((sb["E_net_sun"] - e_cool).sum() / 1e6),
            "system_E_net_MJ_whole_day": float((sb["E_net_whole"] - e_cool).sum() / 1e6),
            "cooling": r["item"].get("cooling", False),
            "monthly_T_peak_C": monthly(_arr(r, "T_peak"), start, np.max).tolist(),
            "monthly_hours_above_T_max": (monthly(_arr(r, "t_above_T_max"), start) / 3600).tolist(),
            "monthly_E_bio_MJ": (monthly(_arr(r, "E_bio"), start) / 1e6).tolist(),
            "monthly_E_cool_MJ": (monthly(e_cool, start) / 1e6).tolist(),
        }
    return out


# --------------------------------------------------------------------------- figures

def _figures(s: dict, main: dict[str, dict], out: Path) -> list[str]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .figures import COLORS, label

    def tag(fig, title):
        fig.suptitle(title, fontsize=11)
        fig.text(0.99, 0.005, f"{OURS} · {s['weather_file']}", ha="right", va="bottom",
                 fontsize=7, color="dimgray")

    def save(fig, name):
        fig.tight_layout(rect=(0, 0.03, 1, 0.95))
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
        names.append(name)

    def lab(c):
        return label(c) if c != "A" else f"Baseline A (fixed {abs(s['site']['latitude']):g}°, equator-facing)"

    names: list[str] = []
    strategies = [c for c in STRATEGIES if c in main]
    x = np.arange(12)
    w = 0.8 / max(1, len(strategies))

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True)
    for ax, mode, title in zip(axes, ("sun_up", "whole_day"),
                               ("standby only while the sun is up (mode 2)", "standby all day (mode 1)")):
        for i, c in enumerate(strategies):
            ax.bar(x + (i - (len(strategies) - 1) / 2) * w, s["monthly"][c][f"E_net_MJ_{mode}"], w,
                   color=COLORS[c], label=lab(c))
        ax.set_xticks(x, MONTHS)
        ax.set_title(title, fontsize=10)
        ax.axhline(0, color="k", lw=0.6)
        ax.set_ylabel("monthly net energy E_net (MJ)")
    axes[0].legend(fontsize=8)
    tag(fig, "Monthly net energy per strategy")
    save(fig, "monthly_net_energy.png")

    if "dual" in main:
        fig, ax = plt.subplots(figsize=(8, 4.2))
        for other, ls in (("A", "-"), ("B", "--")):
            if other not in main:
                continue
            for mode, mk in (("sun_up", "o"), ("whole_day", "s")):
                ax.plot(x, s["monthly"][f"gain_dual_over_{other}_pct"][mode], ls, marker=mk,
                        color=COLORS[other], label=f"over {other}, standby {mode.replace('_', ' ')}")
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xticks(x, MONTHS)
        ax.set_ylabel("gain of dual-mode in E_net (%)")
        ax.legend(fontsize=8)
        tag(fig, "Monthly gain of dual-mode over Baselines A and B")
        save(fig, "monthly_gain.png")

    def monthly_pair(rows: dict, ylabels: tuple[str, str], title: str, name: str, draw) -> None:
        """Two monthly panels side by side: ``rows`` maps a strategy to its (left, right)
        series, ``draw(ax, i, c, y)`` puts the i-th strategy's series y on a panel."""
        fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
        for i, (c, pair) in enumerate(rows.items()):
            for ax, y in zip(axes, pair):
                draw(ax, i, c, y)
        for ax, ylabel in zip(axes, ylabels):
            ax.set_ylabel(ylabel)
            ax.set_xticks(x, MONTHS)
        axes[0].legend(fontsize=8)
        tag(fig, title)
        save(fig, name)

    monthly_pair({c: (s["monthly"][c]["H_over_MJm2"], s["monthly"][c]["t_over_band_h"]) for c in strategies},
                 ("dose H_over above I_sat (MJ/m²)", "banded exposure t_over_band (h above I_sat + 20 W/m²)"),
                 "Monthly over-saturation: exposure dose and banded exposure", "monthly_exposure.png",
                 lambda ax, i, c, y: ax.bar(x + (i - (len(strategies) - 1) / 2) * w, y, w,
                                            color=COLORS[c], label=lab(c)))

    if "dual" in main:
        sw = _arr(main["dual"], "switches")
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.hist(sw, bins=np.arange(-0.5, sw.max() + 1.5, 1), color=COLORS["dual"], edgecolor="k")
        ax.set_xlabel("mode switches in a day (dual-mode)")
        ax.set_ylabel("days")
        tag(fig, "Mode switches per day")
        save(fig, "switches_histogram.png")

    fig, ax = plt.subplots(figsize=(9, 4.5))
    xs, ticks = [], []
    for i, c in enumerate(strategies):
        r = s["strategies"][c]
        for j, mode in enumerate(("sun_up", "whole_day")):
            xp = i * 2.6 + j
            xs.append(xp)
            ticks.append(f"{c}\n{'sun up' if mode == 'sun_up' else 'all day'}")
            ax.bar(xp, r["E_bio_MJ"], 0.8, color="tab:green", label="E_bio" if xp == 0 else None)
            ax.bar(xp, -r["E_drive_MJ"], 0.8, color="tab:orange", label="−E_drive" if xp == 0 else None)
            ax.bar(xp, -r["E_standby_MJ"][mode], 0.8, bottom=-r["E_drive_MJ"], color="tab:purple",
                   label="−E_standby" if xp == 0 else None)
            ax.plot([xp - 0.4, xp + 0.4], [r["E_net_MJ"][mode]] * 2, "k", lw=2,
                    label="E_net" if xp == 0 else None)
    ax.set_xticks(xs, ticks, fontsize=8)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_ylabel("energy over the run (MJ)")
    ax.legend(fontsize=8)
    tag(fig, "Energy budget of the year, both standby modes")
    save(fig, "energy_budget.png")

    cy = s["canyon"]
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.bar(x, np.array(cy["monthly_days_blocked"]), color="tab:brown", label="days with ξ = 0 all day")
    ax.plot(x, cy["monthly_days"], "k_", ms=20, label="days in the month (run)")
    ax2 = ax.twinx()
    ax2.plot(x, cy["monthly_beam_passed_pct"], "o-", color="tab:orange", label="beam passed ξ·DNI / DNI")
    ax2.set_ylabel("beam passed by the canyon (%)")
    ax.set_ylabel("days")
    ax.set_xticks(x, MONTHS)
    ax.legend(loc="upper left", fontsize=8)
    ax2.legend(loc="upper right", fontsize=8)
    tag(fig, "Canyon effect: days in which the canyon blocks all direct light")
    save(fig, "canyon_months.png")

    for kind in ("clear", "cloudy"):
        if "dual" not in main or not main["dual"]["weeks"]:
            break
        wk = {w["start_day"]: w for w in main["dual"]["weeks"]}.get(s["weeks"].get(kind))
        if wk is None:
            continue
        t_d = np.array(wk["time"]) / DAY
        fig, axes = plt.subplots(3, 1, figsize=(11, 7.5), sharex=True)
        axes[0].plot(t_d, wk["beta"], color=COLORS["dual"], lw=0.8, label="tilt β (dual-mode)")
        if "B" in main:
            wb = {w["start_day"]: w for w in main["B"]["weeks"]}.get(s["weeks"][kind])
            if wb is not None:
                axes[0].plot(np.array(wb["time"]) / DAY, wb["beta"], color=COLORS["B"], lw=0.6,
                             label="tilt β (Baseline B)")
        axes[0].set_ylabel("tilt (deg)")
        axes[0].legend(fontsize=8)
        axes[1].plot(t_d, wk["I_av"], color="tab:olive", lw=0.6, label="I_av (sensor)")
        axes[1].plot(t_d, wk["I_eff"], color=COLORS["dual"], lw=0.8, label="I_eff (dual-mode)")
        axes[1].set_ylabel("W/m²")
        axes[1].legend(fontsize=8)
        axes[2].step(t_d, wk["mode"], where="post", color="k", lw=0.8)
        axes[2].set_yticks([1, 2], ["I track", "II defocus"])
        axes[2].set_xlabel("day of year (0 = 1 January 00:00 local standard time)")
        d0 = s["weeks"][kind]
        where = "of the summer half" if MONTH_START[3] <= d0 < MONTH_START[9] else "of the run"
        tag(fig, f"The {'clearest' if kind == 'clear' else 'cloudiest'} week {where} "
                 f"(days {d0}-{d0 + 6}): tilt, mode, I_eff, I_av")
        save(fig, f"week_{kind}.png")

    if s.get("thermal"):
        monthly_pair({c: (r["monthly_T_peak_C"], r["monthly_hours_above_T_max"]) for c, r in s["thermal"].items()},
                     ("monthly peak culture temperature T_peak (°C)", "hours at or above T_max"),
                     "Thermal coupling (BpvThermal): monthly peak temperature and hours above T_max",
                     "thermal_monthly.png",
                     lambda ax, i, c, y: ax.plot(x, y, "o-", color=COLORS[c], label=lab(c)))
    return names


# --------------------------------------------------------------------------- report

def _baseline(s: dict, key: str) -> str:
    """How the report names a baseline."""
    if key == "Astar":
        return f"A* (the best fixed tilt, {s['Astar']['tilt_deg']:.1f}°)" if "Astar" in s else "A*"
    return f"Baseline {key}"


def _fmt(x, f="{:.1f}"):
    return "n/a" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f.format(x)


def report(s: dict, figures: list[str]) -> str:
    site = s["site"]
    L = [f"# Year-round study: {s['weather_file']} "
         f"({site['latitude']:g}° N, {site['longitude']:g}° E, UTC{site['utc_offset']:+g})", "",
         f"*Every figure and number here is {OURS}.* The paper simulates one cloudless design "
         "day; this is the model run for "
         f"{s['days']} days from 1 January 00:00 local standard time (t = 0, site.day_of_year = 1), "
         "driven by the weather file through BpvWeather (dni → dni_in, dhi → dhi_in, sky.source = 2), "
         "the plant's site taken from the file's header. Baseline A is tilted at |latitude| = "
         f"{abs(site['latitude']):g}°, facing the equator (MODEL.md §9). Co-simulation: the Rust "
         "master `tests/importer/src/bin/year.rs` (fmi crate), Gauss–Seidel at 1 s, night in exact "
         "long steps (bit-identical to 1 s steps, tested).", ""]
    st = s["strategies"]
    L += ["## Annual figures", "",
          "| strategy | E_net, standby all day (MJ) | E_net, standby sun up (MJ) | E_bio (MJ) | "
          "E_drive (MJ) | E_standby all day / sun up (MJ) | H_over (MJ/m²) | t_over_band (h) | "
          "t_over (h) | Mode II (h) | switches/day median, max |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    for c, r in st.items():
        sw = r["switches_per_day"]
        L.append(f"| {c} | {r['E_net_MJ']['whole_day']:.1f} | {r['E_net_MJ']['sun_up']:.1f} | "
                 f"{r['E_bio_MJ']:.1f} | {r['E_drive_MJ']:.2f} | {r['E_standby_MJ']['whole_day']:.1f} / "
                 f"{r['E_standby_MJ']['sun_up']:.1f} | {r['H_over_MJm2']:.1f} | {r['t_over_band_h']:.0f} | "
                 f"{r['t_over_h']:.0f} | {r['mode2_h']:.0f} | {sw['median']:g}, {sw['max']} |")
    L.append("")
    g = s["gains_pct"]
    if g:
        L += ["Gains of dual-mode in annual net energy:", ""]
        for other in ("A", "Astar", "B"):
            if f"dual_over_{other}" in g:
                v = g[f"dual_over_{other}"]
                L.append(f"- over {_baseline(s, other)}: **{v['whole_day']:+.1f} %** with standby all "
                         f"day, **{v['sun_up']:+.1f} %** with the electronics asleep at night.")
        if "B_over_Astar" in g:
            v = g["B_over_Astar"]
            L.append(f"- (Baseline B over A*: {v['whole_day']:+.1f} % all day, {v['sun_up']:+.1f} % "
                     "sun up.)")
        if "Astar" in s:
            a = s["Astar"]
            L.append(f"- A* is the fixed mount at the tilt that maximises this year's E_bio "
                     f"(MODEL.md §13, quasi-static, golden section to 0.1°): {a['tilt_deg']:.1f}° "
                     f"facing the equator, {a['E_bio_MJ_quasi_static']:.1f} MJ quasi-static, "
                     f"{a['E_bio_MJ_fmu']:.1f} MJ in the FMU run; a year-round comparison is fair "
                     "only against it (the culture saturates and much of its light is diffuse, so "
                     "the best tilt is far below the latitude). `results/design/` asks the "
                     "question for every strategy, spacing and standby.")
        if "dual" in st:
            for other in ("A", "B"):
                if other in st and st[other]["H_over_MJm2"] > 0:
                    L.append(f"- over-saturation dose H_over of dual-mode: {st['dual']['H_over_MJm2']:.1f} MJ/m², "
                             f"{100 * st['dual']['H_over_MJm2'] / st[other]['H_over_MJm2']:.0f} % of Baseline "
                             f"{other}'s; banded exposure {st['dual']['t_over_band_h']:.0f} h against "
                             f"{st[other]['t_over_band_h']:.0f} h.")
        L.append("")
        loses = [o for o in ("A", "Astar", "B") if f"dual_over_{o}" in g
                 and min(g[f"dual_over_{o}"].values()) < 0]
        if loses:
            L += _why_loses(s, loses)
    if any("diffuse" in r for r in st.values()):
        L += ["## What diffuse light contributes", "",
              "Measured by a second run of each strategy with the plant's `dhi_in` held at 0 "
              "(the controller then also sees I_dif = 0).", "",
              "| strategy | E_bio with diffuse (MJ) | without (MJ) | from diffuse (MJ) | share of E_bio | "
              "E_net without diffuse, sun up (MJ) |", "|---|---|---|---|---|---|"]
        for c, r in st.items():
            if "diffuse" in r:
                d = r["diffuse"]
                L.append(f"| {c} | {r['E_bio_MJ']:.1f} | {d['E_bio_MJ_without']:.1f} | "
                         f"{d['E_bio_MJ_from_diffuse']:.1f} | {d['share_of_E_bio_pct']:.1f} % | "
                         f"{d['E_net_MJ_without']['sun_up']:.1f} |")
        L.append("")
    cy = s["canyon"]
    L += ["## The canyon", "",
          f"At the paper's pitch the canyon factor ξ = max(0, 1 − (D/P)·cot α) is 0 below 35.9° sun "
          f"altitude. At {site['latitude']:g}° N the noon sun stays below that on "
          f"{cy['days_without_direct_light']} days of the run: on those days **no direct light reaches "
          "the culture at all, on any mount**; only diffuse light does."]
    some = [f"{int(n)} of {int(t)} days of {MONTHS[m]}" for m, (n, t) in
            enumerate(zip(cy["monthly_days_blocked"], cy["monthly_days"]))
            if n is not None and t is not None and n == n and n > 0]
    if some:
        L.append("Days on which the canyon blocks all direct light: " + ", ".join(some)
                 + (f" — the whole of {', '.join(cy['months_all_blocked'])}" if cy["months_all_blocked"] else "")
                 + ". On those days tracking gains nothing.")
    L += ["", "| month | " + " | ".join(MONTHS) + " |", "|---|" + "---|" * 12,
          "| days with ξ = 0 all day | " + " | ".join(_fmt(v, "{:.0f}") for v in cy["monthly_days_blocked"]) + " |",
          "| beam passed ξ·DNI/DNI (%) | " + " | ".join(_fmt(v, "{:.0f}") for v in cy["monthly_beam_passed_pct"]) + " |",
          ""]
    L += ["## Monthly net energy (MJ, standby sun up / all day)", "",
          "| strategy | " + " | ".join(MONTHS) + " |", "|---|" + "---|" * 12]
    for c in st:
        m = s["monthly"][c]
        L.append(f"| {c} | " + " | ".join(f"{_fmt(a)} / {_fmt(b)}" for a, b in
                                        zip(m["E_net_MJ_sun_up"], m["E_net_MJ_whole_day"])) + " |")
    for other in ("A", "Astar", "B"):
        key = f"gain_dual_over_{other}_pct"
        if key in s["monthly"]:
            L.append(f"| dual over {other} (%) | " + " | ".join(
                f"{_fmt(a, '{:+.1f}')} / {_fmt(b, '{:+.1f}')}" for a, b in
                zip(s["monthly"][key]["sun_up"], s["monthly"][key]["whole_day"])) + " |")
    L.append("")
    if s.get("thermal"):
        L += _thermal_section(s)
    else:
        L += ["Thermal coupling (BpvThermal) is reported by `python -m experiments year --thermal`; the "
              "committed run is `results/year/thermal/REPORT.md` (`--thermal --no-diffuse-runs --out "
              "results/year/thermal`).", ""]
    if s["weeks"]:
        L += ["## Two weeks", "",
              f"Clearest week of the summer half from day {s['weeks'].get('clear')}, cloudiest from day "
              f"{s['weeks'].get('cloudy')} (by the week's DNI sum): `week_clear.png`, `week_cloudy.png` "
              "(tilt, mode, I_eff, I_av, sampled once a minute).", ""]
    L += ["## Figures", ""] + [f"- `{n}`" for n in figures] + [""]
    tasks = ", ".join(f"{k} {v:.0f} s" for k, v in s.get("task_wall_s", {}).items())
    L += ["## How it was run", "",
          f"`{s.get('command') or 'python -m experiments year'}`: wall time {s.get('wall_s', float('nan')):.0f} s "
          f"on {os.cpu_count()} cores with {s.get('workers', 2)} runs in parallel (load average "
          f"{s.get('load_end', 'n/a')}, the machine being shared); each run's own wall time: {tasks}. "
          "Standby all day is derived from the sun-up run exactly (the plant's standby mode changes only "
          "the standby accumulator; tests/test_year.py checks it against a mode-1 run).", ""]
    return "\n".join(L)


def _why_loses(s: dict, losers: list[str]) -> list[str]:
    """The loss taken apart in the run's own numbers: standby, the canyon months, diffuse."""
    st = s["strategies"]
    d = st["dual"]
    L = ["### Where dual-mode loses, and why", ""]
    for o in losers:
        r = st[o]
        before = d["E_bio_MJ"] - d["E_drive_MJ"] - (r["E_bio_MJ"] - r["E_drive_MJ"])
        L.append(f"- Against {o}: E_bio {d['E_bio_MJ']:.1f} vs {r['E_bio_MJ']:.1f} MJ, drive "
                 f"{d['E_drive_MJ']:.2f} vs {r['E_drive_MJ']:.2f} MJ, so before standby dual-mode is "
                 f"{before:+.1f} MJ; standby then costs it {d['E_standby_MJ']['whole_day']:.1f} MJ (all day) / "
                 f"{d['E_standby_MJ']['sun_up']:.1f} MJ (sun up) against {o}'s "
                 f"{r['E_standby_MJ']['whole_day']:.1f} / {r['E_standby_MJ']['sun_up']:.1f} MJ.")
        if "diffuse" in d and "diffuse" in r:
            L.append(f"  Diffuse light gives dual-mode {d['diffuse']['E_bio_MJ_from_diffuse']:.1f} MJ of E_bio and "
                     f"{o} {r['diffuse']['E_bio_MJ_from_diffuse']:.1f} MJ; without diffuse light (dhi_in = 0) "
                     f"dual-mode's E_bio is {d['diffuse']['E_bio_MJ_without']:.1f} MJ against "
                     f"{r['diffuse']['E_bio_MJ_without']:.1f} MJ: the tracker gains on the beam and "
                     "loses on the sky, its aperture tilted by |β| (up to the linkage limit) seeing "
                     "(1 + cos |β|)/2 of it, the fixed panel (1 + cos β_f)/2.")
    blocked = s["canyon"]["months_all_blocked"]
    if blocked and "A" in losers:
        m = s["monthly"]
        idx = [MONTHS.index(b) for b in blocked]
        dual_bio = sum(m["dual"]["E_bio_MJ"][i] for i in idx)
        a_bio = sum(m["A"]["E_bio_MJ"][i] for i in idx)
        L.append(f"- In {', '.join(blocked)} the canyon passes no direct light at all, so pointing gains "
                 f"nothing: E_bio there is {dual_bio:.1f} MJ for dual-mode and {a_bio:.1f} MJ for A "
                 "(diffuse only, seen by each aperture as (1 + cos γ)/2 of the sky).")
    L.append("")
    return L


def _thermal_section(s: dict) -> list[str]:
    th = s["thermal"]
    L = ["## Thermal coupling (BpvThermal, f_T → bio_scale)", "",
         "Weather t_amb and wind_speed and the plant's I_eff drive the lumped heat balance of MODEL.md "
         "§12 (defaults: representative, not calibrated); its temperature factor f_T scales P_bio.", "",
         "| strategy | T_peak (°C) | hours ≥ T_max | mean f_T | E_bio without / with thermal (MJ) | "
         "E_cool (MJ) | plant E_net sun up (MJ) | system E_net − E_cool, sun up / all day (MJ) |",
         "|---|---|---|---|---|---|---|---|"]
    for c, r in th.items():
        L.append(f"| {c}{' (cooling)' if r['cooling'] else ''} | {r['T_peak_C']:.1f} | {r['hours_above_T_max']:.0f} | "
                 f"{r['mean_f_T']:.3f} | {_fmt(r['E_bio_MJ_without_thermal'])} / {r['E_bio_MJ_with_thermal']:.1f} | "
                 f"{r['E_cool_MJ']:.1f} | {r['E_net_MJ_sun_up']:.1f} | {r['system_E_net_MJ_sun_up']:.1f} / "
                 f"{r['system_E_net_MJ_whole_day']:.1f} |")
    if "dual" in th:
        for other in ("A", "B"):
            if other in th:
                d, o = th["dual"], th[other]
                diff = {m: d[f"system_E_net_MJ_{m}"] - o[f"system_E_net_MJ_{m}"] for m in ("whole_day", "sun_up")}
                pct = {m: _gain(d[f"system_E_net_MJ_{m}"], o[f"system_E_net_MJ_{m}"]) for m in diff}
                L.append(f"- dual-mode over {other} with thermal coupling (system E_net): "
                         f"{diff['whole_day']:+.1f} MJ ({_fmt(pct['whole_day'], '{:+.1f}')} %) standby all day, "
                         f"{diff['sun_up']:+.1f} MJ ({_fmt(pct['sun_up'], '{:+.1f}')} %) sun up; a percentage "
                         f"is n/a where {other}'s system E_net is not positive "
                         f"(without: {_fmt(s['gains_pct'].get(f'dual_over_{other}', {}).get('whole_day'), '{:+.1f}')} % / "
                         f"{_fmt(s['gains_pct'].get(f'dual_over_{other}', {}).get('sun_up'), '{:+.1f}')} %); "
                         f"E_bio {d['E_bio_MJ_with_thermal']:.1f} vs {o['E_bio_MJ_with_thermal']:.1f} MJ, "
                         f"hours at or above T_max {d['hours_above_T_max']:.0f} vs {o['hours_above_T_max']:.0f}.")
    L += ["", "| monthly T_peak (°C) | " + " | ".join(MONTHS) + " |", "|---|" + "---|" * 12]
    for c, r in th.items():
        L.append(f"| {c} | " + " | ".join(_fmt(v) for v in r["monthly_T_peak_C"]) + " |")
    L += ["", "| monthly hours ≥ T_max | " + " | ".join(MONTHS) + " |", "|---|" + "---|" * 12]
    for c, r in th.items():
        L.append(f"| {c} | " + " | ".join(_fmt(v, "{:.0f}") for v in r["monthly_hours_above_T_max"]) + " |")
    L.append("")
    return L


# --------------------------------------------------------------------------- main

def run_study(weather_file: Path | str | None = None, strategies=STRATEGIES, days: int = 365,
              plant_set: list[str] | None = None, out: Path = OUT, workers: int = 2,
              diffuse_runs: bool = True, thermal: bool = False, cooling: bool = False,
              paths: dict[str, Path] | None = None, write: bool = True, label: str = "year",
              scheduler: str | None = None, resume: Path | None = None) -> dict:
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
    base = {"days": days, "start_day": 0, "standby_mode": 2, "set": sets}
    main_items = [{**base, "config": c, "weeks": sorted(set(weeks.values()))} for c in strategies]
    astar = None
    if "A" in strategies:
        # MODEL.md section 9: the year's fair fixed baseline is the best fixed tilt A*
        # (section 13's quasi-static optimum), run through the FMUs beside A.
        from . import ceiling
        site_q = ceiling.Site(weather, plant_over, days=(0, days))
        tilt, e_quasi = site_q.best_fixed()
        astar = {"tilt_deg": tilt, "E_bio_MJ_quasi_static": e_quasi / 1e6}
        main_items.append({**base, "config": "A", "name": "Astar",
                           "set": sets + [f"plant.mount.fixed_tilt={tilt!r}"]})
    extra = []
    if diffuse_runs:
        extra += [{**base, "config": c, "diffuse": False} for c in strategies]
    if thermal:
        cool = ["thermal.cool.enabled=true"] if cooling else []
        extra += [{**base, "config": c, "thermal": True, "cooling": cooling, "set": sets + cool}
                  for c in strategies]
    items = main_items + extra
    chunks = [split_fixed_mount(it, workers) for it in items]
    t1 = time.perf_counter()
    flat = _execute(year_task, [c for cs in chunks for c in cs], paths, workers, label,
                    scheduler=scheduler, resume=resume)
    wall_runs = time.perf_counter() - t1
    results, i = [], 0
    for item, cs in zip(items, chunks):
        results.append(merge_chunks(item, flat[i:i + len(cs)]))
        i += len(cs)
    n = len(main_items)
    main = {r["item"].get("name", r["config"]): r for r in results[:n]}
    no_diffuse = {r["config"]: r for r in results[n:] if not r["item"].get("diffuse", True)}
    therm = {r["config"]: r for r in results[n:] if r["item"].get("thermal")}
    s = summarise(main, no_diffuse, therm, weather_file, weather["site"], weeks)
    if astar is not None:
        s["Astar"] = {**astar, "E_bio_MJ_fmu": s["strategies"]["Astar"]["E_bio_MJ"]}
    s["wall_runs_s"] = wall_runs
    # The three main runs' own wall times, longest-first on the workers: what those
    # alone take on this machine is measured by `python -m experiments bench --year`.
    s["wall_main_s"] = _makespan([r["wall_s"] for r in results[:n]], workers)
    s["task_wall_s"] = {f"{r['config']}{'' if r['item'].get('diffuse', True) else ' no-diffuse'}"
                        f"{' thermal' if r['item'].get('thermal') else ''}": r["wall_s"] for r in results}
    s["command"] = " ".join(["python -m experiments year"] + sys.argv[2:]) if sys.argv[1:2] == ["year"] else ""
    s["workers"] = workers
    s["load_end"] = "at the end " + " ".join(f"{x:.1f}" for x in os.getloadavg())
    if write:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        figures = _figures(s, main, out)
        s["wall_s"] = time.perf_counter() - t0
        write_atomic(out / "summary.json", json.dumps(_clean(s), indent=1) + "\n")
        write_atomic(out / "REPORT.md", report(s, figures))
    else:
        s["wall_s"] = time.perf_counter() - t0
    return s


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
    for w in weeks:                 # no recorded week across the cut
        if w < h < w + 7:
            h = w + 7 if w + 7 < days else w
    if not 0 < h < days:
        return [item]
    return [{**item, "days": h, "weeks": [w for w in weeks if w < h]},
            {**item, "start_day": start + h, "days": days - h, "weeks": [w - h for w in weeks if w >= h]}]


def merge_chunks(item: dict, parts: list[dict]) -> dict:
    """One result from consecutive chunks of a run: daily series joined, weeks back on the
    run's day numbering, steps and times added."""
    if len(parts) == 1:
        return parts[0]
    out = dict(parts[0])
    out["item"], out["days"] = item, sum(p["days"] for p in parts)
    out["daily"] = {k: [x for p in parts for x in p["daily"][k]] for k in parts[0]["daily"]}
    out["weeks"] = [{**w, "start_day": w["start_day"] + p["start_day"] - parts[0]["start_day"]}
                    for p in parts for w in p["weeks"]]
    for k in ("steps", "wall_s", "long_steps", "long_step_s"):
        out[k] = sum(p.get(k, 0) for p in parts)
    out["chunks"] = [{"start_day": p["start_day"], "days": p["days"], "wall_s": p["wall_s"]} for p in parts]
    return out


def _makespan(times: list[float], workers: int) -> float:
    """Wall time of independent tasks on ``workers`` parallel slots, longest first."""
    slots = [0.0] * max(1, workers)
    for t in sorted(times, reverse=True):
        slots[slots.index(min(slots))] += t
    return max(slots)


def _clean(x):
    """JSON without NaN: NaN and infinities become null."""
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, (np.floating, np.integer)):
        return _clean(x.item())
    return x


def main(args) -> int:
    strategies = tuple(s.strip() for s in args.strategies.split(",") if s.strip())
    bad = [s for s in strategies if s not in STRATEGIES]
    if bad:
        raise SystemExit(f"--strategies: unknown {bad} (A, B, dual)")
    try:
        s = run_study(args.weather, strategies, args.days, args.set, Path(args.out or OUT),
                      args.workers, diffuse_runs=not args.no_diffuse_runs, thermal=args.thermal,
                      cooling=args.cooling, scheduler=args.scheduler, resume=args.resume)
    except (ValueError, FileNotFoundError) as err:
        print(f"year: {err}", file=sys.stderr)
        return 2
    for c, r in s["strategies"].items():
        print(f"{c:5s} E_net {r['E_net_MJ']['whole_day']:8.1f} MJ (standby all day) "
              f"{r['E_net_MJ']['sun_up']:8.1f} MJ (sun up)")
    for k, v in s["gains_pct"].items():
        print(f"{k}: {v['whole_day']:+.1f} % (all day), {v['sun_up']:+.1f} % (sun up)")
    print(f"wall time {s['wall_s']:.1f} s -> {args.out or OUT}")
    return 0
