"""The studies, each a command of ``python -m experiments``, all of one shape: a
:class:`experiments.engine.runner.Study` (``STUDY`` in its module) that the one runner,
:func:`experiments.engine.runner.run`, drives:

* ``plan(args)``: the arguments checked and what the tasks need, read once;
* ``tasks(plan)``: batches of items to simulate, plain data (JSON in, JSON out, so a
  resume file and a Dask worker can hold them), each run on the one executor,
  :func:`experiments.engine.executor.execute`: day simulations through
  :func:`experiments.engine.sweep.day_batch`, runs of the Rust year master through
  :func:`experiments.studies.year.master_batch` (threads around its subprocesses, one
  bar of days);
* ``summarise(plan, done)``: the results into ``summary.json``'s figures;
* ``report(plan, summary, done)``: REPORT.md from the summary (and the figures).

Wall times change with every run: the runner writes them to ``run.log`` beside the
results (not committed), never into the summary or the report.
"""
