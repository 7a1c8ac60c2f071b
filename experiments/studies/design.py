"""``python -m experiments design``: should a BPV array track?  (MODEL.md v3, section 13.)

For each weather file (default: the two TMY3 files pvlib ships) and each tube spacing D/P
(default: the paper's 50/69, 0.5 and 0.3) this study gives

- the quasi-static figures of :mod:`experiments.studies.ceiling`: the ceiling E_bio* (the best
  any controller could do), the net ceiling, the best fixed tilt A*, the horizontal and
  the latitude-tilted (Baseline A) fixed arrays;
- FMU year runs through the Rust year master (weather + plant [+ controller], 1 s
  Gauss-Seidel, the year study's engine): A* (the fixed mount at A*'s tilt), Baseline B,
  dual-mode, strategy 3 (diffuse-optimal, section 8.2) and strategy 3 with a 2 deg
  deadband and ``mech.standby_mode = 3`` (sleep when idle);
- each strategy's E_bio as a share of the ceiling and its E_net against A*, with the
  standby modes that apply, the break-even standby power against A*, the energy per m2
  of culture and of land, and one figure of the tracker gain over A* against D/P.

Standby (section 7): E_net is linear in P_standby along a fixed trajectory (standby does
not act on the dynamics), so one run gives every standby figure exactly.  Runs without
sleep are simulated with ``standby_mode = 2``: their t_awake is the sun-up time and
mode 1 is ``P_standby * run``.  For a strategy of E_bio, E_drive and standby time
t_awake, ``E_net(P) = E_bio - E_drive - P t_awake [- P_sleep (run - t_awake)]``, so the
break-even standby against A* is ``P* = (E_bio - E_drive [- P_sleep (run - t_awake)] -
E_net(A*)) / t_awake``; the study checks one case by a run at P*.

The study is :data:`STUDY`: ``plan`` (the quasi-static part of every case), ``tasks``
(the FMU runs, then the break-even check) on the year study's executor, ``summarise`` and
``report``.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..common import REPO
from ..engine import interface
from ..engine.runner import Done, Study
from . import ceiling
from .year import (
    _clean,
    build_master,
    check_site,
    default_paths,
    master_batch,
    pvlib_tmy3_files,
    read_weather,
    year_arguments,
    year_task,
)

OUT = REPO / "results" / "design"
OURS = "ours: this project's design study (MODEL.md section 13; not in the paper)"
#: The paper's tube spacing D/P (50 mm tubes at a 69 mm pitch).
PAPER_SPACING = 50.0 / 69.0
SPACINGS = (PAPER_SPACING, 0.5, 0.3)
#: The tracker strategies: (year-master config, extra --set items, standby mode).
TRACKERS = {
    "B": ("B", [], 2),
    "dual": ("dual", [], 2),
    "diffopt": ("diffopt", [], 2),
    "diffopt_db_sleep": ("diffopt", ["controller.deadband=2"], 3),
}
LABELS = {
    "Astar": "A* (best fixed tilt)",
    "B": "Baseline B (tracking)",
    "dual": "dual-mode",
    "diffopt": "strategy 3 (diffuse-optimal)",
    "diffopt_db_sleep": "strategy 3 + 2° deadband + sleep",
}
#: A low-power tracker controller's standby draw, W (section 7's P_sleep default: a few
#: tenths of a watt, against the paper's 3.5 W).
LOW_POWER_W = 0.35
TOTALS = ("E_bio", "E_drive", "E_standby", "E_net", "H_over", "t_moving", "t_awake", "switches")


def _key(weather_file: Path, spacing: float) -> str:
    return f"{Path(weather_file).name}@{spacing:.4f}"


def _split_sets(sets: list[str]) -> dict[str, dict[str, str]]:
    out: dict[str, dict[str, str]] = {"plant": {}, "controller": {}, "weather": {}}
    for item in sets:
        key, sep, value = item.partition("=")
        fmu, _, name = key.partition(".")
        if not sep or not name or fmu not in ("plant", "controller", "weather"):
            raise ValueError(
                f"--set expects plant., controller. or weather.NAME=VALUE, got {item!r}"
            )
        out[fmu][name] = value
    if "array.P" in out["plant"]:
        raise ValueError("--set plant.array.P: the study sets the pitch from --spacing D/P")
    for name in ("mount.type", "mount.fixed_tilt", "mech.standby_mode"):
        if name in out["plant"]:
            raise ValueError(f"--set plant.{name}: the study sets it for each strategy")
    if "strategy" in out["controller"] or "deadband" in out["controller"]:
        raise ValueError(
            "--set controller.strategy/deadband: the study sets them for each strategy"
        )
    return out


# --------------------------------------------------------------------------- quasi-static


def quasi_static(
    weather: dict, spacing: float, plant_over: dict, days: int, step: float = 60.0
) -> dict:
    """Section 13's figures for one site and spacing (energies in J)."""
    d = float(plant_over.get("array.D", interface.default("plant", "array.D")))
    over = {**plant_over, "array.P": d / spacing}
    site = ceiling.Site(weather, over, step=step, days=(0, days))
    e_star = site.ceiling()
    tilt, e_astar = site.best_fixed()
    lat = abs(site.p["site.latitude"])
    return {
        "pitch_mm": d / spacing,
        "D_mm": d,
        "spacing": spacing,
        "limits": list(site.limits),
        "run_s": site.run,
        "beam_time_s": site.beam_time(),
        "ceiling_J": e_star,
        "net_ceiling_J": site.net_ceiling(e_star),
        "net_ceiling_low_power_J": site.net_ceiling(e_star, p_standby=LOW_POWER_W),
        "astar_tilt_deg": tilt,
        "astar_J": e_astar,
        "horizontal_J": site.fixed(0.0),
        "latitude_tilt_deg": lat,
        "latitude_J": site.fixed(lat),
        "area_m2": site.p["array.area"],
        "P_standby_W": site.p["mech.P_standby"],
        "P_sleep_W": site.p["mech.P_sleep"],
    }


# --------------------------------------------------------------------------- tasks


def tasks(cases: list[dict], sets: list[str], days: int) -> list[dict]:
    """The FMU year runs: per case (site and spacing), A* and every tracker strategy."""
    items = []
    for c in cases:
        base = {"days": days, "start_day": 0, "case": c["key"], "weather_file": c["weather_file"]}
        pitch = [f"plant.array.P={c['qs']['pitch_mm']!r}"]
        for name, (config, extra, mode) in TRACKERS.items():
            items.append(
                {
                    **base,
                    "config": config,
                    "strategy": name,
                    "standby_mode": mode,
                    "set": sets + pitch + extra,
                }
            )
        items.append(
            {
                **base,
                "config": "A",
                "strategy": "Astar",
                "standby_mode": 2,
                "set": sets + pitch + [f"plant.mount.fixed_tilt={c['qs']['astar_tilt_deg']!r}"],
            }
        )
    return items


def design_task(item: dict, paths: dict[str, Path]) -> dict:
    """One FMU run of the study: :func:`experiments.studies.year.year_task` on the item's weather
    file, reduced to its totals."""
    res = year_task(item, {**paths, "weather_file": Path(item["weather_file"])})
    totals = {
        k: float(np.nansum([np.nan if x is None else x for x in res["daily"][k]])) for k in TOTALS
    }
    return {"item": item, "totals": totals, "P_standby": res["P_standby"]}


# --------------------------------------------------------------------------- summary


def _gain(a: float, b: float) -> float:
    return 100.0 * (a / b - 1.0) if b > 0 else math.nan


def strategy_figures(name: str, tot: dict, qs: dict, sun_up_s: float, p_standby: float) -> dict:
    """One strategy's figures in one case (energies in MJ, times in h): every standby mode
    that applies, the share of the ceiling, the gains over A*, the break-even standby."""
    run, p_sleep, e_astar = qs["run_s"], qs["P_sleep_W"], qs["astar_fmu_J"]
    e_bio, e_drive = tot["E_bio"], tot["E_drive"]
    out = {
        "E_bio_MJ": e_bio / 1e6,
        "E_drive_MJ": e_drive / 1e6,
        "H_over_kJ_m2": tot["H_over"] / 1e3,
        "t_moving_h": tot["t_moving"] / 3600.0,
        "switches": tot["switches"],
        "pct_of_ceiling": 100.0 * e_bio / qs["ceiling_J"],
    }
    net: dict[str, float] = {}
    standby: dict[str, float] = {}
    breakeven: dict[str, float] = {}
    if name == "Astar":
        net = {"fixed": tot["E_net"]}
        standby = {"fixed": 0.0}
    else:
        # Mode 1 is the whole run, mode 2 the sun-up time (the same for every tracker at
        # a site: the plant's sun-up test does not depend on the trajectory).
        standby["whole_run"] = p_standby * run
        standby["sun_up"] = p_standby * sun_up_s
        breakeven["whole_run"] = (e_bio - e_drive - e_astar) / run
        breakeven["sun_up"] = (e_bio - e_drive - e_astar) / sun_up_s
        standby["sun_up_low_power"] = LOW_POWER_W * sun_up_s
        if name == "diffopt_db_sleep":
            t_awake = tot["t_awake"]
            standby["sleep_when_idle"] = tot["E_standby"]
            out["t_awake_h"] = t_awake / 3600.0
            rest = p_sleep * (run - t_awake)
            breakeven["sleep_when_idle"] = (e_bio - e_drive - rest - e_astar) / t_awake
            standby["sleep_when_idle_low_power"] = LOW_POWER_W * t_awake + rest
        net = {m: e_bio - e_drive - s for m, s in standby.items()}
    out["E_standby_MJ"] = {m: s / 1e6 for m, s in standby.items()}
    out["E_net_MJ"] = {m: x / 1e6 for m, x in net.items()}
    out["gain_over_Astar_pct"] = {m: _gain(x, e_astar) for m, x in net.items()}
    out["breakeven_P_standby_W"] = breakeven
    if name != "Astar":
        # The standby mode each strategy is meant for: asleep at night, or asleep when idle.
        mode = "sleep_when_idle" if name == "diffopt_db_sleep" else "sun_up"
        g = out["gain_over_Astar_pct"]
        out["headline"] = {
            "mode": mode,
            "gain_pct": g[mode],
            "gain_low_power_pct": g[f"{mode}_low_power"]
            if f"{mode}_low_power" in g
            else g["sun_up_low_power"],
        }
    return out


def summarise(cases: list[dict], results: list[dict], check: dict | None) -> dict:
    """The summary of every case: quasi-static figures, strategies, gains, break-evens."""
    by_case: dict[str, dict[str, dict]] = {}
    for r in results:
        by_case.setdefault(r["item"]["case"], {})[r["item"]["strategy"]] = r
    out_cases = []
    for c in cases:
        qs = dict(c["qs"])
        runs = by_case[c["key"]]
        qs["astar_fmu_J"] = runs["Astar"]["totals"]["E_bio"]
        qs["astar_fmu_vs_quasi_static_pct"] = 100.0 * (qs["astar_fmu_J"] / qs["astar_J"] - 1.0)
        sun_up = runs["dual"]["totals"]["t_awake"]
        strategies = {
            name: strategy_figures(name, r["totals"], qs, sun_up, r["P_standby"])
            for name, r in runs.items()
        }
        area, land = qs["area_m2"], qs["area_m2"] / qs["spacing"]
        for s in strategies.values():
            key = "fixed" if "fixed" in s["E_net_MJ"] else "sun_up"
            s["E_net_per_m2_culture_MJ"] = s["E_net_MJ"][key] / area
            s["E_net_per_m2_land_MJ"] = s["E_net_MJ"][key] / land
        exceeds = [n for n, s in strategies.items() if s["E_bio_MJ"] * 1e6 > qs["ceiling_J"]]
        trackers = [n for n in TRACKERS if n in strategies]
        best = max(trackers, key=lambda n: strategies[n]["headline"]["gain_pct"])
        best_low = max(trackers, key=lambda n: strategies[n]["headline"]["gain_low_power_pct"])
        out_cases.append(
            {
                "weather_file": Path(c["weather_file"]).name,
                "site": c["site"],
                "spacing": qs["spacing"],
                "pitch_mm": qs["pitch_mm"],
                "land_m2": land,
                "area_m2": area,
                "quasi_static_MJ": {
                    k: qs[k] / 1e6
                    for k in (
                        "ceiling_J",
                        "net_ceiling_J",
                        "net_ceiling_low_power_J",
                        "astar_J",
                        "horizontal_J",
                        "latitude_J",
                    )
                },
                "astar_tilt_deg": qs["astar_tilt_deg"],
                "latitude_tilt_deg": qs["latitude_tilt_deg"],
                "astar_fmu_vs_quasi_static_pct": qs["astar_fmu_vs_quasi_static_pct"],
                "beam_time_h": qs["beam_time_s"] / 3600.0,
                "sun_up_h": sun_up / 3600.0,
                "run_days": qs["run_s"] / 86400.0,
                "net_ceiling_gain_over_Astar_pct": _gain(qs["net_ceiling_J"], qs["astar_fmu_J"]),
                "net_ceiling_low_power_gain_over_Astar_pct": _gain(
                    qs["net_ceiling_low_power_J"], qs["astar_fmu_J"]
                ),
                "strategies": strategies,
                "exceeding_the_ceiling": exceeds,
                "best_tracker": best,
                "best_tracker_low_power": best_low,
                "tracking_pays": {
                    "paper_standby": strategies[best]["headline"]["gain_pct"] > 0,
                    "low_power": strategies[best_low]["headline"]["gain_low_power_pct"] > 0,
                },
            }
        )
    return {
        "provenance": OURS,
        "cases": out_cases,
        "low_power_W": LOW_POWER_W,
        "breakeven_check": check or {},
    }


# --------------------------------------------------------------------------- report


def _f(x, fmt="{:.1f}") -> str:
    return "n/a" if x is None or (isinstance(x, float) and not math.isfinite(x)) else fmt.format(x)


def _breakeven_text(w: float) -> str:
    return "never (below A* even at 0 W)" if w < 0 else f"{w:.2f} W"


def report(s: dict, figures: list[str]) -> str:
    """REPORT.md of the summary ``s`` and the figures' file names."""
    lines = [
        "# Should a BPV array track? The design study",
        "",
        f"Every figure here is {OURS}. Generated by `make design` "
        "(`python -m experiments design`).",
        "",
        "Definitions (MODEL.md section 13). **Ceiling** E_bio*: the tracker at the feasible "
        "tilt with the highest Steele response at every instant, quasi-static with perfect "
        "knowledge, no drive energy (60 s midpoints). **Net ceiling**: E_bio* minus the least "
        "standby a tracker pays (P_standby while there is a beam, P_sleep otherwise). "
        "**A\\***: the fixed mount facing the equator at the tilt that maximises the annual "
        "E_bio (golden section to 0.1°). Strategy rows are FMU year runs (weather + plant "
        "[+ controller], the year master at 1 s). Standby: *sun up* is "
        "`mech.standby_mode = 2`, *whole run* mode 1, *sleep* mode 3; *low power* is the "
        f"sun-up mode with a {LOW_POWER_W} W controller instead of the paper's 3.5 W. "
        "Gains are E_net over A*'s E_net (the fixed mount has no losses). E_bio* bounds "
        "every strategy's E_bio strictly; the net ceiling charges P_standby whenever there "
        "is a beam and P_sleep otherwise, so a sun-up run (0 W at night) or a deadband "
        "tracker asleep in sunshine can sit above it in E_net.",
        "",
    ]
    for c in s["cases"]:
        lines += _case_tables(c) + _case_verdict(c)
    lines += _breakeven_lines(s)
    lines += ["## Figures", ""] + [f"![{f}]({f})" for f in figures] + [""]
    return "\n".join(lines)


def _case_tables(c: dict) -> list[str]:
    """One case's quasi-static figures and strategy rows."""
    lines: list[str] = []
    qs, st = c["quasi_static_MJ"], c["strategies"]
    lines += [
        f"## {c['weather_file']} ({c['site']['latitude']:.2f}°, "
        f"{c['site']['longitude']:.2f}°), D/P = {c['spacing']:.3f} "
        f"(pitch {c['pitch_mm']:.1f} mm)",
        "",
        "| figure | E_bio (MJ) | share of the ceiling |",
        "|---|---|---|",
        f"| ceiling E_bio* | {qs['ceiling_J']:.1f} | 100 % |",
        f"| net ceiling (3.5 W / {LOW_POWER_W} W) | {qs['net_ceiling_J']:.1f} / "
        f"{qs['net_ceiling_low_power_J']:.1f} | |",
        f"| A* at {c['astar_tilt_deg']:.1f}° (quasi-static) | {qs['astar_J']:.1f} | "
        f"{100 * qs['astar_J'] / qs['ceiling_J']:.1f} % |",
        f"| horizontal (quasi-static) | {qs['horizontal_J']:.1f} | "
        f"{100 * qs['horizontal_J'] / qs['ceiling_J']:.1f} % |",
        f"| latitude tilt {c['latitude_tilt_deg']:.1f}° = Baseline A (quasi-static) | "
        f"{qs['latitude_J']:.1f} | {100 * qs['latitude_J'] / qs['ceiling_J']:.1f} % |",
        "",
        f"The FMU run at A* gives {st['Astar']['E_bio_MJ']:.2f} MJ, "
        f"{c['astar_fmu_vs_quasi_static_pct']:+.3f} % from the quasi-static figure.",
        "",
        "| strategy | E_bio (MJ) | % of ceiling | E_drive (MJ) | E_net sun up / whole run "
        "/ sleep / low power (MJ) | gain over A* sun up / whole / sleep / low power | "
        "break-even P_standby sun up / whole / sleep | H_over (kJ/m²) | t_moving (h) | "
        "switches |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name in ("Astar", *TRACKERS):
        if name not in st:
            continue
        x = st[name]
        net, gain, be = x["E_net_MJ"], x["gain_over_Astar_pct"], x["breakeven_P_standby_W"]
        if name == "Astar":
            nets = f"{net['fixed']:.1f} (no standby)"
            gains, bes = "—", "—"
        else:
            nets = " / ".join(
                _f(net.get(m))
                for m in ("sun_up", "whole_run", "sleep_when_idle", "sun_up_low_power")
            )
            gains = " / ".join(
                _f(gain.get(m), "{:+.1f} %")
                for m in ("sun_up", "whole_run", "sleep_when_idle", "sun_up_low_power")
            )
            bes = " / ".join(
                _breakeven_text(be[m]) if m in be else "n/a"
                for m in ("sun_up", "whole_run", "sleep_when_idle")
            )
        lines.append(
            f"| {LABELS[name]} | {x['E_bio_MJ']:.2f} | {x['pct_of_ceiling']:.2f} % | "
            f"{x['E_drive_MJ']:.2f} | {nets} | {gains} | {bes} | "
            f"{x['H_over_kJ_m2']:.0f} | {x['t_moving_h']:.1f} | {x['switches']:.0f} |"
        )
    return lines


def _case_verdict(c: dict) -> list[str]:
    """Per m², whether tracking pays in the case, and why."""
    st, lines = c["strategies"], []
    best = c["best_tracker"]
    pays = c["tracking_pays"]
    lines += [
        "",
        f"Per m² of culture (A = {c['area_m2']:g} m²) and of land (A·P/D = {c['land_m2']:.1f} "
        "m²): "
        + "; ".join(
            f"{LABELS[n]} {x['E_net_per_m2_culture_MJ']:.1f} / "
            f"{x['E_net_per_m2_land_MJ']:.1f} MJ/m²"
            for n, x in st.items()
        )
        + ".",
        "",
    ]
    verdict = (
        "**Tracking pays here** with the paper's 3.5 W standby"
        if pays["paper_standby"]
        else "**No tracker strategy beats A\\* here** with the paper's 3.5 W standby"
    )
    low = c["best_tracker_low_power"]
    mode_text = {"sun_up": "electronics asleep at night", "sleep_when_idle": "asleep when idle"}
    lines.append(
        f"{verdict}: the best tracker ({LABELS[best]}) gives "
        f"{st[best]['headline']['gain_pct']:+.1f} % over A* "
        f"({mode_text[st[best]['headline']['mode']]}); with a {LOW_POWER_W} W controller the "
        f"best is {LABELS[low]} at {st[low]['headline']['gain_low_power_pct']:+.1f} %. "
        f"Even the ceiling, net of the least standby, is "
        f"{c['net_ceiling_gain_over_Astar_pct']:+.1f} % (3.5 W) and "
        f"{c['net_ceiling_low_power_gain_over_Astar_pct']:+.1f} % ({LOW_POWER_W} W) over A*: "
        "no controller of any kind can do better."
    )
    canyon = 100.0 * (1.0 - c["beam_time_h"] / c["sun_up_h"]) if c["sun_up_h"] else math.nan
    lines += [
        "",
        f"Why: the canyon factor (section 3, the paper's, a function of the sun's "
        f"altitude applied alike to every mount) blocks all beam below "
        f"{math.degrees(math.atan(c['spacing'])):.1f}° altitude at this spacing, so of "
        f"the {c['sun_up_h']:.0f} h with the sun up only {c['beam_time_h']:.0f} h have "
        f"any beam ({_f(canyon, '{:.0f}')} % have none): there a sun-facing tracker gains "
        "nothing over a flat array, which sees more of the sky, and the culture saturates "
        "at 450 W/m², so concentrating the beam buys little. A tracker pays only where "
        "the beam is unblocked often and the standby is small.",
        "",
    ]
    if c["exceeding_the_ceiling"]:
        lines.append(f"**Check failed:** {c['exceeding_the_ceiling']} exceed the ceiling.")
    return lines


def _breakeven_lines(s: dict) -> list[str]:
    """The run that checks the derived break-even standby."""
    lines: list[str] = []
    chk = s.get("breakeven_check") or {}
    if "note" in chk:
        lines += ["## Break-even check", "", f"Not run: {chk['note']}.", ""]
    elif chk:
        lines += [
            "## Break-even check",
            "",
            f"{LABELS[chk['strategy']]} at {chk['case']} run with P_standby = "
            f"{chk['P_standby_W']:.4f} W (the derived break-even, sun-up standby): E_net "
            f"{chk['E_net_MJ']:.4f} MJ against A*'s {chk['E_net_Astar_MJ']:.4f} MJ "
            f"({chk['rel_diff']:.1e} relative).",
            "",
        ]
    return lines


def figures(s: dict, out: Path) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = sorted({c["weather_file"] for c in s["cases"]})
    fig, axes = plt.subplots(
        1, len(files), figsize=(6 * len(files), 5.6), squeeze=False, sharey=True
    )
    colors = {
        "B": "tab:blue",
        "dual": "tab:orange",
        "diffopt": "tab:green",
        "diffopt_db_sleep": "tab:red",
    }
    for ax, f in zip(axes[0], files, strict=False):
        cs = sorted((c for c in s["cases"] if c["weather_file"] == f), key=lambda c: c["spacing"])
        x = [c["spacing"] for c in cs]
        for name, col in colors.items():
            if not all(name in c["strategies"] for c in cs):
                continue
            g = [c["strategies"][name]["headline"] for c in cs]
            ax.plot(x, [v["gain_pct"] for v in g], "-o", color=col, label=f"{LABELS[name]}, 3.5 W")
            ax.plot(
                x,
                [v["gain_low_power_pct"] for v in g],
                "--o",
                color=col,
                alpha=0.7,
                label=f"{LABELS[name]}, {LOW_POWER_W} W",
            )
        ax.plot(
            x,
            [c["net_ceiling_gain_over_Astar_pct"] for c in cs],
            ":",
            color="k",
            label="net ceiling (§13: standby whenever there is a beam), 3.5 W",
        )
        ax.plot(
            x,
            [c["net_ceiling_low_power_gain_over_Astar_pct"] for c in cs],
            "-.",
            color="k",
            label=f"net ceiling (§13), {LOW_POWER_W} W",
        )
        ax.axhline(0.0, color="k", lw=0.8)
        lo, hi = ax.get_ylim()
        ax.axhspan(0.0, max(hi, 1.0), color="tab:green", alpha=0.08)
        ax.text(min(x), max(hi, 1.0) * 0.9, "tracking pays", color="tab:green", va="top")
        ax.axvline(PAPER_SPACING, color="grey", ls=":", lw=0.8)
        site = cs[0]["site"]
        ax.set_title(f"{f} ({site['latitude']:.1f}°)")
        ax.set_xlabel("tube spacing D/P (paper: 50/69)")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("tracker E_net over A* (%): standby sun up, or asleep when idle")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=7, loc="lower center", ncol=3, frameon=False)
    fig.suptitle("Does tracking pay? Gain over the best fixed tilt (ours)")
    fig.tight_layout(rect=(0, 0.2, 1, 1))
    name = "tracking_gain_vs_spacing.png"
    fig.savefig(out / name, dpi=120)
    plt.close(fig)
    return [name]


# --------------------------------------------------------------------------- study


@dataclass
class Plan:
    """The cases (site and spacing, with their quasi-static figures) and the runs' files."""

    cases: list[dict]
    sets: list[str]
    days: int
    paths: dict[str, Path]
    out: Path
    #: The FMU runs of every case (:func:`tasks`).
    items: list[dict] = field(default_factory=list)
    #: Summary, report and figure again from ``out/runs.json``, nothing run.
    report_only: bool = False


def arguments(p) -> None:
    year_arguments(p, "results/design", many=True, sets="plant., controller., weather.")
    p.add_argument(
        "--spacing",
        nargs="+",
        type=float,
        metavar="D/P",
        help="tube diameter over pitch (default: 50/69, 0.5, 0.3)",
    )
    p.add_argument(
        "--report-only",
        action="store_true",
        help="make the summary, report and figure again from OUT/runs.json",
    )


def plan(args) -> Plan:
    """The arguments checked, each site's weather read and each case's quasi-static part."""
    out = Path(args.out or OUT)
    if args.report_only:
        return Plan([], [], 0, {}, out, report_only=True)
    days, spacings = args.days, tuple(args.spacing or SPACINGS)
    if not 1 <= days <= 365:
        raise ValueError(f"--days = {days}: 1 to 365")
    for dp in spacings:
        if not 0.0 < dp < 1.0:
            raise ValueError(
                f"--spacing {dp}: D/P must be in (0, 1) (tubes narrower than their pitch)"
            )
    sets = list(args.set or [])
    groups = _split_sets(sets)
    files = [Path(f).resolve() for f in (args.weather or pvlib_tmy3_files())]
    for f in files:
        if not f.is_file():
            raise FileNotFoundError(f"weather file not found or not a regular file: {f}")
    paths = default_paths(files[0])
    if not Path(paths["year_master"]).is_file():
        build_master()
    cases = []
    for f in files:
        weather = read_weather(paths["weather"], f, groups["weather"])
        check_site(groups["plant"], weather["site"], f)
        for dp in spacings:
            qs = quasi_static(weather, dp, groups["plant"], days)
            cases.append(
                {"key": _key(f, dp), "weather_file": str(f), "site": weather["site"], "qs": qs}
            )
    return Plan(cases, sets, days, paths, out, tasks(cases, sets, days))


def study_tasks(plan: Plan):
    """The FMU runs, longest first (the trackers, then the fixed mounts); then the run
    that checks the highest break-even standby power."""
    if plan.report_only:
        return
    items = plan.items
    order = sorted(range(len(items)), key=lambda i: items[i]["config"] == "A")
    done = yield master_batch(
        [(("run", i), items[i]) for i in order], plan.paths, "design", design_task, split=False
    )
    check = _breakeven_item(_summary(plan, done), plan)
    if check is not None:
        yield master_batch(
            [("check", check)], plan.paths, "break-even check", design_task, split=False
        )


def _results(plan: Plan, done: dict) -> list[dict]:
    return [done[("run", i)] for i in range(len(plan.items))]


def _summary(plan: Plan, done: dict) -> dict:
    return summarise(plan.cases, _results(plan, done), None)


def study_summary(plan: Plan, done: Done) -> dict:
    if plan.report_only:
        runs = json.loads((plan.out / "runs.json").read_text())
        return summarise(runs["cases"], runs["results"], runs["breakeven_check"])
    s = _summary(plan, done)
    s["breakeven_check"] = _breakeven_check(s, plan, done.get("check"))
    return s


def write_report(plan: Plan, s: dict, done: Done) -> None:
    """runs.json (the runs' totals, so the summary and report can be made again from them
    without running the year again), summary.json, REPORT.md and the figure."""
    if plan.report_only:
        write_outputs(s, plan.out)
        print(f"summary and report made again from {plan.out / 'runs.json'}")
        return
    runs = {
        "cases": plan.cases,
        "results": _results(plan, done),
        "breakeven_check": s["breakeven_check"],
    }
    _write(plan.out / "runs.json", json.dumps(_clean(_portable(runs)), indent=1) + "\n")
    write_outputs(s, plan.out)
    for c in s["cases"]:
        st = c["strategies"]
        print(
            f"{c['weather_file']} D/P {c['spacing']:.3f}: ceiling "
            f"{c['quasi_static_MJ']['ceiling_J']:.1f} MJ, A* {c['astar_tilt_deg']:.1f} deg "
            f"{st['Astar']['E_net_MJ']['fixed']:.1f} MJ; "
            + ", ".join(f"{n} {st[n]['headline']['gain_pct']:+.1f} %" for n in TRACKERS)
        )
    print(f"-> {plan.out}")


def _portable(x):
    """Weather files by name only: the runs' record holds no path of this machine."""
    if isinstance(x, dict):
        return {k: Path(v).name if k == "weather_file" else _portable(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_portable(v) for v in x]
    return x


def write_outputs(s: dict, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    figs = figures(s, out)
    _write(out / "summary.json", json.dumps(_clean(s), indent=1) + "\n")
    _write(out / "REPORT.md", report(s, figs))


def _write(path: Path, text: str) -> None:
    """Write through a temporary name, so an interrupted run leaves the old file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _breakeven_item(s: dict, plan: Plan) -> dict | None:
    """The run of the tracker case with the highest positive sun-up break-even at that
    P_standby (its E_net must equal A*'s: E_net is linear in P_standby along a fixed
    trajectory); None if no tracker breaks even."""
    best = _breakeven_best(s, plan.cases)
    if best is None:
        return None
    w, name, _c, case = best
    config, extra, mode = TRACKERS[name]
    return {
        "days": plan.days,
        "start_day": 0,
        "case": case["key"],
        "weather_file": case["weather_file"],
        "config": config,
        "strategy": name,
        "standby_mode": mode,
        "set": plan.sets
        + [f"plant.array.P={case['qs']['pitch_mm']!r}", f"plant.mech.P_standby={w!r}"]
        + extra,
    }


def _breakeven_best(s: dict, cases: list[dict]):
    best = None
    for c, case in zip(s["cases"], cases, strict=False):
        for name in ("B", "dual", "diffopt"):
            w = c["strategies"][name]["breakeven_P_standby_W"]["sun_up"]
            if w > 0 and (best is None or w > best[0]):
                best = (w, name, c, case)
    return best


def _breakeven_check(s: dict, plan: Plan, r: dict | None) -> dict:
    """The check run's E_net against A*'s."""
    best = _breakeven_best(s, plan.cases)
    if best is None or r is None:
        return {"note": "no tracker strategy breaks even at any positive standby power"}
    w, name, c, case = best
    e_net, e_astar = r["totals"]["E_net"], c["strategies"]["Astar"]["E_net_MJ"]["fixed"] * 1e6
    return {
        "strategy": name,
        "case": case["key"],
        "P_standby_W": w,
        "E_net_MJ": e_net / 1e6,
        "E_net_Astar_MJ": e_astar / 1e6,
        "rel_diff": abs(e_net - e_astar) / e_astar,
    }


STUDY = Study(
    name="design",
    help="does tracking pay? ceiling, best fixed tilt, strategies "
    "and break-even per site and spacing: results/design/",
    arguments=arguments,
    plan=plan,
    tasks=study_tasks,
    summarise=study_summary,
    report=write_report,
)
