"""Command line: ``python -m experiments {run,paper,bench,year,sites,design} [options]``.

Examples::

    python -m experiments run
    python -m experiments run --set plant.array.P=75 --set controller.K_p=1.0
    python -m experiments run --scenario my_day.toml --plant-step 1
    python -m experiments run --thermal --set thermal.cool.enabled=true
    python -m experiments run --thermal --weather 723170TYA.CSV
    python -m experiments paper
    python -m experiments paper --scheduler local:2 --resume paper.jsonl
    python -m experiments bench
    python -m experiments year --days 7
    python -m experiments sites
    python -m experiments design --spacing 0.725 0.3 --days 30
"""

from __future__ import annotations

import argparse
import sys

from .engine import runner


def studies() -> list[runner.Study]:
    """Every study, in the order the help lists them."""
    from .studies import design, design_day, paper, sites, year

    return [design_day.STUDY, paper.STUDY, year.STUDY, sites.STUDY, design.STUDY]


def parser() -> tuple[argparse.ArgumentParser, dict[str, runner.Study]]:
    """The command line: a subcommand per study, and ``bench``."""
    from . import bench

    p = argparse.ArgumentParser(
        prog="python -m experiments",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = p.add_subparsers(dest="command", required=True)
    by_name = {}
    for study in studies():
        study.arguments(sub.add_parser(study.name, help=study.help))
        by_name[study.name] = study
    bench.arguments(sub.add_parser("bench", help="time the Python reference against the FMUs"))
    return p, by_name


def main(argv: list[str] | None = None) -> int:
    p, by_name = parser()
    args = p.parse_args(argv)
    if args.command == "bench":
        from . import bench

        return bench.main(args)
    try:
        runner.run(by_name[args.command], args)
    except runner.UsageError as e:
        p.error(str(e))
    return 0


def cli(argv: list[str] | None = None) -> int:
    """``main`` with failed simulations as exit code 1 and their list on stderr, and a
    bad argument, file or parameter value as one line on stderr and exit code 2 (no
    traceback: the message names what to change)."""
    from fmpy.fmi1 import FMICallException

    from .engine.executor import StudyFailed
    from .engine.master import FmuError

    try:
        return main(argv)
    except StudyFailed as failed:
        print(f"\n{failed}", file=sys.stderr)
        return 1
    except (ValueError, KeyError, OSError, FmuError, FMICallException) as e:
        print(f"python -m experiments: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(cli())
