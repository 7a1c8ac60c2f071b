"""One executor for every study: local worker processes or a Dask cluster.

``execute(fn, items, ...)`` runs ``fn(item, paths)`` for every item and returns the
results in item order, whichever executor ran them:

* ``scheduler=None``: a pool of ``workers`` local processes (fork), or this process
  alone for ``workers <= 1``, or with ``threads=True`` ``workers`` threads of this
  process (for tasks that are a subprocess each, as the Rust year master's runs);
* ``scheduler="local:N"``: a ``dask.distributed.LocalCluster`` of N single-threaded
  worker processes, started for the study and closed after it;
* any other string: the address of a running Dask scheduler (``Client(ADDRESS)``).

``files`` maps names to local files the tasks need (the FMUs).  The local executor passes
the original paths; on Dask the files' bytes are uploaded once per worker (a worker
plugin, which a worker that joins or restarts also runs) into a content-hashed cache
directory on the worker, so workers on other machines need no shared file system.  On
Dask the code of ``fn``'s package travels with the tasks as well (cloudpickle by value):
the workers need only the Python environment.

Faults: a worker process that dies costs only the tasks it was running, which run again
(Dask reschedules them; the local pool is rebuilt and they are resubmitted), up to
``retries`` times each.  A task that raises is recorded with its item and the exception's
message, the other tasks carry on, and at the end :class:`StudyFailed` is raised with
the failures and the partial results.  ``resume``: a JSON-lines file of finished tasks
``{"key", "files", "result"}``, appended as results arrive; tasks whose key is in it (for
the same files) are not run again.

Progress: one bar per study.  It counts one unit per task, or ``units(item)`` for each;
a task that runs in this process (threads, ``workers <= 1``) reports units as it goes
with :func:`report_progress` (a year run its days), elsewhere the bar moves when a
task's result arrives.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import importlib
import io
import json
import multiprocessing as mp
import os
import sys
import tempfile
import threading
import time
import uuid
import zipfile
from collections import deque
from collections.abc import Callable, Iterable
from concurrent.futures import (
    FIRST_COMPLETED,
    ProcessPoolExecutor,
    ThreadPoolExecutor,
    as_completed,
    wait,
)
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

#: How often a task is run again after its worker died (and, on Dask, after it raised).
RETRIES = 2


# --------------------------------------------------------------------------- progress bar


class Progress:
    """One text progress bar on stderr: ``label [#####.....] 12/63 4.1 s ETA 9 s``.

    It counts units: one per task, or what ``execute(units=...)`` gives each (a year run
    counts its days).  ``skipped`` units (tasks already done, from a resume file) count as
    done but not towards the rate the ETA is estimated from.  Safe to advance from several
    threads; redrawn when the percentage changes, so thousands of units cost nothing.
    """

    def __init__(
        self,
        total: int,
        label: str = "",
        width: int = 30,
        stream=None,
        skipped: int = 0,
        unit: str = "",
    ):
        # stderr as it is now, not as it was at import (pytest, for one, swaps it).
        stream = sys.stderr if stream is None else stream
        self.total, self.label, self.width, self.stream = total, label, width, stream
        self.skipped, self.unit = skipped, f" {unit}" if unit else ""
        self.done, self.t0 = skipped, time.perf_counter()
        self._lock = threading.Lock()
        self._shown = -1
        self._draw()

    def advance(self, n: int = 1) -> None:
        with self._lock:
            self.done += n
            pct = 100 * self.done // max(1, self.total)
            if pct != self._shown or self.done >= self.total:
                self._draw()

    def _draw(self) -> None:
        self._shown = 100 * self.done // max(1, self.total)
        filled = self.width * self.done // max(1, self.total)
        bar = "#" * filled + "." * (self.width - filled)
        elapsed = time.perf_counter() - self.t0
        ran = self.done - self.skipped
        eta = (
            f" ETA {elapsed / ran * (self.total - self.done):5.0f} s"
            if 0 < ran < self.total - self.skipped
            else ""
        )
        end = "\n" if self.done >= self.total else ""
        self.stream.write(
            f"\r{self.label} [{bar}] {self.done}/{self.total}{self.unit} {elapsed:5.1f} s{eta}{end}"
        )
        self.stream.flush()


# --------------------------------------------------------------------------- sub-task progress

#: (process, thread) -> the reporter of the task running there, while one runs in this
#: process (on threads, or ``workers <= 1``).
_reporters: dict[tuple[int, int], Callable[[int], None]] = {}


def report_progress(n: int = 1) -> None:
    """``n`` units of the running task done (a year run's days, as its master reports
    them).  Where the task runs in the study's process the bar moves now; in a worker
    process or on Dask this does nothing, and the bar moves by the task's units when its
    result arrives."""
    hook = _reporters.get((os.getpid(), threading.get_ident()))
    if hook is not None:
        hook(n)


def _reporting(fn, i: int, item, paths, report: Callable[[int, int], None]):
    """``fn(item, paths)`` with its progress reports going to ``report(i, n)``."""
    me = (os.getpid(), threading.get_ident())
    _reporters[me] = functools.partial(report, i)
    try:
        return fn(item, paths)
    finally:
        del _reporters[me]


# --------------------------------------------------------------------------- failures


@dataclasses.dataclass
class Failure:
    """A task that did not produce a result: its position, item and what went wrong."""

    index: int
    item: Any
    message: str

    def __str__(self) -> str:
        return f"task {self.index} {self.item!r}: {self.message}"


class StudyFailed(RuntimeError):
    """Some tasks failed; ``failed`` lists them, ``results`` holds every result in item
    order, None where the task failed (or, from ``sweep.run_tasks``, ``{key: Result}`` of
    the tasks that succeeded), ``total`` is the number of tasks."""

    def __init__(self, failed: list[Failure], results: Any, total: int | None = None):
        self.failed, self.results = failed, results
        self.total = total = len(results) if total is None else total
        lines = [f"{len(failed)} of {total} tasks failed:"] + [f"  {f}" for f in failed]
        super().__init__("\n".join(lines))


def _message(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}"


# --------------------------------------------------------------------------- keys, resume


def _jsonable(obj):
    """JSON for the things items are made of (dataclasses, paths, NumPy scalars)."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {"__" + type(obj).__name__: dataclasses.asdict(obj)}
    if isinstance(obj, Path):
        return str(obj)
    if hasattr(obj, "item"):  # NumPy scalar
        return obj.item()
    raise TypeError(f"cannot make a key from {obj!r} ({type(obj).__name__}); pass key=")


def stable_key(item) -> str:
    """A hash of the item's JSON: the same item gives the same key in every run."""
    text = json.dumps(item, sort_keys=True, default=_jsonable, allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _digest(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _files_digest(digests: dict[str, str]) -> str:
    return hashlib.sha256(json.dumps(digests, sort_keys=True).encode()).hexdigest()[:32]


def _read_resume(path: Path, files: str, report=None) -> dict[str, Any]:
    """Finished results by key. A line that is not a record ``{"key", "files",
    "result"}`` with a result (a torn last line of a run killed mid-write, a list, a
    null result) is skipped, and its task runs again; ``report(message)`` hears about
    each but a torn last line (default: stderr)."""
    if report is None:

        def report(message):
            print(message, file=sys.stderr)

    done = {}
    if not path.is_file():
        return done
    lines = path.read_text(errors="replace").splitlines()
    for n, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            rec = json.loads(line)
        except json.JSONDecodeError:
            if n < len(lines):
                report(f"resume file {path}, line {n}: not JSON; skipped (its task runs again)")
            continue
        if not (
            isinstance(rec, dict)
            and {"key", "files", "result"} <= rec.keys()
            and rec["result"] is not None
        ):
            report(
                f"resume file {path}, line {n}: not a record with key, files and a result "
                f"({line[:60]!r}); skipped (its task runs again)"
            )
            continue
        if rec["files"] == files:
            done[json.dumps(rec["key"])] = rec["result"]
    return done


def _open_log(path: Path):
    """The resume file for appending, after ending a torn last line."""
    torn = path.is_file() and path.stat().st_size > 0 and not path.read_bytes().endswith(b"\n")
    log = open(path, "a")
    if torn:
        log.write("\n")
    return log


# --------------------------------------------------------------------------- execute


def execute(
    fn: Callable,
    items: Iterable,
    *,
    files: dict[str, Path] | None = None,
    workers: int = 2,
    scheduler: str | None = None,
    label: str = "",
    resume: Path | None = None,
    key: Callable | None = None,
    retries: int = RETRIES,
    threads: bool = False,
    units: Callable | None = None,
    unit: str = "",
) -> list:
    """Run ``fn(item, paths)`` for every item; the results in item order.

    ``paths`` maps each name of ``files`` to a path readable by the worker.  ``fn`` must
    be picklable (a module-level function or a ``functools.partial`` of one).  With
    ``resume`` the results must be JSON-serialisable (tuples come back as lists).
    Raises :class:`StudyFailed` if any task failed, after all the others have finished.

    ``threads``: without a scheduler, run the tasks on ``workers`` threads of this process
    instead of worker processes; for tasks that are a subprocess each (the Rust year
    master), where a thread costs nothing and their progress reaches the bar live.
    ``units(item)``: how many units the bar counts for a task (default 1), which the task
    reports as it goes with :func:`report_progress`; ``unit`` names them on the bar ("days").
    """
    items = list(items)
    if scheduler is not None and scheduler.startswith("local:"):
        _local_workers(scheduler)
    files = {name: Path(p) for name, p in (files or {}).items()}
    for name, p in files.items():
        if not p.is_file():
            raise FileNotFoundError(f"file {name!r} not found: {p}")
    digests = {name: _digest(p) for name, p in files.items()}
    files_id = _files_digest(digests)
    keys = [json.dumps(key(it) if key else stable_key(it)) for it in items]
    results: list = [None] * len(items)
    ok = [False] * len(items)

    done = _read_resume(Path(resume), files_id) if resume else {}
    for i, k in enumerate(keys):
        if k in done:
            results[i], ok[i] = done[k], True
    todo = [(i, items[i]) for i in range(len(items)) if not ok[i]]
    size = [int(units(it)) if units else 1 for it in items]
    skipped = sum(size[i] for i in range(len(items)) if ok[i])
    progress = Progress(sum(size), label, skipped=skipped, unit=unit)
    reported = [0] * len(items)
    failed: list[Failure] = []
    log = _open_log(Path(resume)) if resume else None

    def report(i: int, n: int) -> None:
        n = min(n, size[i] - reported[i])  # never past the task's share
        if n > 0:
            reported[i] += n
            progress.advance(n)

    def finish(i: int) -> None:
        progress.advance(size[i] - reported[i])
        reported[i] = size[i]

    def on_result(i: int, res) -> None:
        results[i], ok[i] = res, True
        if log is not None:
            log.write(
                json.dumps(
                    {"key": json.loads(keys[i]), "files": files_id, "result": res}, allow_nan=True
                )
                + "\n"
            )
            log.flush()
        finish(i)

    def on_failure(i: int, message: str) -> None:
        failed.append(Failure(i, items[i], message))
        finish(i)

    try:
        if not todo:
            pass
        elif scheduler is None and (threads or workers <= 1 or len(todo) <= 1):
            _run_here(fn, todo, files, workers, report, on_result, on_failure)
        elif scheduler is None:
            _run_local(fn, todo, files, workers, retries, on_result, on_failure)
        else:
            _run_dask(fn, todo, files, digests, scheduler, label, retries, on_result, on_failure)
    finally:
        if log is not None:
            log.close()
    if failed:
        failed.sort(key=lambda f: f.index)
        raise StudyFailed(failed, results)
    return results


# --------------------------------------------------------------------------- local pool


def _run_here(fn, todo, files, workers, report, on_result, on_failure) -> None:
    """The tasks in this process: one after the other, or on ``workers`` threads."""
    paths = dict(files)

    def one(i, item):
        try:
            res = _reporting(fn, i, item, paths, report)
        except Exception as exc:
            return i, False, _message(exc)
        return i, True, res

    if workers <= 1 or len(todo) <= 1:
        outcomes = (one(i, item) for i, item in todo)
        for i, good, res in outcomes:
            (on_result if good else on_failure)(i, res)
        return
    with ThreadPoolExecutor(max_workers=workers) as pool:
        for fut in as_completed([pool.submit(one, i, item) for i, item in todo]):
            i, good, res = fut.result()
            (on_result if good else on_failure)(i, res)


def _run_local(fn, todo, files, workers, retries, on_result, on_failure) -> None:
    paths = dict(files)
    # fork keeps start-up cheap (no re-import).  When a worker dies, every future still
    # pending fails with BrokenProcessPool, and the pool cannot say whose task killed it:
    # the tasks that were in flight together become suspects and run again one at a
    # time, and a death is charged to a task only when it was running alone, so a task
    # that kills its worker every time fails after its retries and its neighbours do not.
    ctx = mp.get_context("fork" if os.name == "posix" else "spawn")
    pending = deque(todo)
    attempts: dict[int, int] = {}
    suspects: set[int] = set()

    def may_submit(inflight: dict) -> bool:
        if not inflight:
            return True
        alone = pending[0][0] in suspects or any(j in suspects for j, _ in inflight.values())
        return len(inflight) < workers and not alone

    while pending:
        pool = ProcessPoolExecutor(min(workers, len(pending)), mp_context=ctx)
        inflight: dict = {}
        solo = None  # whether the task that broke this pool was running alone
        broken = False  # the pool refused a task: a worker died (maybe an idle one)
        try:
            while (pending and solo is None and not broken) or inflight:
                while pending and solo is None and not broken and may_submit(inflight):
                    i, item = pending.popleft()
                    try:
                        inflight[pool.submit(fn, item, paths)] = (i, item)
                    except BrokenProcessPool:
                        # Not run, so not a suspect; the tasks in flight report the
                        # death below, and the rest go to a fresh pool.
                        pending.appendleft((i, item))
                        broken = True
                if not inflight:
                    break
                running = len(inflight)
                finished, _ = wait(inflight, return_when=FIRST_COMPLETED)
                for fut in finished:
                    i, item = inflight.pop(fut)
                    try:
                        res = fut.result()
                    except BrokenProcessPool:
                        solo = running == 1 if solo is None else solo
                        if not solo:
                            suspects.add(i)
                            pending.appendleft((i, item))
                            continue
                        attempts[i] = attempts.get(i, 0) + 1
                        if attempts[i] > retries:
                            suspects.discard(i)
                            on_failure(i, f"the worker process died {attempts[i]} times running it")
                        else:
                            pending.appendleft((i, item))
                    except Exception as exc:
                        suspects.discard(i)
                        on_failure(i, _message(exc))
                    else:
                        suspects.discard(i)
                        on_result(i, res)
        except BaseException:
            _terminate(pool)
            raise
        pool.shutdown(wait=True)


def _terminate(pool: ProcessPoolExecutor) -> None:
    """Stop the workers now (Ctrl-C): shutdown() alone would wait for running tasks."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        if p.is_alive():
            p.terminate()


# --------------------------------------------------------------------------- Dask


def cache_dir() -> Path:
    """Where a worker keeps the uploaded files, one subdirectory per content hash."""
    return Path(tempfile.gettempdir()) / "bpv-executor-files"


class _StudyPlugin:
    """Worker plugin, run on every worker (also ones that join or restart later): writes
    the study's files, and the zipped code of the package that ``fn`` comes from, into
    the worker's cache, and puts that code first on the worker's ``sys.path``.  Files are
    written to a temporary name and renamed, so workers sharing a machine never see a
    partial one."""

    def __init__(self, blobs: dict[str, tuple[str, str, bytes]], package: str | None):
        self.blobs = blobs  # name -> (sha256, file name, bytes); "" is the code zip
        self.package = package

    def setup(self, worker=None) -> None:
        for sha, fname, data in self.blobs.values():
            target = cache_dir() / sha / fname
            if target.is_file():
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            tmp = target.with_name(f".{fname}.{os.getpid()}.{uuid.uuid4().hex}")
            tmp.write_bytes(data)
            os.replace(tmp, target)
        if "" in self.blobs:
            sha, fname, _ = self.blobs[""]
            code = str(cache_dir() / sha / fname)
            if code not in sys.path:
                # A long-lived worker may hold another version of the package: drop it.
                for name in [
                    m for m in sys.modules if m == self.package or m.startswith(self.package + ".")
                ]:
                    del sys.modules[name]
                sys.path.insert(0, code)
                importlib.invalidate_caches()

    def teardown(self, worker=None) -> None:
        pass


def _dask_task(fn, manifest: dict[str, tuple[str, str]], item):
    """Runs on a worker: the item with the cached copies of the study's files."""
    paths = {name: cache_dir() / sha / fname for name, (sha, fname) in manifest.items()}
    for name, p in paths.items():
        if not p.is_file():
            raise FileNotFoundError(f"file {name!r} was not uploaded to this worker ({p})")
    return fn(item, paths)


class _Call:
    """Unpickling this calls ``fn(*args)``.  A task is submitted as ``pickle.loads`` of
    these bytes: the scheduler, which unpickles task graphs, then sees only a standard
    library function and bytes, and needs none of the study's code."""

    def __init__(self, fn, *args):
        self.fn, self.args = fn, args

    def __reduce__(self):
        return self.fn, self.args


def _package_zip(fn) -> tuple[str, bytes] | None:
    """(name, zip bytes) of the package ``fn`` comes from, unless it is installed (then the
    workers have it too).  Reproducible: the same sources give the same bytes."""
    top = getattr(fn, "func", fn).__module__.split(".")[0]
    module = sys.modules.get(top)
    path = getattr(module, "__path__", None)
    if not path or "-packages" in str(path[0]):
        return None
    root = Path(path[0])
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        for f in sorted(root.rglob("*.py")):
            if "__pycache__" not in f.parts:
                info = zipfile.ZipInfo(
                    f"{top}/{f.relative_to(root).as_posix()}", (1980, 1, 1, 0, 0, 0)
                )
                z.writestr(info, f.read_bytes(), zipfile.ZIP_DEFLATED)
    return top, buf.getvalue()


def max_workers() -> int:
    """The most worker processes a study may start here: two per CPU this process may
    use (more only queue for the same cores, each with its own memory)."""
    try:
        cpus = len(os.sched_getaffinity(0))
    except AttributeError:
        cpus = os.cpu_count() or 1
    return 2 * max(1, cpus)


def _local_workers(scheduler: str) -> int:
    """N of ``local:N``, at least 1 and at most :func:`max_workers`."""
    n = scheduler.partition(":")[2]
    if not n.isdigit() or int(n) < 1:
        raise ValueError(f"scheduler: local:N needs a number of workers N >= 1, got {scheduler!r}")
    if int(n) > max_workers():
        raise ValueError(
            f"scheduler {scheduler!r}: at most {max_workers()} local workers on this "
            f"machine ({max_workers() // 2} CPUs, 2 processes each)"
        )
    return int(n)


def check_scheduler(scheduler: str) -> None:
    """Refuse a ``--scheduler`` value that cannot work, before anything runs."""
    if scheduler.startswith("local:"):
        _local_workers(scheduler)
    elif not scheduler.strip():
        raise ValueError("scheduler: empty address")


#: How long connecting to a Dask scheduler may take, s.
CONNECT_TIMEOUT = 30.0


def connect(address: str, timeout: float = CONNECT_TIMEOUT):
    """A ``distributed.Client`` of the scheduler at ``address``, or a clear error after
    ``timeout`` s. Dask's own connect timeout does not cover a peer that accepts the
    connection and never answers the handshake, so the connection is made in a thread
    and waited for here."""
    import threading

    from distributed import Client

    box: dict = {}

    def attempt():
        try:
            box["client"] = Client(address, timeout=timeout)
        except BaseException as exc:  # handed to the caller
            box["error"] = exc

    t = threading.Thread(target=attempt, name=f"connect {address}", daemon=True)
    t.start()
    t.join(timeout + 5.0)
    if t.is_alive():
        raise TimeoutError(
            f"scheduler {address}: no answer within {timeout:g} s (the port accepts "
            f"connections but nothing there speaks Dask's protocol?); check the "
            f"address"
        )
    if "error" in box:
        raise ConnectionError(f"scheduler {address}: {_message(box['error'])}") from box["error"]
    return box["client"]


def local_cluster(n: int):
    """A LocalCluster of ``n`` single-threaded worker processes whose scheduler gives each
    worker one task at a time (not Dask's default of a little more): a worker that dies
    then takes only the task it was running with it, and a task that kills its worker
    every time is the only one that ends as KilledWorker."""
    import logging

    import dask
    from distributed import LocalCluster

    with dask.config.set({"distributed.scheduler.worker-saturation": 1.0}):
        return LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        )


def _run_dask(fn, todo, files, digests, scheduler, label, retries, on_result, on_failure) -> None:
    import pickle

    import cloudpickle
    from distributed import Client, as_completed
    from distributed.diagnostics.plugin import WorkerPlugin

    # The plugin travels by value: the workers do not have this module before it runs.
    cloudpickle.register_pickle_by_value(sys.modules[__name__])

    class StudyPlugin(_StudyPlugin, WorkerPlugin):
        pass

    cluster = None
    if scheduler.startswith("local:"):
        cluster = local_cluster(_local_workers(scheduler))
        client = Client(cluster)
    else:
        client = connect(scheduler)
    futures = []
    try:
        blobs = {name: (digests[name], p.name, p.read_bytes()) for name, p in files.items()}
        manifest = {name: (sha, fname) for name, (sha, fname, _) in blobs.items()}
        code = _package_zip(fn)
        if code is not None:
            blobs[""] = (hashlib.sha256(code[1]).hexdigest(), f"{code[0]}.zip", code[1])
        if blobs:
            plugin_id = _files_digest({k: v[0] for k, v in blobs.items()})
            client.register_plugin(
                StudyPlugin(blobs, code and code[0]), name=f"bpv-study-{plugin_id}"
            )
        run_id = uuid.uuid4().hex[:8]
        slot = {}
        for i, item in todo:
            payload = pickle.dumps(_Call(_dask_task, fn, manifest, item))
            fut = client.submit(
                pickle.loads,
                payload,
                key=f"{label or 'task'}-{run_id}-{i}",
                pure=False,
                retries=retries,
            )
            slot[fut.key] = (i, item)
            futures.append(fut)
        # A result held by a worker that dies before it is gathered is lost; the scheduler
        # computes it again, so wait for it again (a bounded number of times).
        lost: dict[int, int] = {}
        pending = as_completed(futures)
        for fut in pending:
            i, _ = slot[fut.key]
            if fut.status == "error":
                on_failure(i, _message(fut.exception()))
            else:
                try:
                    res = fut.result() if fut.status == "finished" else None
                except Exception:
                    res = None
                if fut.status == "error":
                    on_failure(i, _message(fut.exception()))
                elif res is None and fut.status != "finished":
                    lost[i] = lost.get(i, 0) + 1
                    if lost[i] <= retries + 1:
                        pending.add(fut)
                        continue
                    on_failure(i, f"the result was lost {lost[i]} times with its worker")
                else:
                    on_result(i, res)
            fut.release()
    except BaseException:
        client.cancel(futures)
        raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
