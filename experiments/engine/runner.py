"""The one runner of every study: ``plan`` -> ``tasks`` on the executor -> ``summarise``
-> ``report``.

A study is a :class:`Study`, a command of ``python -m experiments``:

* ``arguments(parser)``: its options;
* ``plan(args)``: the arguments checked and what the tasks need, read once (the weather,
  the site, the best fixed tilt); :class:`UsageError` for a bad argument;
* ``tasks(plan)``: a generator of :class:`Batch` es.  The results so far (``{key: result}``)
  are sent back into it after each batch, so a later batch may depend on an earlier one
  (the paper's crossings to verify, the design study's break-even check);
* ``summarise(plan, done)``: the results as the summary (plain data);
* ``report(plan, summary, done)``: the files and what is printed.

Every batch runs on :func:`experiments.engine.executor.execute` (one progress bar per
batch): day simulations through :func:`experiments.engine.sweep.day_batch`, runs of the
Rust year master through :func:`experiments.studies.year.master_batch`.  Wall times
change with every run: the runner writes them to ``run.log`` in the plan's ``out``
(not committed), never into the summary or the report.
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable, Generator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .executor import check_scheduler, max_workers


class UsageError(ValueError):
    """A bad command-line argument: the command line answers it with its usage line."""


@dataclass
class Runs:
    """The executor's settings from the command line, and what ran under them."""

    workers: int = 2
    scheduler: str | None = None
    resume: Path | None = None
    #: Simulations run (a task asked for twice in a batch counts once).
    sims: int = 0
    #: Seconds spent in the batches.
    wall_s: float = 0.0

    @classmethod
    def from_args(cls, args: argparse.Namespace) -> Runs:
        """``--workers`` (2 if not given, at least 1, at most what the machine runs),
        ``--scheduler`` and ``--resume``."""
        workers = getattr(args, "workers", None)
        n = 2 if workers is None else workers
        limit = max_workers()
        if not 1 <= n <= limit:
            raise UsageError(
                f"--workers {n}: must lie in [1, {limit}] ({limit // 2} CPUs here, "
                f"at most 2 processes each)"
            )
        scheduler = getattr(args, "scheduler", None)
        if scheduler is not None:
            try:
                check_scheduler(scheduler)
            except ValueError as e:
                raise UsageError(str(e)) from None
        resume = getattr(args, "resume", None)
        return cls(n, scheduler, Path(resume) if resume else None)


def executor_arguments(p: argparse.ArgumentParser) -> None:
    """``--scheduler`` and ``--resume``, which :meth:`Runs.from_args` reads."""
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


@dataclass(frozen=True)
class Batch:
    """Tasks of one kind, each a tuple that starts with its key (``(key, item)``, or a
    day run's ``(key, config, overrides, Options)``), and the function that runs them all
    on the executor: ``run(tasks, runs, label) -> {key: result}``."""

    label: str
    tasks: list
    run: Callable[[list, Runs, str], dict]


class Done(dict):
    """The results by key, with what ran: ``runs`` (simulations, seconds)."""

    def __init__(self, runs: Runs):
        super().__init__()
        self.runs = runs


@dataclass(frozen=True)
class Study:
    """A study's command and the four steps the runner drives."""

    name: str
    help: str
    arguments: Callable[[argparse.ArgumentParser], None]
    plan: Callable[[argparse.Namespace], Any]
    tasks: Callable[[Any], Generator[Batch, dict, None]]
    summarise: Callable[[Any, Done], Any]
    report: Callable[[Any, Any, Done], None]
    #: Per-task notes for ``run.log`` (a year run's own wall time), from the results.
    notes: Callable[[Done], str] | None = field(default=None)


def run(study: Study, args: argparse.Namespace) -> Any:
    """Plan, run every batch, summarise and report; returns the summary."""
    t0 = time.perf_counter()
    runs = Runs.from_args(args)
    plan = study.plan(args)
    done = Done(runs)
    batches = study.tasks(plan)
    batch = next(batches, None)
    while batch is not None:
        t = time.perf_counter()
        done.update(batch.run(batch.tasks, runs, batch.label))
        runs.wall_s += time.perf_counter() - t
        try:
            batch = batches.send(done)
        except StopIteration:
            batch = None
    summary = study.summarise(plan, done)
    study.report(plan, summary, done)
    out = getattr(plan, "out", None)
    if out is not None and runs.sims:
        Path(out).mkdir(parents=True, exist_ok=True)
        notes = study.notes(done) if study.notes else ""
        (Path(out) / "run.log").write_text(
            run_log(study.name, runs, time.perf_counter() - t0)
            + (f"; {notes}" if notes else "")
            + "\n"
        )
    return summary


def run_log(name: str, runs: Runs, wall: float) -> str:
    """The run's wall times and the machine's load: for ``run.log`` beside the results."""
    load = " ".join(f"{x:.1f}" for x in os.getloadavg())
    where = runs.scheduler or f"{runs.workers} local workers"
    return (
        f"{name}: wall time {wall:.0f} s, the {runs.sims} runs {runs.wall_s:.0f} s on "
        f"{where}, {os.cpu_count()} cores (load average at the end {load})"
    )
