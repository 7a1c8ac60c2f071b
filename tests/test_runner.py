"""The one runner of the studies: plan -> batches (each may depend on the ones before)
-> summarise -> report, run.log beside the results, and the executor options checked
for every study alike."""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

import pytest

from experiments.__main__ import main, studies
from experiments.engine import runner
from experiments.engine.executor import execute


def _square(x, _paths):
    return x * x


def _run_squares(tasks, runs: runner.Runs, label: str) -> dict:
    out = execute(_square, [x for _, x in tasks], workers=runs.workers, label=label)
    runs.sims += len(tasks)
    return {k: r for (k, _), r in zip(tasks, out, strict=True)}


@dataclass
class _Plan:
    n: int
    out: Path


def _tasks(plan: _Plan):
    done = yield runner.Batch("first", [(("a", i), i) for i in range(plan.n)], _run_squares)
    # The second batch is made from the first one's results.
    total = sum(done[("a", i)] for i in range(plan.n))
    yield runner.Batch("second", [("b", total)], _run_squares)


def _toy(calls: list) -> runner.Study:
    def plan(args):
        if args.n < 1:
            raise runner.UsageError(f"--n {args.n}: at least 1")
        return _Plan(args.n, args.out)

    def summarise(plan, done):
        calls.append(("summarise", dict(done), done.runs.sims))
        return {"b": done["b"]}

    def report(plan, summary, done):
        calls.append(("report", summary))

    return runner.Study(
        name="toy",
        help="squares",
        arguments=lambda p: p.add_argument("--n", type=int),
        plan=plan,
        tasks=_tasks,
        summarise=summarise,
        report=report,
        notes=lambda done: f"{len(done)} results",
    )


def test_the_runner_drives_plan_batches_summary_and_report(tmp_path):
    calls: list = []
    args = argparse.Namespace(n=3, out=tmp_path, workers=1, scheduler=None, resume=None)
    summary = runner.run(_toy(calls), args)
    # 0 + 1 + 4 = 5, then 5 * 5: the second batch saw the first one's results.
    assert summary == {"b": 25}
    (_, done, sims), (_, reported) = calls
    assert done == {("a", 0): 0, ("a", 1): 1, ("a", 2): 4, "b": 25} and sims == 4
    assert reported == {"b": 25}
    log = (tmp_path / "run.log").read_text()
    assert log.startswith("toy: wall time") and "the 4 runs" in log and "4 results" in log


def test_a_bad_plan_argument_is_a_usage_error_before_anything_runs(tmp_path):
    calls: list = []
    args = argparse.Namespace(n=0, out=tmp_path, workers=1, scheduler=None, resume=None)
    with pytest.raises(runner.UsageError, match="--n 0"):
        runner.run(_toy(calls), args)
    assert calls == [] and not (tmp_path / "run.log").exists()


@pytest.mark.parametrize("workers", [0, 100000])
def test_workers_are_checked_for_every_study(workers):
    args = argparse.Namespace(workers=workers, scheduler=None, resume=None)
    with pytest.raises(runner.UsageError, match=f"--workers {workers}: must lie in"):
        runner.Runs.from_args(args)


@pytest.mark.parametrize("name", [s.name for s in studies()])
def test_every_study_refuses_zero_workers_on_the_command_line(name, capsys):
    with pytest.raises(SystemExit):
        main([name, "--workers", "0"])
    assert "--workers 0: must lie in" in capsys.readouterr().err


def test_every_study_is_registered_once_with_the_runner_shape():
    names = [s.name for s in studies()]
    assert sorted(names) == ["design", "paper", "run", "sites", "year"]
    for s in studies():
        assert all(callable(f) for f in (s.arguments, s.plan, s.tasks, s.summarise, s.report))


def test_a_batch_runs_on_the_executor_in_task_order():
    runs = runner.Runs(workers=2)
    batch = runner.Batch("sq", [(i, i) for i in range(5)], _run_squares)
    assert batch.run(batch.tasks, runs, batch.label) == {i: i * i for i in range(5)}
    assert runs.sims == 5
