"""``python -m experiments bench``: the Python reference vs the FMUs on the design day.

Times the dual-mode design day (one controller sample per second, plant RK4 substeps
of mech.h) several ways in one run, checks that they agree, and prints the ratios:

* the Python reference model (``experiments.reference.model``), the way the paper's authors
  worked: one Python loop over 0.1 s RK4 substeps;
* the FMUs coupled by the FMPy master at 1 s (the plant substeps internally), split
  into FMPy's own per-call cost (the same loop with every FMI call replaced by a call
  that returns at once in the FMU) and the rest, the time inside the FMUs;
* the same coupled day through the Rust master on the ``fmi`` crate, read from the JSON
  that ``cargo run --release -p cosim --bin bench -- --json FILE`` writes
  (``make bench`` runs it first), so the speed-up over the reference is also reported
  without the Python master's overhead;
* the plant FMU alone over the whole day in one ``fmi2DoStep`` (Baseline A, the same
  physics minus the controller);
* optionally (``--paper``) the whole ``python -m experiments paper``, timed as a
  subprocess writing to a temporary directory; likewise (``--year``) the year study,
  the three strategies alone and all of ``make year``;
* optionally (``--scaling``) the executor: the same 24-task sweep on 1 and 2 local
  processes and on Dask LocalClusters of 1 and 2 workers, and Dask's cost per task.

Timings are best-of-N; the machine and its load average are printed with them.
Nothing is asserted about speed; the exit code is non-zero only if the results disagree.
"""

from __future__ import annotations

import ctypes
import json
import math
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .common import REPO
from .engine import interface
from .engine.master import FmuFiles, Options, instance, run
from .reference import model as reference

#: Where the Rust benchmark writes its figures (``make bench``).
RUST_JSON = REPO / "target" / "bench" / "rust.json"


def time_reference_design_day(config: str = "dual") -> tuple[float, float]:
    """(seconds, E_net in J) of one design day with the Python reference model."""
    t0 = time.perf_counter()
    res = reference.simulate(config, record=False)
    return time.perf_counter() - t0, res.E_net


def time_fmu_design_day(
    files: FmuFiles, config: str = "dual", repeat: int = 3, opt: Options | None = None
) -> tuple[float, float]:
    """(best-of-``repeat`` seconds, E_net in J) of one design day through FMPy."""
    opt = opt or Options(record=False)
    best, e_net = float("inf"), float("nan")
    for _ in range(repeat):
        t0 = time.perf_counter()
        e_net = run(files, config, None, opt).E_net
        best = min(best, time.perf_counter() - t0)
    return best, e_net


def time_fmpy_call_overhead(files: FmuFiles, repeat: int = 3) -> float:
    """Best-of-``repeat`` seconds of FMPy's own cost in the coupled design day.

    The loop of ``master._loop`` (dual-mode, 1 s steps: six FMI calls per step through
    FMPy's ctypes function pointers, the same status bookkeeping), with every call
    replaced by ``fmi2GetReal`` of zero variables, which the FMU answers after its
    state check without touching the model: what remains is the ctypes and
    interpreter cost per call, i.e. the master's share of the coupled run.
    """
    opt = Options(record=False)
    n_steps = int(round((opt.stop - opt.start) / opt.comm_step))
    dt, start = opt.comm_step, opt.start
    best = float("inf")
    with (
        instance(files.plant, "plant_noop", {}, opt) as plant,
        instance(files.controller, "controller_noop", {}, opt) as ctrl,
    ):
        p_c, p_get = plant.component, plant._functions["fmi2GetReal"]
        c_c, c_get = ctrl.component, ctrl._functions["fmi2GetReal"]
        vr = (ctypes.c_uint * 3)()
        val = (ctypes.c_double * 3)()
        for _ in range(repeat):
            t0 = time.perf_counter()
            for i in range(n_steps):
                t = start + i * dt  # as the master computes its communication points
                status = (
                    p_get(p_c, vr, 0, val)  # plant outputs
                    | c_get(c_c, vr, 0, val)  # controller inputs
                    | c_get(c_c, vr, 0, val)  # controller doStep
                    | c_get(c_c, vr, 0, val)  # controller u_cmd
                    | p_get(p_c, vr, 0, val)
                )  # plant u_cmd
                status |= p_get(p_c, vr, 0, val)  # plant doStep
                if status > 1:
                    raise RuntimeError(f"no-op call failed at t = {t}")
            best = min(best, time.perf_counter() - t0)
    return best


def time_rust_design_day(exe: Path, repeat: int) -> dict | None:
    """The dual-mode design day through the Rust master on the ``fmi`` crate, best of
    ``repeat``: ``bench --coupled-only`` (built by ``make bench``); None if missing."""
    if not exe.is_file():
        return None
    proc = subprocess.run(
        [str(exe), "--coupled-only", "--repeat", str(repeat)],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        print(f"  ({exe} failed: {proc.stderr.strip()})")
        return None
    return json.loads(proc.stdout.strip().splitlines()[-1])


def time_paper() -> tuple[float, int, int]:
    """(wall seconds, exit code, day simulations) of ``python -m experiments paper`` into
    a temporary directory (what ``make paper`` runs, minus make's dependency checks)."""
    with tempfile.TemporaryDirectory(prefix="bench_paper_") as out:
        env = {**os.environ, "PYTHONPATH": str(REPO)}
        t0 = time.perf_counter()
        proc = subprocess.run(
            [sys.executable, "-m", "experiments", "paper", "--out", out],
            cwd=REPO,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        wall = time.perf_counter() - t0
        report = Path(out) / "REPORT.md"
        found = (
            re.search(r"(\d+) day simulations", report.read_text()) if report.is_file() else None
        )
        return wall, proc.returncode, int(found.group(1)) if found else 0


def _noop(item, paths):
    """A task that does nothing: what is left of its wall time is the executor's cost."""
    return item


def scaling_tasks(n: int = 24) -> list:
    """The scaling sweep: ``n`` dual-mode runs over 10:00-14:00 (the hours with Mode II),
    array.P stepped so that no two tasks are the same."""
    opt = Options(start=36000.0, stop=50400.0, record=False)
    return [(("scaling", i), "dual", {"plant": {"array.P": 55.0 + i}}, opt) for i in range(n)]


def time_scaling(n: int = 24, repeat: int = 3) -> dict:
    """Wall seconds (best of ``repeat``: a 5 s sweep on a shared machine varies by a third)
    of the same ``n``-task sweep on 1 and 2 local processes and on Dask LocalClusters of 1
    and 2 workers (cluster start-up timed apart), the Dask cost of a task that does
    nothing, and whether all runs gave the same bits."""
    from .engine import sweep
    from .engine.executor import execute, local_cluster

    tasks = scaling_tasks(n)
    out, results = {}, {}

    def best_of(name: str, **how) -> float:
        best = math.inf
        for k in range(max(1, repeat)):
            t0 = time.perf_counter()
            results[f"{name} #{k}"] = sweep.run_tasks(tasks, label=name, **how)
            best = min(best, time.perf_counter() - t0)
        return best

    for workers in (1, 2):
        out[f"local_{workers}_s"] = best_of(f"{workers} local", workers=workers)
    for workers in (1, 2):
        t0 = time.perf_counter()
        with local_cluster(workers) as cluster:
            out[f"dask_{workers}_startup_s"] = time.perf_counter() - t0
            out[f"dask_{workers}_s"] = best_of(
                f"local:{workers}", scheduler=cluster.scheduler_address
            )
            if workers == 1:
                t0 = time.perf_counter()
                execute(
                    _noop,
                    range(4 * n),
                    files={"plant": sweep.PLANT_FMU, "controller": sweep.CONTROLLER_FMU},
                    scheduler=cluster.scheduler_address,
                    label="no-op tasks",
                )
                out["dask_noop_per_task_s"] = (time.perf_counter() - t0) / (4 * n)
    # As JSON: NaN (Mode II time of an unrecorded run) then compares equal to itself.
    bits = {
        name: json.dumps([sweep.encode_result(r[t[0]]) for t in tasks])
        for name, r in results.items()
    }
    out["identical"] = len(set(bits.values())) == 1
    out["tasks"], out["repeat"] = n, max(1, repeat)
    return out


def print_scaling(s: dict) -> None:
    n = s["tasks"]
    print()
    print(
        f"-- scaling: the same {n}-task sweep (dual-mode, 10:00-14:00, 1 s steps), best of "
        f"{s.get('repeat', 1)} --"
    )
    for name, label in (
        ("local_1", "local executor, 1 process"),
        ("local_2", "local executor, 2 processes"),
        ("dask_1", "Dask LocalCluster, 1 worker (local:1)"),
        ("dask_2", "Dask LocalCluster, 2 workers (local:2)"),
    ):
        extra = (
            f"   (+ {s[name + '_startup_s']:.1f} s cluster start-up)"
            if name.startswith("dask")
            else ""
        )
        print(
            f"  {label:<40s} {s[name + '_s']:7.2f} s  {s[name + '_s'] / n * 1e3:7.1f} ms per "
            f"task{extra}"
        )
    print(
        f"  speed-up 1 -> 2 workers: local {s['local_1_s'] / s['local_2_s']:.2f} x, "
        f"Dask {s['dask_1_s'] / s['dask_2_s']:.2f} x   (target >= 1.7 x)"
    )
    task = s["local_1_s"] / n
    print(
        "  Dask per-task overhead (no-op tasks on local:1): "
        f"{s['dask_noop_per_task_s'] * 1e3:.1f} ms, "
        f"{100 * s['dask_noop_per_task_s'] / task:.1f} % of a {task * 1e3:.0f} ms task"
    )
    print(f"  every run gives the same bits: {'yes' if s['identical'] else 'NO'}")


def time_study(study: str, *extra: str) -> tuple[float, int]:
    """(wall seconds, exit code) of ``python -m experiments STUDY [extra]`` into a temporary
    directory."""
    with tempfile.TemporaryDirectory(prefix=f"bench_{study}_") as out:
        env = {**os.environ, "PYTHONPATH": str(REPO)}
        t0 = time.perf_counter()
        proc = subprocess.run(
            [sys.executable, "-m", "experiments", study, "--out", out, *extra],
            cwd=REPO,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        return time.perf_counter() - t0, proc.returncode


def time_year(*extra: str) -> tuple[float, int]:
    """(wall seconds, exit code) of ``python -m experiments year [extra]`` (``make year``
    runs it with no extra arguments)."""
    return time_study("year", *extra)


def time_tracker_years(configs=("B", "dual")) -> dict[str, float]:
    """Wall seconds of one year run alone per tracker config: 365 days at Greensboro
    through the Rust year master (weather + plant + controller, 1 s Gauss-Seidel, long
    night steps), with the study's two recorded weeks, as ``python -m experiments year``
    runs each strategy, one at a time on an otherwise idle master (NaN if it fails)."""
    from experiments.studies import year as y

    paths = y.default_paths()
    if not Path(paths["year_master"]).is_file():
        y.build_master()
    weeks = sorted(
        set(y.pick_weeks(y.read_weather(paths["weather"], paths["weather_file"]), 365).values())
    )
    out = {}
    for config in configs:
        item = {
            "config": config,
            "days": 365,
            "start_day": 0,
            "standby_mode": 2,
            "set": [],
            "weeks": weeks,
        }
        t0 = time.perf_counter()
        try:
            y.year_task(item, paths)
            out[config] = time.perf_counter() - t0
        except RuntimeError:
            out[config] = math.nan
    return out


def machine() -> str:
    """CPU model, cores, Python and library versions."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import fmpy
    import numpy

    return (
        f"{cpu} | {os.cpu_count()} cores | Python {platform.python_version()}, "
        f"NumPy {numpy.__version__}, FMPy {fmpy.__version__}"
    )


def load() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


def arguments(p) -> None:
    p.add_argument("--rel-tol", type=float, default=1e-3, help="E_net agreement required")
    p.add_argument("--json", metavar="FILE", help="also write the timings as JSON")
    p.add_argument(
        "--rust-json",
        metavar="FILE",
        help="figures of the Rust bench (default target/bench/rust.json)",
    )
    p.add_argument(
        "--paper",
        action="store_true",
        help="also time `python -m experiments paper` (about a minute)",
    )
    p.add_argument(
        "--year",
        action="store_true",
        help="also time the year study (python -m experiments year, a few minutes)",
    )
    p.add_argument(
        "--design",
        action="store_true",
        help="also time `python -m experiments design` (make design, several minutes)",
    )
    p.add_argument("--repeat", type=int, default=5, help="best of N for the FMU timings")
    p.add_argument(
        "--scaling",
        action="store_true",
        help="also time a 24-task sweep on 1 and 2 local workers and on local:1 vs local:2 (Dask)",
    )


def main(args) -> int:
    """Print timings, the FMPy split and the ratios (optionally also as JSON); non-zero
    exit code if the results disagree."""
    print("== Python benchmarks: reference model, FMPy master ==")
    print(f"machine: {machine()}")
    print(f"load average at start: {load()}   (FMU timings best of {args.repeat})")
    t = day_timings(args.repeat, args.rust_json)
    print_day(t)
    ok = print_agreement(t, args.rel_tol)
    t["paper_s"] = t["tracker_year_alone_s"] = t["year_three_strategies_s"] = math.nan
    t["make_year_s"] = t["make_design_s"] = math.nan
    t["tracker_years_s"], t["scaling"] = {}, None
    if args.paper:
        ok = bench_paper(t) and ok
    if args.scaling:
        t["scaling"] = time_scaling(repeat=args.repeat)
        print_scaling(t["scaling"])
        ok = ok and t["scaling"]["identical"]
    if args.year:
        ok = bench_year(t) and ok
    if args.design:
        ok = bench_design(t) and ok
    print_targets(t, args)
    print(f"load average at end: {load()}")
    if args.json:
        keys = (
            "reference_dual_s",
            "fmu_dual_s",
            "fmpy_overhead_s",
            "ratio_dual",
            "ratio_dual_rust",
            "reference_A_s",
            "fmu_A_s",
            "ratio_A",
            "E_net_reference_dual",
            "E_net_fmu_dual",
            "paper_s",
            "tracker_year_alone_s",
            "tracker_years_s",
            "year_three_strategies_s",
            "make_year_s",
            "make_design_s",
        )
        figures = {k: t[k] for k in keys}
        Path(args.json).write_text(
            json.dumps({**figures, "agree": ok, "scaling": t["scaling"]}, indent=1)
        )
    return 0 if ok else 1


def day_timings(repeat: int, rust_json: str | None) -> dict:
    """The design day timed every way (reference, FMPy, Rust master, Baseline A)."""
    rust_path = Path(rust_json) if rust_json else RUST_JSON
    rust = json.loads(rust_path.read_text()) if rust_path.is_file() else None
    exe = Path(rust["exe"]) if rust and rust.get("exe") else REPO / "target" / "release" / "bench"
    files = FmuFiles()
    try:
        # The Rust master's day between two runs of the reference (best of the two):
        # the speed-up is a ratio of figures measured side by side.
        t_ref1, e_ref = time_reference_design_day("dual")
        rust_now = time_rust_design_day(exe, repeat)
        t_ref2, _ = time_reference_design_day("dual")
        t_fmu, e_fmu = time_fmu_design_day(files, "dual", repeat)
        t_over = time_fmpy_call_overhead(files, repeat)
        t_ref_a, e_ref_a = time_reference_design_day("A")
        whole_day = Options(record=False)
        whole_day.comm_step = whole_day.stop - whole_day.start
        t_fmu_a, e_fmu_a = time_fmu_design_day(files, "A", repeat, opt=whole_day)
    finally:
        files.cleanup()
    if rust_now:
        rust = {**(rust or {}), **rust_now, "measured": "in this run"}
    elif rust:
        rust["measured"] = f"earlier, from {rust_path}"
    t_ref = min(t_ref1, t_ref2)
    return {
        "reference_runs_s": (t_ref1, t_ref2),
        "reference_dual_s": t_ref,
        "fmu_dual_s": t_fmu,
        "fmpy_overhead_s": t_over,
        "ratio_dual": t_ref / t_fmu,
        "ratio_dual_rust": t_ref / rust["coupled_dual_s_best"] if rust else math.nan,
        "reference_A_s": t_ref_a,
        "fmu_A_s": t_fmu_a,
        "ratio_A": t_ref_a / t_fmu_a,
        "E_net_reference_dual": e_ref,
        "E_net_fmu_dual": e_fmu,
        "E_net_reference_A": e_ref_a,
        "E_net_fmu_A": e_fmu_a,
        "rust": rust,
        "rust_exe": exe,
    }


def print_day(t: dict) -> None:
    """The day's timings, where the FMPy day goes, and the speed-ups."""
    rust, t_fmu, t_over = t["rust"], t["fmu_dual_s"], t["fmpy_overhead_s"]
    rows = [
        (
            "dual-mode, Python reference (0.1 s substeps)",
            t["reference_dual_s"],
            t["E_net_reference_dual"],
        ),
        ("dual-mode, FMUs via FMPy master (1 s steps)", t_fmu, t["E_net_fmu_dual"]),
    ]
    if rust:
        rows.append(
            (
                "dual-mode, FMUs via the Rust fmi-crate master",
                rust["coupled_dual_s_best"],
                rust["coupled_dual_E_net_J"],
            )
        )
    rows += [
        ("Baseline A, Python reference", t["reference_A_s"], t["E_net_reference_A"]),
        ("Baseline A, plant FMU, one doStep per day", t["fmu_A_s"], t["E_net_fmu_A"]),
    ]
    print()
    day = Options()
    samples = round((day.stop - day.start) / day.comm_step)
    substeps = round((day.stop - day.start) / interface.default("plant", "mech.h"))
    calls = 6 * samples  # the master's FMI calls per communication step
    print(f"-- design day: {samples:,} controller samples, {substeps:,} plant substeps --")
    for label, secs, e in rows:
        print(f"  {label:<48s} {secs * 1e3:10.1f} ms   E_net = {e / 1e3:9.3f} kJ")

    in_fmu = t_fmu - t_over
    print()
    print("-- where the FMPy coupled day goes --")
    print(
        f"  FMPy/ctypes calls alone ({calls:,} no-op FMI calls)   {t_over * 1e3:8.1f} ms "
        f"({100 * t_over / t_fmu:4.1f} %, {t_over / calls * 1e9:.0f} ns per call)"
    )
    print(
        f"  the rest: inside the FMUs                           {in_fmu * 1e3:8.1f} ms "
        f"({100 * in_fmu / t_fmu:4.1f} %)"
    )
    if rust:
        t_rust = rust["coupled_dual_s_best"]
        print(
            f"  for comparison, the whole day via the Rust master   {t_rust * 1e3:8.1f} ms "
            f"(FMPy takes {t_fmu / t_rust:.1f} x as long)"
        )

    print()
    print("-- speed-up over the Python reference, measured in this run --")
    if rust:
        print(
            f"  coupled dual-mode day, Rust fmi-crate master:          "
            f"{t['ratio_dual_rust']:8.1f} x   (Rust day measured {rust['measured']})"
        )
    else:
        print(
            f"  coupled dual-mode day, Rust fmi-crate master:          (no {t['rust_exe']}: "
            "build the Rust bench first)"
        )
    print(f"  coupled dual-mode day, FMPy master (incl. its overhead): {t['ratio_dual']:8.1f} x")
    print(f"  plant physics alone (Baseline A, one doStep):          {t['ratio_A']:8.1f} x")
    t_ref1, t_ref2 = t["reference_runs_s"]
    print(f"  (reference: best of 2 runs, {t_ref1:.2f} s and {t_ref2:.2f} s)")


def print_agreement(t: dict, rel_tol: float) -> bool:
    """Whether the FMUs agree with the reference and the two masters with each other."""
    rust, e_fmu, e_ref = t["rust"], t["E_net_fmu_dual"], t["E_net_reference_dual"]
    e_fmu_a, e_ref_a = t["E_net_fmu_A"], t["E_net_reference_A"]
    ok_fmu = abs(e_fmu / e_ref - 1) <= rel_tol and abs(e_fmu_a / e_ref_a - 1) <= rel_tol
    # The two masters drive the same FMUs with the same calls: bit-identical E_net.
    ok_rust = rust is None or rust["coupled_dual_E_net_J"] == e_fmu
    print()
    print(
        f"agreement of E_net with the reference within {rel_tol:g} relative: "
        f"{'yes' if ok_fmu else 'NO'} (dual {100 * (e_fmu / e_ref - 1):+.4f} %, "
        f"A {100 * (e_fmu_a / e_ref_a - 1):+.4f} %)"
    )
    if rust:
        print(
            f"FMPy and Rust masters give the same E_net bit for bit: {'yes' if ok_rust else 'NO'} "
            f"({e_fmu!r} J vs {rust['coupled_dual_E_net_J']!r} J)"
        )
    return ok_fmu and ok_rust


def _failed(code: int) -> str:
    return "" if code == 0 else f"   (FAILED, exit code {code})"


def bench_paper(t: dict) -> bool:
    print()
    print("-- python -m experiments paper (what make paper runs), 2 worker processes --")
    t["paper_s"], code, n_sims = time_paper()
    print(f"  wall time {t['paper_s']:6.1f} s for {n_sims} day simulations{_failed(code)}")
    return code == 0


def bench_year(t: dict) -> bool:
    print()
    print("-- one tracker year alone: 365 days at Greensboro, Rust year master, one run --")
    trackers = t["tracker_years_s"] = time_tracker_years()
    t_tracker = t["tracker_year_alone_s"] = max(trackers.values())
    per = ", ".join(f"{c} {secs:.1f} s" for c, secs in trackers.items())
    print(f"  one tracker year run alone: {t_tracker:.1f} s (target ≤ 20 s)   ({per}; the slower)")
    print()
    print("-- the year study: 365 days at Greensboro, Rust year master, 2 parallel runs --")
    t["year_three_strategies_s"], code3 = time_year("--no-diffuse-runs")
    print(
        f"  A, B and dual-mode (python -m experiments year --no-diffuse-runs): "
        f"{t['year_three_strategies_s']:6.1f} s{_failed(code3)}"
    )
    t["make_year_s"], code = time_year()
    print(
        f"  make year (the same plus the three runs without diffuse light):    "
        f"{t['make_year_s']:6.1f} s{_failed(code)}"
    )
    return not math.isnan(t_tracker) and code == 0 and code3 == 0


def bench_design(t: dict) -> bool:
    print()
    print("-- make design: both pvlib TMY3 files x 3 spacings, 31 FMU years, 2 parallel runs --")
    t["make_design_s"], code = time_study("design")
    print(f"  python -m experiments design: {t['make_design_s']:6.1f} s{_failed(code)}")
    return code == 0


def print_targets(t: dict, args) -> None:
    """Each figure against its performance target."""

    def row(what: str, figure: str, good: bool) -> None:
        print(f"  {what:<58} {figure}   {'met' if good else 'NOT MET'}")

    cores = os.cpu_count()
    t_over, t_fmu = t["fmpy_overhead_s"], t["fmu_dual_s"]
    print()
    print("-- against the performance targets (Python side) --")
    if t["rust"]:
        r = t["ratio_dual_rust"]
        row(">= 100 x faster than the Python reference (Rust master):", f"{r:7.1f} x", r >= 100)
    row(
        "FMPy run dominated by its own per-call overhead:",
        f"{100 * t_over / t_fmu:7.1f} %",
        t_over > t_fmu - t_over,
    )
    if args.paper:
        row(f"make paper <= 3 min on {cores} cores:", f"{t['paper_s']:7.1f} s", t["paper_s"] <= 180)
    if t["scaling"]:
        speedup = t["scaling"]["local_1_s"] / t["scaling"]["local_2_s"]
        row(
            "sweep >= 1.7 x faster on 2 workers than on 1 (local):",
            f"{speedup:7.2f} x",
            speedup >= 1.7,
        )
    if args.year:
        for what, k, limit in (
            ("one tracker year run alone <= 20 s:", "tracker_year_alone_s", 20),
            (f"three-strategy year <= 90 s on {cores} cores:", "year_three_strategies_s", 90),
            (f"make year <= 5 min on {cores} cores:", "make_year_s", 300),
        ):
            row(what, f"{t[k]:7.1f} s", t[k] <= limit)
    if args.design:
        row(
            f"make design <= 10 min on {cores} cores:",
            f"{t['make_design_s']:7.1f} s",
            t["make_design_s"] <= 600,
        )
