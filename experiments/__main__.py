"""Command line: ``python -m experiments {run,paper,bench,year,sites,design} [options]``.

Examples::

    python -m experiments run
    python -m experiments run --set plant.array.P=75 --set controller.K_p=1.0
    python -m experiments run --scenario my_day.toml --plant-step 1
    python -m experiments run --thermal --set thermal.cool.enabled=true
    python -m experiments run --thermal --weather 723170TYA.CSV
    python -m experiments paper
    python -m experiments paper --scheduler local:2 --resume paper.jsonl
    python -m experiments bench
    python -m experiments year --days 7
    python -m experiments sites
    python -m experiments design --spacing 0.725 0.3 --days 30
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from .engine import interface
from .engine.executor import check_scheduler, max_workers
from .engine.master import (
    Options,
    check_overrides,
    load_scenario,
    merge,
    parse_set,
    refuse_configured,
)


def _common_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FMU.NAME=VALUE",
        help="override a parameter, e.g. plant.array.P=75 or controller.K_p=1.0 (repeatable)",
    )
    p.add_argument(
        "--scenario", metavar="FILE", help="JSON or TOML scenario file (see master.load_scenario)"
    )
    p.add_argument(
        "--start",
        type=float,
        help="start time, s since local midnight (default: the plant FMU's DefaultExperiment)",
    )
    p.add_argument(
        "--stop", type=float, help="stop time (default: the plant FMU's DefaultExperiment)"
    )
    p.add_argument(
        "--backend",
        choices=("fmu", "reference"),
        default="fmu",
        help="simulate with the FMUs (default) or the Python reference model",
    )
    p.add_argument("--workers", type=int, help="worker processes (default 2)")
    _executor_args(p)


def _executor_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS|local:N",
        help="run the simulations on a Dask cluster: a scheduler's address, or local:N "
        "for a LocalCluster of N worker processes (default: --workers local processes)",
    )
    p.add_argument(
        "--resume",
        metavar="FILE",
        help="JSON-lines file of finished simulations: skip those in it, append new ones",
    )


def _overrides_and_window(args) -> tuple[dict, float, float]:
    scenario, window = load_scenario(args.scenario) if args.scenario else ({}, {})
    overrides = merge(scenario, parse_set(args.set))  # command line beats scenario file
    check_overrides(overrides)
    refuse_configured(overrides)
    start0, stop0, _ = interface.experiment("plant")
    start = args.start if args.start is not None else window.get("start", start0)
    stop = args.stop if args.stop is not None else window.get("stop", stop0)
    if not (math.isfinite(start) and math.isfinite(stop) and stop > start):
        # Every figure per unit of run time (the duty cycle) needs a run.
        raise ValueError(
            f"the window start = {start:g} s, stop = {stop:g} s: stop must be "
            f"after start, both finite"
        )
    return overrides, start, stop


def _workers(args, parser) -> int:
    """``--workers``, 2 if not given; at least 1 and at most what the machine runs."""
    n = 2 if args.workers is None else args.workers
    limit = max_workers()
    if not 1 <= n <= limit:
        parser.error(
            f"--workers {n}: must lie in [1, {limit}] ({limit // 2} CPUs here, "
            f"at most 2 processes each)"
        )
    return n


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m experiments",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = parser.add_subparsers(dest="command", required=True)
    p_run = sub.add_parser("run", help="co-simulate the design day for the three configurations")
    _common_args(p_run)
    p_run.add_argument(
        "--plant-step",
        type=float,
        help="plant doStep size inside each controller step (default: the "
        "plant's DefaultExperiment step)",
    )
    p_run.add_argument(
        "--thermal",
        action="store_true",
        help="couple BpvThermal (ambient 30 °C, 2 m/s unless --weather)",
    )
    p_run.add_argument(
        "--weather",
        metavar="FILE",
        help="couple BpvWeather reading FILE (TMY3, EPW or CSV), on the design day's date",
    )
    p_paper = sub.add_parser("paper", help="reproduce MODEL.md section 10 into results/paper/")
    _common_args(p_paper)
    p_paper.add_argument("--out", metavar="DIR", help="output directory (default results/paper)")
    p_bench = sub.add_parser("bench", help="time the Python reference against the FMUs")
    p_bench.add_argument("--rel-tol", type=float, default=1e-3, help="E_net agreement required")
    p_bench.add_argument("--json", metavar="FILE", help="also write the timings as JSON")
    p_bench.add_argument(
        "--rust-json",
        metavar="FILE",
        help="figures of the Rust bench (default target/bench/rust.json)",
    )
    p_bench.add_argument(
        "--paper",
        action="store_true",
        help="also time `python -m experiments paper` (about a minute)",
    )
    p_bench.add_argument(
        "--year",
        action="store_true",
        help="also time the year study (python -m experiments year, a few minutes)",
    )
    p_bench.add_argument(
        "--design",
        action="store_true",
        help="also time `python -m experiments design` (make design, several minutes)",
    )
    p_bench.add_argument("--repeat", type=int, default=5, help="best of N for the FMU timings")
    p_bench.add_argument(
        "--scaling",
        action="store_true",
        help="also time a 24-task sweep on 1 and 2 local workers and on local:1 vs local:2 (Dask)",
    )
    p_year = sub.add_parser(
        "year", help="A, B and dual-mode for a year on a weather file: results/year/"
    )
    p_year.add_argument(
        "--weather", metavar="FILE", help="TMY3, EPW or plain CSV (default: pvlib's 723170TYA.CSV)"
    )
    p_year.add_argument(
        "--strategies", default="A,B,dual", help="comma-separated subset of A,B,dual"
    )
    p_year.add_argument("--days", type=int, default=365, help="days from 1 January (default 365)")
    p_year.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FMU.NAME=VALUE",
        help="override a parameter (plant., controller., weather., thermal.)",
    )
    p_year.add_argument("--out", metavar="DIR", help="output directory (default results/year)")
    p_year.add_argument("--workers", type=int, default=2, help="parallel runs (default 2)")
    p_year.add_argument(
        "--no-diffuse-runs",
        action="store_true",
        help="skip the runs with dhi_in = 0 that measure the diffuse contribution",
    )
    p_year.add_argument("--thermal", action="store_true", help="also run with BpvThermal coupled")
    p_year.add_argument(
        "--cooling", action="store_true", help="with --thermal: thermal.cool.enabled=true"
    )
    _executor_args(p_year)
    p_sites = sub.add_parser("sites", help="the year at each weather file: results/sites/")
    p_sites.add_argument(
        "--weather",
        nargs="+",
        metavar="FILE",
        help="weather files (default: the TMY3 files pvlib ships)",
    )
    p_sites.add_argument("--days", type=int, default=365, help="days from 1 January (default 365)")
    p_sites.add_argument("--out", metavar="DIR", help="output directory (default results/sites)")
    p_sites.add_argument("--workers", type=int, default=2, help="parallel runs (default 2)")
    _executor_args(p_sites)
    p_design = sub.add_parser(
        "design",
        help="does tracking pay? ceiling, best fixed tilt, strategies "
        "and break-even per site and spacing: results/design/",
    )
    p_design.add_argument(
        "--weather",
        nargs="+",
        metavar="FILE",
        help="weather files (default: the TMY3 files pvlib ships)",
    )
    p_design.add_argument(
        "--spacing",
        nargs="+",
        type=float,
        metavar="D/P",
        help="tube diameter over pitch (default: 50/69, 0.5, 0.3)",
    )
    p_design.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FMU.NAME=VALUE",
        help="override a parameter (plant., controller., weather.)",
    )
    p_design.add_argument("--days", type=int, default=365, help="days from 1 January (default 365)")
    p_design.add_argument("--out", metavar="DIR", help="output directory (default results/design)")
    p_design.add_argument("--workers", type=int, default=2, help="parallel runs (default 2)")
    p_design.add_argument(
        "--report-only",
        action="store_true",
        help="make the summary, report and figure again from OUT/runs.json",
    )
    _executor_args(p_design)
    args = parser.parse_args(argv)

    if args.command == "year":
        from .studies import year

        return year.main(args)
    if args.command == "sites":
        from .studies import sites

        return sites.main(args)
    if args.command == "design":
        from .studies import design

        return design.main(args)
    if args.command == "bench":
        from . import bench

        return bench.main(
            args.rel_tol,
            args.json,
            args.rust_json,
            args.paper,
            args.repeat,
            scaling=args.scaling,
            year=args.year,
            design=args.design,
        )
    if args.scheduler is not None:
        try:
            check_scheduler(args.scheduler)
        except ValueError as e:
            parser.error(str(e))
    if args.command == "run" and (args.thermal or args.weather is not None):
        # The coupled runs go one after the other through this process's master.
        ignored = [
            o
            for o, given in (
                ("--scheduler", args.scheduler),
                ("--resume", args.resume),
                ("--workers", args.workers),
            )
            if given is not None
        ]
        if ignored:
            parser.error(
                f"run --thermal/--weather runs the three configurations in this process: "
                f"{', '.join(ignored)} would be ignored; leave "
                f"{'them' if len(ignored) > 1 else 'it'} out"
            )
        if args.weather is not None and not Path(args.weather).is_file():
            # A FIFO or device would block the reader; a missing file would fail later.
            what = "no such file" if not Path(args.weather).exists() else "not a regular file"
            parser.error(f"--weather {args.weather}: {what}")
    workers = _workers(args, parser)
    from .engine import sweep

    sweep.DEFAULTS.update(scheduler=args.scheduler, resume=args.resume)
    overrides, start, stop = _overrides_and_window(args)
    if args.command == "run":
        from .studies import design_day

        # The controller's natural step is the communication step; the plant may take smaller ones.
        comm = interface.experiment("controller")[2]
        plant_step = (
            args.plant_step if args.plant_step is not None else interface.experiment("plant")[2]
        )
        n_sub = round(comm / plant_step)
        if n_sub < 1 or abs(n_sub * plant_step - comm) > 1e-12 * comm:
            parser.error(f"--plant-step must divide the communication step {comm:g} s")
        design_day.main(
            overrides,
            Options(start, stop, comm, n_sub, True),
            args.backend,
            workers=workers,
            thermal=args.thermal,
            weather=args.weather,
        )
        return 0
    from .studies import paper

    out = Path(args.out) if args.out else paper.OUT
    paper.main(overrides, Options(start, stop), args.backend, workers, out=out)
    return 0


def cli(argv: list[str] | None = None) -> int:
    """``main`` with failed simulations as exit code 1 and their list on stderr, and a
    bad argument, file or parameter value as one line on stderr and exit code 2 (no
    traceback: the message names what to change)."""
    from fmpy.fmi1 import FMICallException

    from .engine.executor import StudyFailed
    from .engine.master import FmuError

    try:
        return main(argv)
    except StudyFailed as failed:
        print(f"\n{failed}", file=sys.stderr)
        return 1
    except (ValueError, KeyError, OSError, FmuError, FMICallException) as e:
        print(f"python -m experiments: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(cli())
