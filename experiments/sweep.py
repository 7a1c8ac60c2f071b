"""Running many day simulations: simulator back ends, a progress bar and a 2-worker pool.

A *task* is ``(key, config, overrides, options)``; a worker runs it and returns
``(key, Result)``.  Each worker process owns its FMU files (extracted once per worker)
and creates and frees its own FMU instances per run.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import sys
import tempfile
import time
from dataclasses import replace
from typing import Iterable

from . import reference
from .common import Result
from .master import FmuFiles, Options, run

# --------------------------------------------------------------------------- back ends


class FmuSimulator:
    """Runs configurations through FMPy on the packaged FMUs."""

    name = "fmu"

    def __init__(self, root: str | None = None):
        self.files = FmuFiles(root=root)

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
        return reference.simulate(config, overrides.get("plant"), overrides.get("controller"),
                                  start=opt.start, stop=opt.stop, comm_step=opt.comm_step,
                                  record=opt.record)

    def close(self) -> None:
        pass


def make_simulator(backend: str, root: str | None = None):
    """A simulator for ``backend`` ("fmu" or "reference"); FMUs extracted under ``root``."""
    if backend == "fmu":
        return FmuSimulator(root)
    if backend == "reference":
        return ReferenceSimulator()
    raise ValueError(f"unknown backend {backend!r}")


# --------------------------------------------------------------------------- progress bar

class Progress:
    """A minimal text progress bar on stderr: ``label [#####.....] 12/63 4.1 s``."""

    def __init__(self, total: int, label: str = "", width: int = 30, stream=sys.stderr):
        self.total, self.label, self.width, self.stream = total, label, width, stream
        self.done, self.t0 = 0, time.perf_counter()
        self._draw()

    def advance(self, n: int = 1) -> None:
        self.done += n
        self._draw()

    def _draw(self) -> None:
        filled = self.width * self.done // max(1, self.total)
        bar = "#" * filled + "." * (self.width - filled)
        elapsed = time.perf_counter() - self.t0
        end = "\n" if self.done >= self.total else ""
        self.stream.write(f"\r{self.label} [{bar}] {self.done}/{self.total} {elapsed:5.1f} s{end}")
        self.stream.flush()


# --------------------------------------------------------------------------- pool

_SIM = None   # the worker's simulator (one per process)


def _init_worker(backend: str, root: str) -> None:
    """Pool initializer: this worker's simulator, its FMUs extracted under root/<pid>."""
    global _SIM
    _SIM = make_simulator(backend, os.path.join(root, str(os.getpid())))


def _run_task(task) -> tuple:
    key, config, overrides, opt = task
    return key, _SIM.run(config, overrides, opt)


def run_tasks(tasks: list, backend: str = "fmu", workers: int = 2, label: str = "") -> dict:
    """Run tasks ``(key, config, overrides, Options)`` and return ``{key: Result}``.

    With ``workers > 1`` a process pool is used, each worker with its own simulator.
    The extracted FMUs of all workers live in one temporary directory, removed at the end.
    """
    progress = Progress(len(tasks), label)
    results = {}
    with tempfile.TemporaryDirectory(prefix="bpv-fmus-") as root:
        if workers <= 1 or len(tasks) <= 1:
            _init_worker(backend, root)
            for task in tasks:
                key, res = _run_task(task)
                results[key] = res
                progress.advance()
            return results
        # fork keeps start-up cheap (no re-import); each worker extracts its own copy.
        ctx = mp.get_context("fork" if os.name == "posix" else "spawn")
        pool = ctx.Pool(workers, initializer=_init_worker, initargs=(backend, root))
        try:
            for key, res in pool.imap_unordered(_run_task, tasks, chunksize=1):
                results[key] = res
                progress.advance()
            pool.close()
        except BaseException:
            pool.terminate()
            raise
        finally:
            pool.join()
    return results


def tasks_for_all(key, overrides: dict | None, opt: Options,
                  configs: Iterable[str] = ("A", "B", "dual")) -> list:
    """Tasks for several configurations with the same overrides; keys ``(key, config)``."""
    return [((key, c), c, overrides, opt) for c in configs]
