"""Python side of the BPV project: reference model, FMPy co-simulation master, paper studies.

Run ``python -m experiments {run,paper,bench}``; see ``__main__.py``.
"""
