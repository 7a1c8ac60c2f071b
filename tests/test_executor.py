"""The study executor (experiments.engine.executor) on local processes and on Dask.

Six one-hour day simulations (recorded) through the local pool and through a Dask
LocalCluster give the same bits; a worker killed mid-study costs only its tasks; a task
with an out-of-range FMU parameter is reported with its parameters and the FMU's message
while the others complete; a resumed study runs only the tasks missing from its file.
"""

from __future__ import annotations

import functools
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from experiments.common import REPO
from experiments.engine import executor, sweep
from experiments.engine.executor import StudyFailed, cache_dir, execute
from experiments.engine.master import Options

# Every field given: Dask workers import this module to run its task functions, and a
# default would read the FMU's description from a path of this checkout.
WINDOW = Options(start=43200.0, stop=46800.0, comm_step=1.0, plant_substeps=1, record=True)
TASKS = [
    ((c, p), c, {"plant": {"array.P": p}}, WINDOW)
    for c in ("B", "dual")
    for p in (63.0, 70.0, 75.0)
]


def bits(res) -> dict:
    """Every field of a Result as bytes (floats bit for bit, NaN included)."""
    out = {}
    for name, value in vars(res).items():
        if name == "traj":
            out.update(
                {f"traj.{k}": np.asarray(v, dtype=np.float64).tobytes() for k, v in value.items()}
            )
        elif isinstance(value, str):
            out[name] = value.encode()
        else:
            out[name] = np.asarray(value, dtype=np.float64).tobytes() + repr(type(value)).encode()
    return out


def assert_same(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for k in a:
        ba, bb = bits(a[k]), bits(b[k])
        assert ba.keys() == bb.keys(), k
        diff = [f for f in ba if ba[f] != bb[f]]
        assert not diff, f"{k}: fields differ: {diff}"


@pytest.fixture(scope="module")
def files(plant_fmu, controller_fmu):
    return {"plant": plant_fmu, "controller": controller_fmu}


@pytest.fixture(scope="module")
def local(plant_fmu, controller_fmu):
    """The six tasks on the local pool (two worker processes)."""
    return sweep.run_tasks(TASKS, workers=2, label="local pool")


@pytest.fixture(scope="module")
def cluster():
    """A LocalCluster shared by the fault and failure tests (its address is what a
    remote cluster's would be: execute connects with Client(ADDRESS))."""
    with executor.local_cluster(2) as c:
        yield c


def test_local_pool_matches_one_process(local, fmu_files):
    """The pool's results (sent back as data) equal a run in this process."""
    key, config, overrides, opt = TASKS[4]
    direct = sweep.FmuSimulator(plant=fmu_files.plant.path, controller=fmu_files.controller.path)
    try:
        here = direct.run(config, overrides, opt)
    finally:
        direct.close()
    assert len(here.traj["time"]) == 3601
    assert_same({key: here}, {key: local[key]})


def test_dask_local_cluster_is_bit_identical(local):
    dask = sweep.run_tasks(TASKS, workers=2, label="local:2", scheduler="local:2")
    assert_same(local, dask)


#: Python as on a machine that has the environment but not this repository: the editable
#: install (`make venv`) is left out of the site set-up. `-S` is inherited by the processes
#: Dask spawns, which take their sys.path from their parent.
WITHOUT_REPO = (
    "import site, sys; site.main(); "
    "sys.meta_path[:] = [f for f in sys.meta_path "
    "if not getattr(f, '__module__', '').startswith('__editable__')]; "
)


def test_workers_need_only_the_python_environment(tmp_path, local):
    """A cluster started elsewhere (`dask scheduler`, `dask worker`) whose processes cannot
    import this repository: the code and the FMUs reach the workers with the study."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    check = subprocess.run(
        [sys.executable, "-S", "-c", WITHOUT_REPO + "import experiments"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
    )
    assert check.returncode != 0, "the workers' environment should not see the repository"
    info = tmp_path / "scheduler.json"
    run_dask = "import runpy; sys.argv[0] = 'dask'; runpy.run_module('dask', run_name='__main__')"
    dask = [sys.executable, "-S", "-c", WITHOUT_REPO + run_dask]
    procs = [
        subprocess.Popen(
            dask
            + [
                "scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--no-dashboard",
                "--scheduler-file",
                str(info),
            ],
            cwd=tmp_path,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    ]
    try:
        deadline = time.monotonic() + 60
        while not info.is_file() and time.monotonic() < deadline:
            time.sleep(0.1)
        procs.append(
            subprocess.Popen(
                dask
                + [
                    "worker",
                    "--scheduler-file",
                    str(info),
                    "--nworkers",
                    "1",
                    "--nthreads",
                    "1",
                    "--no-dashboard",
                ],
                cwd=tmp_path,
                env=env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        )
        address = json.loads(info.read_text())["address"]
        from distributed import Client

        with Client(address, timeout=60) as client:
            client.wait_for_workers(1, timeout=60)
        remote = sweep.run_tasks(TASKS[2:4], label="remote", scheduler=address)
    finally:
        for proc in reversed(procs):
            proc.terminate()
            proc.wait(timeout=30)
    assert_same({t[0]: local[t[0]] for t in TASKS[2:4]}, remote)


def which_simulator(item, paths):
    """(worker pid, the worker's simulator and the directory its FMUs were extracted to)."""
    sim = sweep._simulator("fmu", paths)
    return [os.getpid(), id(sim), str(sim.files.plant.dir), str(paths["plant"])]


@pytest.mark.parametrize("where", ["local pool", "dask"])
def test_fmus_extracted_once_per_worker(where, files, cluster):
    scheduler = cluster.scheduler_address if where == "dask" else None
    out = execute(which_simulator, range(8), files=files, workers=2, scheduler=scheduler)
    per_pid = {}
    for pid, sim, extracted, _ in out:
        per_pid.setdefault(pid, set()).add((sim, extracted))
    assert all(len(v) == 1 for v in per_pid.values()), per_pid
    # Dask workers read uploaded copies (content-hashed), never the client's path.
    expected = (
        cache_dir() / executor._digest(files["plant"]) / "BpvPlant.fmu"
        if where == "dask"
        else files["plant"]
    )
    assert {plant for *_, plant in out} == {str(expected)}


# --------------------------------------------------------------------------- faults


def slow_task(item, paths, log: str):
    """The sweep's task, logged (pid, index) when it starts and slowed down so that a
    worker can be killed while it runs one."""
    with open(log, "a") as f:
        f.write(f"{os.getpid()} {item[0][0]}-{item[0][1]}\n")
    out = sweep._run_task("fmu", item, paths)
    time.sleep(0.4)
    return out


def kill_a_busy_worker(resume: Path, log: Path, killed: list) -> None:
    """Once the first result is in the resume file and a worker has started its next task
    (two workers: the third start), SIGKILL the worker running the latest task started."""
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        done = resume.read_text().count("\n") if resume.is_file() else 0
        starts = log.read_text().splitlines()
        if done >= 1 and len(starts) >= 3:
            pid, task = starts[-1].split()
            killed.append((int(pid), task, done))
            os.kill(int(pid), signal.SIGKILL)
            return
        time.sleep(0.01)


def run_with_a_kill(tmp_path, files, scheduler):
    resume, log, killed = tmp_path / "done.jsonl", tmp_path / "started.log", []
    log.touch()
    killer = threading.Thread(target=kill_a_busy_worker, args=(resume, log, killed))
    killer.start()
    try:
        out = execute(
            functools.partial(slow_task, log=str(log)),
            TASKS,
            files=files,
            workers=2,
            scheduler=scheduler,
            label="with a kill",
            resume=resume,
            key=lambda task: ("fmu", task[0]),
        )
    finally:
        killer.join()
    assert killed and killed[0][2] < len(TASKS), "no worker was killed mid-study"
    starts = [line.split()[1] for line in log.read_text().splitlines()]
    assert starts.count(killed[0][1]) >= 2, f"the killed worker's task {killed[0][1]} was not rerun"
    return {t[0]: sweep.decode_result(r) for t, r in zip(TASKS, out, strict=False)}


def test_dask_survives_a_killed_worker(tmp_path, files, cluster, local):
    assert_same(local, run_with_a_kill(tmp_path, files, cluster.scheduler_address))


def test_local_pool_survives_a_killed_worker(tmp_path, files, local):
    assert_same(local, run_with_a_kill(tmp_path, files, None))


# --------------------------------------------------------------------------- failures


@pytest.mark.parametrize("where", ["local pool", "dask"])
def test_invalid_task_is_reported_and_the_others_complete(where, cluster, local):
    bad = (("bad", -5.0), "dual", {"plant": {"array.P": -5.0}}, WINDOW)
    tasks = TASKS[:2] + [bad] + TASKS[2:3]
    scheduler = cluster.scheduler_address if where == "dask" else None
    with pytest.raises(StudyFailed) as err:
        sweep.run_tasks(tasks, workers=2, label=where, scheduler=scheduler)
    failed = err.value.failed
    assert [f.index for f in failed] == [2]
    assert failed[0].item == bad
    # The parameters, and the FMU's own message (not only FMPy's status code).
    assert "'array.P': -5.0" in str(err.value)
    assert "refused array.P = -5: must exceed 0" in failed[0].message
    assert set(err.value.results) == {t[0] for t in TASKS[:3]}
    assert_same(err.value.results, {t[0]: local[t[0]] for t in TASKS[:3]})


def crash_on_negative(item, paths):
    """A task whose worker process dies every time it runs item < 0."""
    if item < 0:
        os.kill(os.getpid(), signal.SIGKILL)
    time.sleep(0.05)
    return item * 2


@pytest.mark.parametrize("where", ["local pool", "dask"])
def test_task_that_always_kills_its_worker_is_reported(where, request):
    """Given up on after the retries (Dask: its allowed failures); the others complete."""
    scheduler = request.getfixturevalue("cluster").scheduler_address if where == "dask" else None
    with pytest.raises(StudyFailed) as err:
        execute(crash_on_negative, [1, 2, -3, 4, 5], workers=2, retries=2, scheduler=scheduler)
    assert [(f.index, f.item) for f in err.value.failed] == [(2, -3)]
    message = err.value.failed[0].message
    assert (
        "worker process died 3 times" in message
        if where == "local pool"
        else message.startswith("KilledWorker")
    ), message
    assert err.value.results == [2, 4, None, 8, 10]


def test_cli_exits_non_zero_naming_the_failed_tasks(plant_fmu, controller_fmu):
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "experiments",
            "run",
            "--set",
            "plant.array.P=-5",
            "--start",
            "43200",
            "--stop",
            "43260",
            "--workers",
            "1",
        ],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "PYTHONPATH": str(REPO)},
    )
    assert proc.returncode == 1, proc.stderr
    assert "3 of 3 tasks failed" in proc.stderr
    for config in ("A", "B", "dual"):
        assert f"('day', '{config}')" in proc.stderr
    assert "must exceed 0" in proc.stderr


# --------------------------------------------------------------------------- resume


class Interrupted(BaseException):
    """Stands for Ctrl-C: not an Exception, so the executor does not catch it."""


def counted_task(item, paths, calls: str, stop_after: int | None = None):
    """The sweep's task, counting its calls; raises Interrupted instead of the call
    number ``stop_after + 1``."""
    with open(calls, "a") as f:
        f.write(f"{item[0][0]}-{item[0][1]}\n")
    n = Path(calls).read_text().count("\n")
    if stop_after is not None and n > stop_after:
        raise Interrupted
    return sweep._run_task("fmu", item, paths)


def test_resume_runs_only_the_missing_tasks(tmp_path, files, local):
    resume, calls = tmp_path / "done.jsonl", tmp_path / "calls.txt"
    key = sweep.stable_key
    with pytest.raises(Interrupted):
        execute(
            functools.partial(counted_task, calls=str(calls), stop_after=4),
            TASKS,
            files=files,
            workers=1,
            resume=resume,
            key=key,
        )
    assert len(resume.read_text().splitlines()) == 4
    with resume.open("a") as f:
        f.write('{"key": "torn')  # a run killed while writing its last record
    calls.unlink()
    out = execute(
        functools.partial(counted_task, calls=str(calls)),
        TASKS,
        files=files,
        workers=1,
        resume=resume,
        key=key,
    )
    assert calls.read_text().split() == [f"{t[0][0]}-{t[0][1]}" for t in TASKS[4:]]
    assert_same(local, {t[0]: sweep.decode_result(r) for t, r in zip(TASKS, out, strict=False)})
    # A third run has nothing left to do.
    calls.unlink()
    execute(
        functools.partial(counted_task, calls=str(calls)),
        TASKS,
        files=files,
        workers=1,
        resume=resume,
        key=key,
    )
    assert not calls.exists()


def reporting_task(item, paths):
    """Reports its units one at a time (one more than it has: the bar must not overrun)."""
    for _ in range(item["units"] + 1):
        executor.report_progress(1)
        time.sleep(0.01)
    return [threading.current_thread().name, os.getpid(), item["units"]]


@pytest.mark.parametrize("threads", [True, False])
def test_units_reported_as_tasks_go_fill_one_bar(threads, capfd):
    """Threads (tasks that are subprocesses, as the year master) and worker processes
    alike: results in item order, the bar counts the tasks' units and ends full."""
    items = [{"units": n} for n in (3, 5, 2, 4)]
    out = execute(
        reporting_task,
        items,
        workers=2,
        threads=threads,
        units=lambda it: it["units"],
        label="units",
    )
    assert [r[2] for r in out] == [3, 5, 2, 4]
    here = [r[1] == os.getpid() for r in out]
    assert all(here) if threads else not any(here)
    if threads:
        assert all(r[0] != threading.main_thread().name for r in out)
    err = capfd.readouterr().err
    assert "14/14" in err and "15/14" not in err, err
    # Live on threads: the bar moves by single units. In worker processes a report reaches
    # no bar, and it moves by a whole task (no task has 1 unit).
    shown = {int(m) for m in re.findall(r"units \[[#.]*\] (\d+)/14", err)}
    assert (1 in shown) == threads, (threads, sorted(shown))
