"""Running many day simulations: simulator back ends and ``run_tasks`` on the executor.

A *task* is ``(key, config, overrides, options)``; ``run_tasks`` runs a list of them
through :func:`experiments.engine.executor.execute` (local worker processes or a Dask cluster)
and returns ``{key: Result}``.  The FMUs are the study's files: each worker process
extracts them once and creates and frees its own FMU instances per run.  A worker sends
its Result back as plain data (:func:`encode_result`), which is also what a resume file
holds, so a result is bit-identical whichever executor ran it or whether it was resumed.
"""

from __future__ import annotations

import base64
import dataclasses
import functools
import io
import json
import multiprocessing.util
import shutil
import sys
import tempfile
import threading
from collections.abc import Iterable
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..common import CONTROLLER_FMU, PLANT_FMU, Result
from ..reference import model as reference
from .executor import StudyFailed, execute, stable_key
from .master import COUPLING_SSP, FmuFiles, Options, run
from .runner import Batch, Runs

# --------------------------------------------------------------------------- back ends


class FmuSimulator:
    """Runs configurations through FMPy on the packaged FMUs (or the given ones)."""

    name = "fmu"

    def __init__(
        self,
        root: str | None = None,
        plant: Path | str = PLANT_FMU,
        controller: Path | str = CONTROLLER_FMU,
        coupling: Path | str = COUPLING_SSP,
    ):
        self.files = FmuFiles(plant, controller, root=root, coupling=coupling)

    def run(self, config: str, overrides: dict | None, opt: Options) -> Result:
        if config == "A" and not opt.record:
            # The fixed mount has no input to couple: one doStep over the whole window
            # gives the same result (the plant substeps internally) at a fraction of
            # the Python overhead.
            opt = replace(opt, comm_step=opt.stop - opt.start, plant_substeps=1)
        return run(self.files, config, overrides, opt)

    def close(self) -> None:
        self.files.cleanup()


class ReferenceSimulator:
    """Runs configurations with the Python reference model (slow; for development)."""

    name = "reference"

    def run(self, config: str, overrides: dict | None, opt: Options) -> Result:
        overrides = overrides or {}
        # The reference model has neither weather nor thermal: refuse, do not ignore.
        extra = sorted(g for g in ("weather", "thermal") if overrides.get(g))
        if extra:
            raise ValueError(
                f"the reference backend has no {' or '.join(extra)} model: "
                f"{ {g: overrides[g] for g in extra} } cannot be honoured (use the FMU backend)"
            )
        return reference.simulate(
            config,
            overrides.get("plant"),
            overrides.get("controller"),
            start=opt.start,
            stop=opt.stop,
            comm_step=opt.comm_step,
            record=opt.record,
        )

    def close(self) -> None:
        pass


def make_simulator(backend: str, root: str | None = None, paths: dict | None = None):
    """A simulator for ``backend`` ("fmu" or "reference"); the FMUs (``paths["plant"]``,
    ``paths["controller"]``, default the packaged ones) extracted under ``root``."""
    if backend == "fmu":
        return FmuSimulator(root, **(paths or {}))
    if backend == "reference":
        return ReferenceSimulator()
    raise ValueError(f"unknown backend {backend!r}")


# --------------------------------------------------------------------------- results as data

_SCALARS = [
    f.name for f in dataclasses.fields(Result) if f.name not in ("config", "limits", "traj")
]


def encode_result(res: Result) -> dict:
    """A Result as JSON-serialisable data that decodes to the same bits: floats as JSON
    numbers (repr round-trips), trajectories as base64 of their float64 bytes."""
    return {
        "config": res.config,
        **{k: getattr(res, k) for k in _SCALARS},
        "limits": [float(x) for x in res.limits],
        "traj": {
            k: base64.b64encode(np.ascontiguousarray(v, dtype="<f8").tobytes()).decode()
            for k, v in res.traj.items()
        },
    }


def decode_result(data: dict) -> Result:
    traj = {
        k: np.frombuffer(base64.b64decode(v), dtype="<f8").astype(np.float64)
        for k, v in data["traj"].items()
    }
    return Result(
        config=data["config"],
        **{k: data[k] for k in _SCALARS},
        limits=tuple(data["limits"]),
        traj=traj,
    )


# --------------------------------------------------------------------------- worker side


class SimulationError(RuntimeError):
    """A simulation failed; the message has the FMU's own log lines."""


class _Router(io.TextIOBase):
    """sys.stdout while simulations run: FMPy prints the FMUs' log messages, and a thread
    that is running a simulation collects them instead of printing them."""

    def __init__(self, orig):
        self.orig, self.local = orig, threading.local()

    def write(self, text: str) -> int:
        buf = getattr(self.local, "buf", None)
        if buf is None:
            return self.orig.write(text)
        buf.append(text)
        return len(text)

    def flush(self) -> None:
        self.orig.flush()


_ROUTER_LOCK = threading.Lock()
_ROUTER: list = [None, 0]  # the router installed, the simulations using it


def _simulate_capturing(sim, config: str, overrides, opt: Options) -> Result:
    """``sim.run`` with the FMU's messages: attached to the error if it fails, passed on
    to stdout if it succeeds."""
    with _ROUTER_LOCK:
        if _ROUTER[1] == 0 or sys.stdout is not _ROUTER[0]:
            _ROUTER[0] = _Router(sys.stdout)
            sys.stdout = _ROUTER[0]
        _ROUTER[1] += 1
        router = _ROUTER[0]
    router.local.buf = []
    try:
        res = sim.run(config, overrides, opt)
    except Exception as exc:
        log = "".join(router.local.buf).strip().replace("\n", " | ")
        raise SimulationError(
            f"{type(exc).__name__}: {exc}" + (f"; FMU log: {log}" if log else "")
        ) from None
    finally:
        text = "".join(router.local.buf)
        router.local.buf = None
        with _ROUTER_LOCK:
            _ROUTER[1] -= 1
            if _ROUTER[1] == 0 and sys.stdout is router:
                sys.stdout = router.orig
    if text:
        sys.stdout.write(text)
    return res


_SIMS: dict = {}  # this process's simulators, by back end and FMU files


def _simulator(backend: str, paths: dict):
    """This worker's simulator for these files, made (FMUs extracted) on first use and
    removed when the process exits."""
    files = tuple(
        sorted(
            (n, str(p), Path(p).stat().st_mtime_ns, Path(p).stat().st_size)
            for n, p in paths.items()
        )
    )
    sim = _SIMS.get((backend, files))
    if sim is None:
        root = tempfile.mkdtemp(prefix="bpv-fmus-") if backend == "fmu" else None
        if root is not None:
            # Runs at exit of this process only (also for pool and Dask worker processes).
            multiprocessing.util.Finalize(
                None, shutil.rmtree, args=(root,), kwargs={"ignore_errors": True}, exitpriority=0
            )
        sim = make_simulator(backend, root, {k: Path(v) for k, v in paths.items()})
        _SIMS[(backend, files)] = sim
    return sim


def _run_task(backend: str, task, paths: dict) -> dict:
    _key, config, overrides, opt = task
    return encode_result(_simulate_capturing(_simulator(backend, paths), config, overrides, opt))


# --------------------------------------------------------------------------- studies


def run_tasks(
    tasks: list,
    backend: str = "fmu",
    workers: int = 2,
    label: str = "",
    scheduler: str | None = None,
    resume: Path | str | None = None,
) -> dict:
    """Run tasks ``(key, config, overrides, Options)`` and return ``{key: Result}``.

    ``workers`` local processes, or the Dask ``scheduler`` (``"local:N"`` or an address);
    ``resume``: a JSON-lines file of finished tasks to skip and to append to (see
    :mod:`experiments.engine.executor`).  Raises ``StudyFailed`` (results: ``{key: Result}`` of
    the tasks that succeeded) if some failed.
    """
    # The coupling SSP travels with the FMUs: a Dask worker has neither.
    files = (
        {"plant": PLANT_FMU, "controller": CONTROLLER_FMU, "coupling": COUPLING_SSP}
        if backend == "fmu"
        else {}
    )
    try:
        out = execute(
            functools.partial(_run_task, backend),
            tasks,
            files=files,
            workers=workers,
            scheduler=scheduler,
            label=label,
            resume=Path(resume) if resume else None,
            key=lambda task: stable_key((backend, task)),
        )
    except StudyFailed as failed:
        partial = {
            t[0]: decode_result(r)
            for t, r in zip(tasks, failed.results, strict=False)
            if r is not None
        }
        raise StudyFailed(failed.failed, partial, len(tasks)) from None
    return {t[0]: decode_result(r) for t, r in zip(tasks, out, strict=False)}


def _canonical(config: str, overrides: dict, opt: Options) -> tuple:
    return config, json.dumps(overrides, sort_keys=True), repr(opt)


def dedupe(tasks: list) -> tuple[list, dict]:
    """(unique tasks, {key: key of the unique task that gives its result})."""
    first, alias, unique = {}, {}, []
    for key, config, overrides, opt in tasks:
        c = _canonical(config, overrides, opt)
        if c not in first:
            first[c] = key
            unique.append((key, config, overrides, opt))
        alias[key] = first[c]
    return unique, alias


def expand(res: dict, alias: dict) -> dict:
    """Results under every key, also the aliased ones."""
    return {k: res[v] for k, v in alias.items()}


def run_unique(
    tasks: list,
    backend: str = "fmu",
    workers: int = 2,
    label: str = "",
    scheduler: str | None = None,
    resume: Path | str | None = None,
) -> tuple:
    """``run_tasks`` of the tasks with the runs asked for twice made once: ``({key: Result}``
    under every key, the number of simulations run)."""
    unique, alias = dedupe(tasks)
    res = run_tasks(unique, backend, workers, label, scheduler, resume)
    return expand(res, alias), len(unique)


def day_batch(tasks: list, backend: str = "fmu", label: str = "") -> Batch:
    """Day simulations ``(key, config, overrides, Options)`` as a study's batch: on the
    runner's executor settings, the runs asked for twice made once."""
    return Batch(label, tasks, functools.partial(_day_runs, backend))


def _day_runs(backend: str, tasks: list, runs: Runs, label: str) -> dict:
    res, n = run_unique(tasks, backend, runs.workers, label, runs.scheduler, runs.resume)
    runs.sims += n
    return res


def tasks_for_all(
    key, overrides: dict | None, opt: Options, configs: Iterable[str] = ("A", "B", "dual")
) -> list:
    """Tasks for several configurations with the same overrides; keys ``(key, config)``."""
    return [((key, c), c, overrides, opt) for c in configs]
