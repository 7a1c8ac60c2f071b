"""Python side of the BPV project, by job:

* ``engine``: the FMPy co-simulation master, the interface read from the model
  descriptions, the one executor every study runs its tasks on, and the day-simulation
  runner (``sweep``);
* ``reference``: the independent NumPy reference model and the cross-check files made
  from it;
* ``studies``: the design day, the paper's studies, the year, the sites and the design
  question, each a command of ``python -m experiments``;
* ``bench``: the performance figures; ``common``: what all of them share.

Run ``python -m experiments {run,paper,bench,year,sites,design}``; see ``__main__.py``.
"""
