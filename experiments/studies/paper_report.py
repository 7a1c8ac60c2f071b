"""REPORT.md of ``python -m experiments paper``: the paper's table, the differences, and
the practitioner's sections (:mod:`.practitioner_report`), from the summary alone."""

from __future__ import annotations

import datetime
import platform
from pathlib import Path

import numpy as np

from ..common import PAPER, PROVENANCE, PROVENANCE_TEXT, write_atomic
from ..engine.master import Options
from . import practitioner_report
from .design_day import (
    DOSE_LABEL,
    T_BAND_LABEL,
    T_OVER_LABEL,
    value,
)
from .paper_setup import COND_FIGURES, FLAT_REL, SYMBOLS, VERSIONS


def report_rows(s: dict) -> list[tuple]:
    """(quantity, paper, checked against, ours, tolerance, within, note) for every row of
    MODEL.md section 10.  The paper column holds only figures the paper prints; the
    "checked against" column says where the target comes from (printed, implied, or this
    model's own figure)."""
    n, mc = s["nominal"], s["monte_carlo"]

    def row(label, key, ours, fmt="{:.1f}", unit=None):
        paper, tol, u = PAPER[key]
        unit = u if unit is None else unit
        ok = abs(ours - paper) <= tol + 1e-12
        tol_unit = "pp" if unit == "%" else unit  # tolerances on percentages are points
        tol_txt = "exactly" if tol == 0 else f"±{tol:.{2 if tol < 1 else 1}f} {tol_unit}".rstrip()
        given = f"{fmt.format(paper)} {unit}".rstrip()
        printed = f"{given} (paper)" if PROVENANCE[key] == "paper" else "not printed"
        target = (
            "the paper's"
            if PROVENANCE[key] == "paper"
            else f"{given} ({PROVENANCE_TEXT[PROVENANCE[key]]})"
        )
        note = "" if ok else f"outside by {abs(ours - paper) - tol:.3g} {tol_unit}".rstrip()
        return (
            label,
            printed,
            target,
            f"{fmt.format(ours)} {unit}".rstrip(),
            tol_txt,
            "yes" if ok else "**no**",
            note,
        )

    def fixed(label, printed, ours, tol_txt, within):
        return (label, printed, "the paper's", ours, tol_txt, within, "")

    best, shape = s["grid_best"], s["grid_shape"]
    ke = "(knife-edge count)"
    rows = [
        row("daily net energy, Baseline A (fixed)", "E_net_A_implied", n["A"]["E_net_kJ"]),
        row(f"time above I_sat {ke}, Baseline A", "t_over_A", n["A"]["t_over_h"], "{:.2f}"),
        row("daily net energy, dual-mode", "E_net_dual", n["dual"]["E_net_kJ"]),
        row("gain over Baseline A (fixed)", "gain_vs_A", s["gain_vs_A_pct"], "{:+.1f}", "%"),
        row("gain over Baseline B (tracking)", "gain_vs_B", s["gain_vs_B_pct"], "{:+.1f}", "%"),
        row("standby loss, Baseline B", "E_standby", n["B"]["E_standby_kJ"]),
        row("standby loss, dual-mode", "E_standby", n["dual"]["E_standby_kJ"]),
        row(f"exposure above I_sat {ke}, Baseline B", "t_over_B", n["B"]["t_over_h"], "{:.2f}"),
        row(
            f"exposure above I_sat {ke}, dual-mode", "t_over_dual", n["dual"]["t_over_h"], "{:.2f}"
        ),
        row("Mode II duration", "mode2", n["dual"]["mode2_h"], "{:.2f}"),
        row("mode switches per day (clean)", "switches", n["dual"]["switches"], "{:d}"),
        row(
            "mode switches per day (σ = 50 W/m² noise)",
            "switches_noise",
            s["noise"]["switches"],
            "{:d}",
        ),
        row("noon peak of I_eff, dual-mode", "I_eff_peak", n["dual"]["I_eff_peak"], "{:.0f}"),
        row("grid optimum, net energy", "grid_best", best["E_net_kJ"]),
        fixed(
            "grid optimum, location",
            "P = 75, L = 250 (paper)",
            f"P = {best['P']:g}, L = {best['L']:g}",
            "P = 75 with L ≤ 275",
            "yes" if best["P"] == 75 and best["L"] <= 275 else "**no**",
        ),
        fixed(
            "grid: surface rises with P",
            "yes (paper)",
            "yes" if shape["rises_with_P"] else "no",
            "at every L",
            "yes" if shape["rises_with_P"] else "**no**",
        ),
        fixed(
            "grid: flat for L ≤ 275",
            "yes (paper)",
            f"max spread {100 * shape['flat_max_rel_spread']:.2f} %",
            f"spread ≤ {100 * FLAT_REL:.0f} %",
            "yes" if shape["flat_for_small_L"] else "**no**",
        ),
        fixed(
            "grid: falls beyond L = 275",
            "yes (paper)",
            "yes" if shape["falls_beyond_L"] else "no",
            "strictly, at every P",
            "yes" if shape["falls_beyond_L"] else "**no**",
        ),
        row("Monte Carlo gain over A, mean", "mc_vs_A_mean", mc["vs_A"]["mean"], "{:+.1f}", "%"),
        fixed(
            "Monte Carlo gain over A, std (min…max)",
            "1.8 % (2.9…10.0) (paper)",
            f"{mc['vs_A']['std']:.1f} % ({mc['vs_A']['min']:.1f}…{mc['vs_A']['max']:.1f})",
            "positive in every trial",
            "yes" if mc["all_positive_A"] else "**no**",
        ),
        row("Monte Carlo gain over B, mean", "mc_vs_B_mean", mc["vs_B"]["mean"], "{:+.1f}", "%"),
        fixed(
            "Monte Carlo gain over B, std (min…max)",
            "3.1 % (10.0…20.7) (paper)",
            f"{mc['vs_B']['std']:.1f} % ({mc['vs_B']['min']:.1f}…{mc['vs_B']['max']:.1f})",
            "positive in every trial",
            "yes" if mc["all_positive_B"] else "**no**",
        ),
        row("P_max = 0.54 W/m², dual-mode", "pmax_dual", s["pmax_low"]["dual"]),
        row("P_max = 0.54 W/m², Baseline B", "pmax_B", s["pmax_low"]["B"]),
        row("P_max = 0.54 W/m², Baseline A", "pmax_A", s["pmax_low"]["A"]),
        fixed(
            "duty cycle (dual-mode)",
            "0.21 % (paper)",
            f"{n['dual']['duty_cycle_pct']:.2f} %",
            "not a target",
            "n/a",
        ),
        fixed(
            "peak mechanical driving power (dual-mode)",
            "9.5 W (paper)",
            f"{s['P_mech_peak_W']:.2f} W",
            "not a target",
            "n/a",
        ),
    ]
    return rows


def exposure_lines(s: dict) -> list[str]:
    """The exposure figures the report leads with: dose and banded hours (ours; the paper
    prints neither), the knife-edge count beside the paper's."""
    n, band = s["nominal"], s["exposure"]["band_W_m2"]
    paper_t = {
        "A": "not printed",
        "B": f"{PAPER['t_over_B'][0]:.2f} h (paper)",
        "dual": f"{PAPER['t_over_dual'][0]:.2f} h (paper)",
    }
    lines = [
        "## Exposure",
        "",
        "The paper judges exposure by the time with I_eff above I_sat. In Mode II the controller "
        "holds I_eff at exactly I_sat, so that count sits on a knife-edge (MODEL.md section 7); "
        "the "
        "figures to judge exposure by are the dose H_over = ∫ max(0, I_eff − I_sat) dt and the "
        "time "
        f"above I_sat + {band:g} W/m² (the paper's regulation band). The paper prints neither: "
        "every "
        "figure in the first two columns is ours.",
        "",
        f"| configuration | {DOSE_LABEL} (ours) | {T_BAND_LABEL.format(band=band)} (ours) | "
        f"{T_OVER_LABEL} (ours) | {T_OVER_LABEL}, paper |",
        "|---|---|---|---|---|",
    ]
    names = {"A": "Baseline A (fixed)", "B": "Baseline B (tracking)", "dual": "dual-mode"}
    for c in ("A", "B", "dual"):
        r = n[c]
        lines.append(
            f"| {names[c]} | {r['H_over_kJm2']:.1f} kJ/m² | {r['t_over_band_h']:.2f} h | "
            f"{r['t_over_h']:.2f} h | {paper_t[c]} |"
        )
    e = s["exposure"]
    lines += [
        "",
        f"Dose reduction of the dual mode (ours): **{e['dose_reduction_dual_vs_B_pct']:.1f} %** "
        f"against Baseline B, {e['dose_reduction_dual_vs_A_pct']:.1f} % against Baseline A.",
        "",
    ]
    return lines


def version_lines(s: dict) -> list[str]:
    """The nominal day under both stick-slip rules, side by side (all figures ours)."""
    v = s["versions"]
    lines = [
        "## The two stick-slip rules side by side",
        "",
        "`mech.stiction` = 2 (event-located stops, the default, v2) and = 1 (end-of-substep "
        "capture, "
        "this model's first version, v1); MODEL.md section 6. Every figure is ours. The report "
        "above "
        f"uses {s['stiction']['nominal']}.",
        "",
        "| figure | A, v1 | A, v2 | B, v1 | B, v2 | dual, v1 | dual, v2 |",
        "|---|---|---|---|---|---|---|",
    ]
    rows = (
        ("net energy E_net (kJ)", "E_net_kJ", "{:.2f}"),
        (f"{T_OVER_LABEL} (h)", "t_over_h", "{:.3f}"),
        (T_BAND_LABEL.format(band=s["exposure"]["band_W_m2"]) + " (h)", "t_over_band_h", "{:.3f}"),
        ("dose H_over (kJ/m²)", "H_over_kJm2", "{:.1f}"),
        ("moving time t_moving (s)", "t_moving_s", "{:.0f}"),
        ("mode switches", "switches", "{:d}"),
        ("Mode II duration (h)", "mode2_h", "{:.3f}"),
    )
    for label, k, fmt in rows:
        cells = [fmt.format(v[ver][c][k]) for c in ("A", "B", "dual") for ver in ("v1", "v2")]
        lines.append(f"| {label} | {' | '.join(cells)} |")
    lines.append(
        f"| gain over A / over B (%) | | | | | {v['v1']['gain_vs_A_pct']:+.2f} / "
        f"{v['v1']['gain_vs_B_pct']:+.2f} | {v['v2']['gain_vs_A_pct']:+.2f} / "
        f"{v['v2']['gain_vs_B_pct']:+.2f} |"
    )
    lines.append("")
    return lines


def conditioning_lines(s: dict) -> list[str]:
    """The conditioning and convergence tables."""
    c, cv = s["conditioning"], s["convergence"]
    band = s["exposure"]["band_W_m2"]
    eps = ", ".join(f"{e:+.0e}" for e in c["rel_perturbation"][1:])
    lines = [
        "## Conditioning",
        "",
        "The nominal dual-mode design day with "
        f"{' or '.join(SYMBOLS.get(n, n) for n in c['parameters'])} "
        f"scaled by (1 + ε), ε = {eps} — perturbations far below any physical meaning, of the "
        "size of "
        "round-off in a different implementation. Each cell is the spread (largest minus smallest "
        f"value) over the nominal run and the {len(c['rel_perturbation']) - 1} perturbed ones; "
        "E_net, "
        "H_over and t_moving also relative to the nominal value. All figures ours.",
        "",
        f"| rule | perturbed | E_net | {T_OVER_LABEL} | time above I_sat + {band:g} W/m² | dose "
        "H_over | "
        "t_moving | switches |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for v in VERSIONS:
        for name in (*c["parameters"], "all"):
            sp = c[v][name]["spread"]
            label = "any of the three" if name == "all" else name
            lines.append(
                f"| {v} | {label} | {sp['E_net_kJ'] * 1e3:.3g} J "
                f"({sp['E_net_kJ_rel_pct'] / 100:.1e}) | "
                f"{sp['t_over_h']:.3f} h | {sp['t_over_band_h']:.3f} h | "
                f"{sp['H_over_kJm2'] * 1e3:.3g} J/m² ({sp['H_over_kJm2_rel_pct']:.3g} %) | "
                f"{sp['t_moving_s']:.1f} s ({sp['t_moving_s_rel_pct']:.2g} %) | "
                f"{sp['switches']:.0f} |"
            )
    all1, all2 = c["v1"]["all"]["spread"], c["v2"]["all"]["spread"]
    lines += [
        "",
        f"Under v1 the knife-edge count moves by up to {all1['t_over_h']:.2f} h and t_moving by "
        f"{all1['t_moving_s_rel_pct']:.0f} %: which of two regimes the Mode II loop takes "
        "(stick-slip "
        "bursts, or sliding just behind β_ref with I_eff a fraction of a W/m² above I_sat) "
        "depends on "
        "round-off at the breakaway threshold, because a stop is only recognised at the end of a "
        f"substep. Under v2 the same perturbations move it by {all2['t_over_h']:.3f} h, t_moving "
        "by "
        f"{all2['t_moving_s_rel_pct']:.2g} %, the dose by {all2['H_over_kJm2_rel_pct']:.2g} % and "
        "E_net by "
        f"{all2['E_net_kJ_rel_pct'] / 100:.1e} (relative).",
        "",
    ]
    if "mech.K_v" in c["parameters"]:
        lines += [model_bounds_text(c["v2"]["mech.K_v"]["max_dev"]), ""]
    lines += [
        "### Convergence in the substep",
        "",
        "The nominal dual-mode day at `mech.h` = "
        + ", ".join(f"{h:g}" for h in cv["h"])
        + " s (1 s communication step). All figures ours.",
        "",
        f"| rule | h (s) | E_net (kJ) | {T_OVER_LABEL} (h) | time above I_sat + {band:g} W/m² (h) "
        "| "
        "dose H_over (kJ/m²) | t_moving (s) | switches |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for v in VERSIONS:
        for i, h in enumerate(cv["h"]):
            r = {k: x[i] for k, x in cv[v].items()}
            lines.append(
                f"| {v} | {h:g} | {r['E_net_kJ']:.3f} | {r['t_over_h']:.3f} | "
                f"{r['t_over_band_h']:.3f} | {r['H_over_kJm2']:.2f} | {r['t_moving_s']:.0f} | "
                f"{r['switches']} |"
            )
    lines += ["", convergence_text(cv, c), ""]
    return lines


#: The time counters add whole substeps where a threshold is crossed, a handful of times a
#: day: a change of up to ten 0.1 s substeps with h is their resolution, not a trend.
COUNTER_RESOLUTION_S = 1.0
FIGURE_NAMES = {
    "E_net_kJ": "E_net",
    "t_over_h": "the knife-edge count",
    "t_over_band_h": "the banded time",
    "H_over_kJm2": "the dose",
    "t_moving_s": "t_moving",
}
#: What MODEL.md section 6 says K_v * (1 + 1e-12 ... 1e-8) moves the nominal dual-mode
#: figures by under the event-located rule (in an independent implementation of its text).
MODEL_K_V_BOUNDS = {
    "t_over_h": (0.01, "h", "the knife-edge count"),
    "t_moving_s_rel_pct": (2.0, "%", "t_moving"),
    "H_over_kJm2_rel_pct": (0.01, "%", "the dose"),
    "E_net_kJ_rel_pct": (1e-4, "%", "E_net"),
}


def model_bounds_text(max_dev: dict) -> str:
    """The largest change from nominal under a K_v perturbation (v2) against MODEL.md's."""
    parts = []
    for k, (bound, unit, name) in MODEL_K_V_BOUNDS.items():
        x = max_dev[k]
        verdict = "within" if x <= bound else f"**above it by {x - bound:.2g} {unit}**"
        shown = f"{x:.2g} {unit}" if k != "E_net_kJ_rel_pct" else f"{x / 100:.2g} relative"
        limit = f"{bound:g} {unit}" if k != "E_net_kJ_rel_pct" else f"{bound / 100:g} relative"
        parts.append(f"{name} {shown} (MODEL.md: ≤ {limit}; {verdict})")
    return (
        "Against MODEL.md section 6 (v2, K_v, largest change from the nominal run): "
        + "; ".join(parts)
        + ". Not tuned."
    )


def convergence_text(cv: dict, c: dict | None = None) -> str:
    """How far each figure moves from one h to the next, in words."""
    parts = []
    for v in VERSIONS:
        d = {k: np.abs(np.diff(cv[v][k])) for k in COND_FIGURES}
        parts.append(
            f"{v}: between successive h, E_net moves by "
            f"{' and '.join(f'{x * 1e3:.3g} J' for x in d['E_net_kJ'])}, "
            f"the knife-edge count by {' and '.join(f'{x:.3f}' for x in d['t_over_h'])} h, "
            f"the banded time by {' and '.join(f'{x:.3f}' for x in d['t_over_band_h'])} h, "
            f"the dose by {' and '.join(f'{x * 1e3:.3g}' for x in d['H_over_kJm2'])} J/m² and "
            f"t_moving by {' and '.join(f'{x:.0f}' for x in d['t_moving_s'])} s"
        )
        if c is not None:
            spread = c[v]["all"]["spread"]
            floor = {
                "t_over_h": COUNTER_RESOLUTION_S / 3600.0,
                "t_over_band_h": COUNTER_RESOLUTION_S / 3600.0,
                "t_moving_s": COUNTER_RESOLUTION_S,
            }
            inside = [
                k
                for k in COND_FIGURES
                if d[k].size and d[k].max() <= max(spread[k], floor.get(k, 0.0))
            ]
            wide = spread["t_moving_s_rel_pct"] > 10.0
            parts[-1] += (
                (
                    " — every change within that rule's round-off spread above (time counters: "
                    f"or within {COUNTER_RESOLUTION_S:g} s)"
                    + (
                        f" (which is {spread['t_moving_s_rel_pct']:.0f} % of t_moving and "
                        f"{spread['t_over_h']:.2f} h of the knife-edge count, so these figures "
                        "cannot show convergence)"
                        if wide
                        else ""
                    )
                )
                if len(inside) == len(COND_FIGURES)
                else " — changes larger than that rule's round-off spread in "
                + ", ".join(FIGURE_NAMES[k] for k in COND_FIGURES if k not in inside)
            )
    return "; ".join(parts) + "."


def differences(s: dict, rows: list[tuple]) -> list[str]:
    """One paragraph per difference from the paper, with the measured numbers."""
    n = s["nominal"]
    e_a, e_b, e_d = (n[c]["E_net_kJ"] for c in ("A", "B", "dual"))
    b_paper = PAPER["E_net_dual"][0] / (1 + PAPER["gain_vs_B"][0] / 100)
    a_paper = PAPER["E_net_dual"][0] / (1 + PAPER["gain_vs_A"][0] / 100)
    out = [
        '**Provenance.** "paper" marks a figure printed in the paper\'s text or tables; "implied '
        "by "
        'the paper" one that follows from printed figures; everything else is ours. The paper '
        "prints "
        f"no Baseline A energy or exposure: its +6.3 % over A implies A = {a_paper:.1f} kJ, and "
        f"{PAPER['E_net_A'][0]:.1f} kJ and {PAPER['t_over_A'][0]:.2f} h are this model's figures "
        f"(ours now: {e_a:.1f} kJ, {n['A']['t_over_h']:.2f} h). The doses and banded hours are "
        "ours.",
        f"**Gain over Baseline B.** Ours is {s['gain_vs_B_pct']:+.2f} % against the paper's +14.9 "
        "% "
        f"(MODEL.md expects about 1.3 pp less). The dual-mode yield ({e_d:.1f} kJ) and Baseline A "
        f"({e_a:.1f} kJ) match the paper (its figures imply A = {a_paper:.1f} kJ), so the gap "
        "sits in "
        f"Baseline B: the paper's +14.9 % implies B = {b_paper:.1f} kJ, ours is {e_b:.1f} kJ "
        f"({e_b - b_paper:+.1f} kJ). Our B loses only {n['B']['E_drive_kJ']:.2f} kJ to driving, "
        "so a "
        f"{e_b - b_paper:.0f} kJ difference cannot be a drive-loss effect within this model; the "
        "paper does "
        f"not give enough detail (drive-power law, exact B trajectory) to locate it. Not tuned.",
        f"**Duty cycle.** Ours is {n['dual']['duty_cycle_pct']:.2f} % (dual-mode, t_moving = "
        f"{n['dual']['t_moving_s']:.0f} s) and {n['B']['duty_cycle_pct']:.2f} % (Baseline B), "
        "against the "
        "paper's 0.21 %. The velocity servo with Stribeck stiction moves in short stick-slip "
        "bursts whenever "
        f"the PID command exceeds the breakaway torque (|K_v u| > τ_s, i.e. an error of about "
        f"{s['breakaway_error_deg']:.2f}°), and t_moving is the total length of the slipping "
        "pieces — the "
        "paper does not say how its duty cycle was measured. The driving energy is tiny either "
        "way.",
        f"**Peak driving power.** Ours is {s['P_mech_peak_W']:.2f} W mechanical "
        f"({n['dual']['P_drive_peak_W']:.2f} W electrical at η_drive = {s['eta_drive']:.2f}), "
        "sampled at the "
        "1 s communication points, against the paper's 9.5 W. The paper does not state its "
        "drive-power law; "
        "this model's P_drive = max(0, τ_drive·ω)/η with a velocity servo gives a lower peak "
        "(MODEL.md "
        f"section 10 says so). Not tuned.",
        "**Knife-edge exposure.** The paper's dual-mode exposure (3.08 h) counts time with I_eff "
        "> I_sat "
        f"while the controller regulates I_eff to I_sat; ours is {n['dual']['t_over_h']:.2f} h, "
        "but only "
        f"{n['dual']['t_over_band_h']:.2f} h of it is more than {s['exposure']['band_W_m2']:g} "
        "W/m² above "
        f"I_sat, and the dose is {n['dual']['H_over_kJm2']:.1f} kJ/m² against "
        f"{n['B']['H_over_kJm2']:.0f} "
        f"kJ/m² for Baseline B. Under the first stick-slip rule (v1) the count is ill-conditioned "
        "(section Conditioning); under v2 it is stable, but it still weighs 0.1 W/m² above I_sat "
        "like "
        f"400 W/m², so it is reported, not used to judge exposure.",
    ]
    mc = s["monte_carlo"]
    out.append(
        f"**Monte Carlo spread.** Means {mc['vs_A']['mean']:+.2f} % (A) and "
        f"{mc['vs_B']['mean']:+.2f} % (B), "
        f"std {mc['vs_A']['std']:.2f} / {mc['vs_B']['std']:.2f} pp against the paper's 1.8 / 3.1 "
        "pp; "
        f"the spread depends on the paper's unstated sampling details (one factor per parameter, "
        f"numpy default_rng({mc['seed']}) here, so the individual trials cannot match the paper's)."
    )
    flagged = [r for r in rows if r[5] == "**no**"]
    for r in flagged:
        by = f" ({r[6]})" if r[6] else ""
        target = r[1] if r[2] == "the paper's" else r[2]
        out.append(
            f"**Outside tolerance: {r[0]}.** Target {target}, ours {r[3]}, tolerance {r[4]}{by}. "
            f"Not tuned; to be investigated."
        )
    return out


def setting(base: dict, window: Options) -> str:
    """The nominal case in words: date, site, window, geometry (from the FMU defaults
    unless overridden)."""
    v = {
        n: value(base, "plant", n)
        for n in (
            "site.day_of_year",
            "site.latitude",
            "site.longitude",
            "site.utc_offset",
            "array.P",
            "linkage.L",
            "mech.h",
        )
    }
    day = datetime.date(2025, 1, 1) + datetime.timedelta(days=int(v["site.day_of_year"]) - 1)

    def clock(t: float) -> str:
        return f"{int(t // 3600) % 24:02d}:{int(t % 3600 // 60):02d}"

    lat, lon = v["site.latitude"], v["site.longitude"]
    return (
        f"{day.day} {day:%B}, {abs(lat):g}° {'N' if lat >= 0 else 'S'}, "
        f"{abs(lon):g}° {'E' if lon >= 0 else 'W'}, {clock(window.start)}–{clock(window.stop)} "
        f"UTC{v['site.utc_offset']:+g}, P = {v['array.P']:g} mm, L = {v['linkage.L']:g} mm unless "
        f"stated. Sweeps use a {window.comm_step:g} s communication step (the plant substeps "
        f"internally at {v['mech.h']:g} s)."
    )


def write_report(s: dict, out: Path, n_sims: int, backend: str, nominal: str) -> Path:
    rows = report_rows(s)
    practice = practitioner_report.report(s)
    lines = [
        "# Reproduction of the paper's numbers (MODEL.md section 10)",
        "",
        f"Generated by `python -m experiments paper` (backend: {backend}; {n_sims} day simulations "
        f"on {platform.machine()}, {s['workers']} workers; the wall time is in `run.log`, not "
        "committed). Energies per day, "
        f"{nominal} "
        f"Stick-slip rule: `mech.stiction` = {s['stiction']['values'][s['stiction']['nominal']]} "
        f"({s['stiction']['nominal']}, event-located stops) unless stated.",
        "",
    ]
    lines += practice["findings"]
    lines += exposure_lines(s)
    lines += [
        "## MODEL.md section 10",
        "",
        "The paper column holds only what the paper prints (MODEL.md section 10); the column "
        "after it is the figure each row is checked against, with its provenance.",
        "",
        "| quantity | paper | checked against | ours | tolerance | within |",
        "|---|---|---|---|---|---|",
    ]
    lines += [f"| {' | '.join(r[:6])} |" for r in rows]
    lines += [
        "",
        "Figures: `fig7_tracking.png`, `fig8_irradiance.png`, `fig9_canyon.png`, "
        "`fig10_grid.png`, `fig11_energy_budget.png`, `fig12_monte_carlo.png` (all ours, drawn "
        "after "
        "the paper's Figs. 7-12), `fig13_break_even.png`, `fig14_sensitivity.png`, "
        "`fig15_noise.png` "
        "(ours, no counterpart in the paper). Numbers: `summary.json`.",
        "",
    ]
    lines += practice["practice"]
    lines += version_lines(s)
    lines += conditioning_lines(s)
    lines += ["## Differences from the paper", ""]
    for para in differences(s, rows) + practice["notes"]:
        lines += [para, ""]
    path = out / "REPORT.md"
    write_atomic(path, "\n".join(lines))
    return path
