"""The options the day studies (``run``, ``paper``) share: parameter overrides, a scenario
file, the window and the back end."""

from __future__ import annotations

import math

from ..engine import interface
from ..engine.master import check_overrides, load_scenario, merge, parse_set, refuse_configured


def arguments(p) -> None:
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


def overrides_and_window(args) -> tuple[dict, float, float]:
    """The overrides (the command line's ``--set`` beat the scenario file's) checked
    against the descriptions, and the window (command line, scenario, the plant's
    DefaultExperiment)."""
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
