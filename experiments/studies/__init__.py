"""The studies, each a command of ``python -m experiments``, all of one shape:

* ``tasks(...)``: the items to simulate, plain data (JSON in, JSON out, so a resume file
  and a Dask worker can hold them);
* run on the one executor, :func:`experiments.engine.executor.execute`: day simulations
  through :func:`experiments.engine.sweep.run_unique` / ``run_tasks``, runs of the Rust
  year master through :func:`experiments.studies.year.run_tasks` (threads around its
  subprocesses, one bar of days);
* ``summarise(...)``: the results into ``summary.json``'s figures;
* ``report(summary)``: REPORT.md from the summary alone (and the figures).

Wall times change with every run: a study writes them to ``run.log`` beside its results
(not committed), never into the summary or the report.
"""
