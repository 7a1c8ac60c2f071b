"""``python -m experiments sites``: the year study (A, B, dual-mode) at each weather file
given (default: the TMY3 files pvlib ships), tabulated into ``results/sites/``.

Each site is one year study (``experiments.studies.year.run_study``, its tasks through the same
executor seam), without the runs that isolate diffuse light and without figures; the
table gives the annual net energy under both standby modes and the gains of dual-mode.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from ..common import REPO, write_atomic
from . import year

OUT = REPO / "results" / "sites"


def run_sites(
    weather_files: list[Path],
    days: int = 365,
    workers: int = 2,
    out: Path = OUT,
    scheduler: str | None = None,
    resume: Path | None = None,
) -> dict:
    t0 = time.perf_counter()
    sites = []
    for f in weather_files:
        s = year.run_study(
            f,
            days=days,
            workers=workers,
            diffuse_runs=False,
            write=False,
            label=Path(f).name,
            scheduler=scheduler,
            resume=resume,
        )
        sites.append(
            {
                "weather_file": Path(f).name,
                "site": s["site"],
                "days": s["days"],
                "strategies": {
                    c: {
                        "E_net_MJ": r["E_net_MJ"],
                        "E_bio_MJ": r["E_bio_MJ"],
                        "switches_per_day": r["switches_per_day"],
                    }
                    for c, r in s["strategies"].items()
                },
                "gains_pct": s["gains_pct"],
                "days_without_direct_light": s["canyon"]["days_without_direct_light"],
            }
        )
    summary = {"provenance": year.OURS, "sites": sites}
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    write_atomic(out / "summary.json", json.dumps(year._clean(summary), indent=1) + "\n")
    write_atomic(out / "REPORT.md", report(summary))
    # The wall time changes with every run: beside the results, not in them.
    write_atomic(out / "run.log", f"sites: wall time {time.perf_counter() - t0:.0f} s\n")
    return summary


def report(summary: dict) -> str:
    L = [
        "# Siting study: the year at each weather file",
        "",
        f"*{year.OURS}.* For each file: {summary['sites'][0]['days'] if summary['sites'] else 0} "
        "days "
        "from 1 January, the plant's site from the file's header, Baseline A tilted at |latitude| "
        "facing the equator, A* at the best fixed tilt of the year (MODEL.md §13; "
        "`results/design/` for every strategy and spacing); Rust year master, 1 s Gauss-Seidel.",
        "",
        "| weather file | latitude, longitude | A E_net (MJ) | B E_net all day / sun up (MJ) | "
        "dual E_net all day / sun up (MJ) | dual over A all day / sun up | dual over A* all day / "
        "sun up | "
        "dual over B all day / sun up | days without direct light | "
        "dual switches/day median, max |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for s in summary["sites"]:
        st, g = s["strategies"], s["gains_pct"]

        def e(c, st=st):
            if c not in st:
                return "n/a"
            v = st[c]["E_net_MJ"]
            return (
                f"{v['whole_day']:.1f}" if c == "A" else f"{v['whole_day']:.1f} / {v['sun_up']:.1f}"
            )

        def gain(k, g=g):
            v = g.get(k)
            return "n/a" if v is None else f"{v['whole_day']:+.1f} % / {v['sun_up']:+.1f} %"

        sw = st.get("dual", {}).get("switches_per_day", {})
        L.append(
            f"| {s['weather_file']} | {s['site']['latitude']:g}°, {s['site']['longitude']:g}° | "
            f"{e('A')} | {e('B')} | {e('dual')} | {gain('dual_over_A')} | "
            f"{gain('dual_over_Astar')} | "
            f"{gain('dual_over_B')} | "
            f"{s['days_without_direct_light']} | {sw.get('median', 'n/a')}, "
            f"{sw.get('max', 'n/a')} |"
        )
    L += ["", "The wall time of the run is in `run.log` beside this report (not committed).", ""]
    return "\n".join(L)


def main(args) -> int:
    files = [Path(f) for f in args.weather] if args.weather else year.pvlib_tmy3_files()
    try:
        s = run_sites(
            files,
            args.days,
            args.workers,
            Path(args.out or OUT),
            scheduler=args.scheduler,
            resume=args.resume,
        )
    except (ValueError, FileNotFoundError) as err:
        print(f"sites: {err}", file=sys.stderr)
        return 2
    print(report(s))
    return 0
