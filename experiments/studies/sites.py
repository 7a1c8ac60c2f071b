"""``python -m experiments sites``: the year study (A, B, dual-mode) at each weather file
given (default: the TMY3 files pvlib ships), tabulated into ``results/sites/``.

Each site is one year study (``experiments.studies.year``: its plan, its tasks as one
batch on the executor, its summary), without the runs that isolate diffuse light and
without figures; the table gives the annual net energy under both standby modes and the
gains of dual-mode.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from ..common import REPO, write_atomic
from ..engine.runner import Done, Study
from . import year

OUT = REPO / "results" / "sites"


@dataclass
class Plan:
    """One year plan per weather file."""

    sites: list[year.Plan]
    out: Path


def arguments(p) -> None:
    year.year_arguments(p, "results/sites", many=True)


def plan(args) -> Plan:
    """A year plan per weather file (the weather read, the best fixed tilt found)."""
    files = [Path(f) for f in args.weather] if args.weather else year.pvlib_tmy3_files()
    sites = [year.site_plan(f, days=args.days, diffuse_runs=False, label=f.name) for f in files]
    return Plan(sites, Path(args.out or OUT))


def site_tasks(plan: Plan):
    """A batch per site (each site's runs read its own weather file)."""
    for i, p in enumerate(plan.sites):
        yield year.master_batch(year.keyed_tasks(p, (i,)), p.paths, p.label)


def summarise(plan: Plan, done: Done) -> dict:
    sites = []
    for i, p in enumerate(plan.sites):
        s = year.study_summary(p, done, (i,))
        sites.append(
            {
                "weather_file": Path(p.paths["weather_file"]).name,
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
    return {"provenance": year.OURS, "sites": sites}


def write_report(plan: Plan, summary: dict, done: Done) -> None:
    out = Path(plan.out)
    out.mkdir(parents=True, exist_ok=True)
    write_atomic(out / "summary.json", json.dumps(year._clean(summary), indent=1) + "\n")
    text = report(summary)
    write_atomic(out / "REPORT.md", text)
    print(text)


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


STUDY = Study(
    name="sites",
    help="the year at each weather file: results/sites/",
    arguments=arguments,
    plan=plan,
    tasks=site_tasks,
    summarise=summarise,
    report=write_report,
    notes=year.run_notes,
)
