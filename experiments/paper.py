"""``python -m experiments paper``: everything of MODEL.md section 10.

Runs the nominal day, Fig. 9 (canyon factor for three pitches), the 7 x 9 (P, L) grid
(Fig. 10), the Monte Carlo study (Fig. 12), the sensor-noise run and the P_max = 0.54
bound, on a pool of two workers, then writes ``results/paper/REPORT.md``,
``results/paper/summary.json`` and the figures.
"""

from __future__ import annotations

import datetime
import json
import platform
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import figures
from .common import PAPER, REPO, gain_pct
from .design_day import eta_drive, i_sat, value
from .master import Options, merge
from .sweep import run_tasks, tasks_for_all

OUT = REPO / "results" / "paper"

GRID_P = [63.0, 65.0, 67.0, 69.0, 71.0, 73.0, 75.0]
GRID_L = [200.0, 225.0, 250.0, 275.0, 300.0, 325.0, 350.0, 375.0, 400.0]
FIG9_P = [63.0, 69.0, 75.0]
MC_N, MC_SEED, MC_SPREAD = 100, 42, 0.10
NOISE = {"sensor.noise_sigma": 50.0, "sensor.noise_seed": 7,
         "sensor.noise_start": 43200.0, "sensor.noise_stop": 45000.0}
PMAX_LOW = 0.54
#: "Flat for L <= 275": spread of E_net over L in {200..275} at each P, relative to its
#: mean, no larger than the +-1 % that MODEL.md allows on the grid optimum itself.
FLAT_L, FLAT_REL = 275.0, 0.01
#: Round-off-sized perturbations of the servo gain K_v (relative) to measure how well
#: conditioned each nominal dual-mode figure is.
SENSITIVITY_EPS = (-1e-8, -1e-10, -1e-12, 1e-12, 1e-10, 1e-8)


@dataclass
class Study:
    """Sizes of the studies (reduced for tests)."""
    grid_p: tuple = tuple(GRID_P)
    grid_l: tuple = tuple(GRID_L)
    mc_n: int = MC_N
    mc_seed: int = MC_SEED


# --------------------------------------------------------------------------- tasks

def monte_carlo_overrides(n: int, seed: int, base: dict) -> list[dict]:
    """n override sets with I_sat (plant and controller together), eta_drive and P
    each scaled by an independent U(0.9, 1.1) factor."""
    rng = np.random.default_rng(seed)
    factors = rng.uniform(1 - MC_SPREAD, 1 + MC_SPREAD, size=(n, 3))
    isat0, eta0, p0 = (value(base, "plant", n) for n in ("bio.I_sat", "mech.eta_drive", "array.P"))
    isat0_ctrl = value(base, "controller", "I_sat")
    out = []
    for f_isat, f_eta, f_p in factors:
        out.append(merge(base, {
            "plant": {"bio.I_sat": isat0 * f_isat, "mech.eta_drive": eta0 * f_eta, "array.P": p0 * f_p},
            "controller": {"I_sat": isat0_ctrl * f_isat},
        }))
    return out


def build_tasks(base: dict, study: Study, window: Options) -> list:
    """Every simulation of the paper, long ones first so the two workers stay busy."""
    sweep = Options(window.start, window.stop, window.comm_step, plant_substeps=1, record=False)
    recorded = Options(window.start, window.stop, window.comm_step, plant_substeps=1, record=True)
    tasks = tasks_for_all("nominal", base, recorded)
    tasks += [(("grid", p, l), "dual", merge(base, {"plant": {"array.P": p, "linkage.L": l}}), sweep)
              for p in study.grid_p for l in study.grid_l]
    mc = monte_carlo_overrides(study.mc_n, study.mc_seed, base)
    for c in ("B", "dual", "A"):
        tasks += [(("mc", i, c), c, o, sweep) for i, o in enumerate(mc)]
    tasks.append((("noise",), "dual", merge(base, {"plant": NOISE}), sweep))
    tasks += tasks_for_all("pmax", merge(base, {"plant": {"bio.P_max": PMAX_LOW}}), sweep)
    k_v = value(base, "plant", "mech.K_v")
    tasks += [(("sens", eps), "dual", merge(base, {"plant": {"mech.K_v": k_v * (1 + eps)}}), recorded)
              for eps in SENSITIVITY_EPS]
    fig9 = Options(window.start, window.stop, comm_step=60.0, record=True)
    tasks += [(("fig9", p), "A", merge(base, {"plant": {"array.P": p}}), fig9) for p in FIG9_P]
    return tasks


# --------------------------------------------------------------------------- analysis

def stats(x: np.ndarray) -> dict[str, float]:
    return {"mean": float(x.mean()), "std": float(x.std(ddof=1)) if x.size > 1 else 0.0,
            "min": float(x.min()), "max": float(x.max())}


def summarise(res: dict, study: Study) -> dict:
    """summary.json content from the task results."""
    nominal = {c: res[("nominal", c)] for c in ("A", "B", "dual")}
    keys = ("E_net_kJ", "E_bio_kJ", "E_drive_kJ", "E_standby_kJ", "t_over_h")
    s: dict = {"nominal": {c: {k: r.summary()[k] for k in keys} for c, r in nominal.items()}}
    d = nominal["dual"].summary()
    s["nominal"]["dual"].update({k: d[k] for k in ("switches", "mode2_h", "I_eff_peak", "t_moving_s",
                                                    "P_drive_peak_W", "duty_cycle_pct")})
    s["nominal"]["B"].update({k: nominal["B"].summary()[k]
                              for k in ("switches", "t_moving_s", "P_drive_peak_W", "duty_cycle_pct")})
    s["gain_vs_A_pct"] = gain_pct(nominal["dual"].E_net, nominal["A"].E_net)
    s["gain_vs_B_pct"] = gain_pct(nominal["dual"].E_net, nominal["B"].E_net)
    grid = [{"P": p, "L": l, "E_net_kJ": res[("grid", p, l)].E_net / 1e3}
            for p in study.grid_p for l in study.grid_l]
    s["grid"] = grid
    s["grid_best"] = max(grid, key=lambda g: g["E_net_kJ"])
    s["grid_shape"] = grid_shape(study, grid)
    ga = np.array([gain_pct(res[("mc", i, "dual")].E_net, res[("mc", i, "A")].E_net) for i in range(study.mc_n)])
    gb = np.array([gain_pct(res[("mc", i, "dual")].E_net, res[("mc", i, "B")].E_net) for i in range(study.mc_n)])
    s["monte_carlo"] = {"n": study.mc_n, "seed": study.mc_seed, "vs_A": stats(ga), "vs_B": stats(gb),
                        "all_positive_A": bool((ga > 0).all()), "all_positive_B": bool((gb > 0).all()),
                        "gains_vs_A": ga.tolist(), "gains_vs_B": gb.tolist()}
    noise = res[("noise",)]
    s["noise"] = {"switches": noise.switches, "E_net_kJ": noise.E_net / 1e3, **NOISE}
    s["pmax_low"] = {c: res[("pmax", c)].E_net / 1e3 for c in ("A", "B", "dual")}
    runs = [nominal["dual"]] + [res[("sens", eps)] for eps in SENSITIVITY_EPS]
    s["sensitivity"] = {"K_v_rel_perturbation": [0.0, *SENSITIVITY_EPS],
                        **{k: [r.summary()[k] for r in runs]
                           for k in ("E_net_kJ", "t_over_h", "t_moving_s", "mode2_h", "switches",
                                     "I_eff_peak")}}
    return s


def grid_shape(study: Study, grid: list[dict]) -> dict:
    """The qualitative claims on the (P, L) surface, measured."""
    e = np.array([[g["E_net_kJ"] for g in grid if g["P"] == p] for p in study.grid_p])  # [P, L]
    ls = np.array(study.grid_l)
    rises_with_p = bool((np.diff(e, axis=0) > 0).all())
    flat = ls <= FLAT_L
    spread = (e[:, flat].max(axis=1) - e[:, flat].min(axis=1)) / e[:, flat].mean(axis=1)
    beyond = ls >= FLAT_L
    falls_beyond = bool((np.diff(e[:, beyond], axis=1) < 0).all()) if beyond.sum() > 1 else False
    return {"rises_with_P": rises_with_p, "flat_max_rel_spread": float(spread.max()) if flat.any() else None,
            "flat_for_small_L": bool(flat.any() and spread.max() <= FLAT_REL),
            "falls_beyond_L": bool(falls_beyond)}


# --------------------------------------------------------------------------- report

def report_rows(s: dict) -> list[tuple]:
    """(quantity, paper, ours, tolerance, within) for every row of MODEL.md section 10."""
    n, mc = s["nominal"], s["monte_carlo"]

    def row(label, key, ours, fmt="{:.1f}", unit=None):
        paper, tol, u = PAPER[key]
        unit = u if unit is None else unit
        ok = abs(ours - paper) <= tol + 1e-12
        tol_unit = "pp" if unit == "%" else unit      # tolerances on percentages are points
        tol_txt = "exactly" if tol == 0 else f"±{tol:.{2 if tol < 1 else 1}f} {tol_unit}".rstrip()
        return (label, f"{fmt.format(paper)} {unit}".rstrip(), f"{fmt.format(ours)} {unit}".rstrip(),
                tol_txt, "yes" if ok else "**no**")

    best, shape = s["grid_best"], s["grid_shape"]
    rows = [
        row("daily net energy, Baseline A (fixed)", "E_net_A", n["A"]["E_net_kJ"]),
        row("exposure above I_sat, Baseline A", "t_over_A", n["A"]["t_over_h"], "{:.2f}"),
        row("daily net energy, dual-mode", "E_net_dual", n["dual"]["E_net_kJ"]),
        row("gain over Baseline A (fixed)", "gain_vs_A", s["gain_vs_A_pct"], "{:+.1f}", "%"),
        row("gain over Baseline B (tracking)", "gain_vs_B", s["gain_vs_B_pct"], "{:+.1f}", "%"),
        row("standby loss, Baseline B", "E_standby", n["B"]["E_standby_kJ"]),
        row("standby loss, dual-mode", "E_standby", n["dual"]["E_standby_kJ"]),
        row("exposure above I_sat, Baseline B", "t_over_B", n["B"]["t_over_h"], "{:.2f}"),
        row("exposure above I_sat, dual-mode", "t_over_dual", n["dual"]["t_over_h"], "{:.2f}"),
        row("Mode II duration", "mode2", n["dual"]["mode2_h"], "{:.2f}"),
        row("mode switches per day (clean)", "switches", n["dual"]["switches"], "{:d}"),
        row("mode switches per day (σ = 50 W/m² noise)", "switches_noise", s["noise"]["switches"], "{:d}"),
        row("noon peak of I_eff, dual-mode", "I_eff_peak", n["dual"]["I_eff_peak"], "{:.0f}"),
        row("grid optimum, net energy", "grid_best", best["E_net_kJ"]),
        ("grid optimum, location", "P = 75, L = 250", f"P = {best['P']:g}, L = {best['L']:g}",
         "P = 75 with L ≤ 275", "yes" if best["P"] == 75 and best["L"] <= 275 else "**no**"),
        ("grid: surface rises with P", "yes", "yes" if shape["rises_with_P"] else "no", "at every L",
         "yes" if shape["rises_with_P"] else "**no**"),
        ("grid: flat for L ≤ 275", "yes", f"max spread {100 * shape['flat_max_rel_spread']:.2f} %",
         f"spread ≤ {100 * FLAT_REL:.0f} %", "yes" if shape["flat_for_small_L"] else "**no**"),
        ("grid: falls beyond L = 275", "yes", "yes" if shape["falls_beyond_L"] else "no",
         "strictly, at every P", "yes" if shape["falls_beyond_L"] else "**no**"),
        row("Monte Carlo gain over A, mean", "mc_vs_A_mean", mc["vs_A"]["mean"], "{:+.1f}", "%"),
        ("Monte Carlo gain over A, std (min…max)", "1.8 % (2.9…10.0)",
         f"{mc['vs_A']['std']:.1f} % ({mc['vs_A']['min']:.1f}…{mc['vs_A']['max']:.1f})",
         "positive in every trial", "yes" if mc["all_positive_A"] else "**no**"),
        row("Monte Carlo gain over B, mean", "mc_vs_B_mean", mc["vs_B"]["mean"], "{:+.1f}", "%"),
        ("Monte Carlo gain over B, std (min…max)", "3.1 % (10.0…20.7)",
         f"{mc['vs_B']['std']:.1f} % ({mc['vs_B']['min']:.1f}…{mc['vs_B']['max']:.1f})",
         "positive in every trial", "yes" if mc["all_positive_B"] else "**no**"),
        row("P_max = 0.54 W/m², dual-mode", "pmax_dual", s["pmax_low"]["dual"]),
        row("P_max = 0.54 W/m², Baseline B", "pmax_B", s["pmax_low"]["B"]),
        row("P_max = 0.54 W/m², Baseline A", "pmax_A", s["pmax_low"]["A"]),
        ("duty cycle (dual-mode)", "0.21 %", f"{n['dual']['duty_cycle_pct']:.2f} %", "not a target", "n/a"),
        ("peak mechanical driving power (dual-mode)", "9.5 W",
         f"{s['P_mech_peak_W']:.2f} W", "not a target", "n/a"),
    ]
    return rows


def differences(s: dict, rows: list[tuple]) -> list[str]:
    """One paragraph per difference from the paper, with the measured numbers."""
    n = s["nominal"]
    e_a, e_b, e_d = (n[c]["E_net_kJ"] for c in ("A", "B", "dual"))
    b_paper = PAPER["E_net_dual"][0] / (1 + PAPER["gain_vs_B"][0] / 100)
    a_paper = PAPER["E_net_dual"][0] / (1 + PAPER["gain_vs_A"][0] / 100)
    out = [
        f"**Gain over Baseline B.** Ours is {s['gain_vs_B_pct']:+.2f} % against the paper's +14.9 % "
        f"(MODEL.md expects about 1.3 pp less). The dual-mode yield ({e_d:.1f} kJ) and Baseline A "
        f"({e_a:.1f} kJ) match the paper (its figures imply A = {a_paper:.1f} kJ), so the gap sits in "
        f"Baseline B: the paper's +14.9 % implies B = {b_paper:.1f} kJ, ours is {e_b:.1f} kJ "
        f"({e_b - b_paper:+.1f} kJ). Our B loses only {n['B']['E_drive_kJ']:.2f} kJ to driving, so a "
        f"{e_b - b_paper:.0f} kJ difference cannot be a drive-loss effect within this model; the paper does "
        f"not give enough detail (drive-power law, exact B trajectory) to locate it. Not tuned.",
        f"**Duty cycle.** Ours is {n['dual']['duty_cycle_pct']:.2f} % (dual-mode, t_moving = "
        f"{n['dual']['t_moving_s']:.0f} s) and {n['B']['duty_cycle_pct']:.2f} % (Baseline B), against the "
        f"paper's 0.21 %. The velocity servo with Stribeck stiction moves in short stick-slip bursts whenever "
        f"the PID command exceeds the breakaway torque (|K_v u| > τ_s, i.e. an error of about "
        f"{s['breakaway_error_deg']:.2f}°), and t_moving counts every substep with ω ≠ 0 — the paper does not say how "
        f"its duty cycle was measured. The driving energy is tiny either way.",
        f"**Peak driving power.** Ours is {s['P_mech_peak_W']:.2f} W mechanical "
        f"({n['dual']['P_drive_peak_W']:.2f} W electrical at η_drive = {s['eta_drive']:.2f}), sampled at the "
        f"1 s communication points, against the paper's 9.5 W. The paper does not state its drive-power law; "
        f"this model's P_drive = max(0, τ_drive·ω)/η with a velocity servo gives a lower peak (MODEL.md "
        f"section 10 says so). Not tuned.",
    ]
    sens = s["sensitivity"]
    spread = {k: (min(v), max(v)) for k, v in sens.items()}
    out.append(
        f"**Conditioning of the dual-mode exposure and duty cycle.** Perturbing the servo gain K_v by "
        f"{', '.join(f'{e:+.0e}' for e in SENSITIVITY_EPS)} (relative; far below any physical meaning) "
        f"moves the dual-mode exposure above I_sat over "
        f"{spread['t_over_h'][0]:.2f}…{spread['t_over_h'][1]:.2f} h and t_moving over "
        f"{spread['t_moving_s'][0]:.0f}…{spread['t_moving_s'][1]:.0f} s, while E_net stays within "
        f"{spread['E_net_kJ'][0]:.2f}…{spread['E_net_kJ'][1]:.2f} kJ and the Mode II duration within "
        f"{spread['mode2_h'][0]:.3f}…{spread['mode2_h'][1]:.3f} h (switches "
        f"{', '.join(str(x) for x in sens['switches'])}). In Mode II the loop regulates I_eff to exactly "
        f"I_sat through a stick-slip axis; depending on round-off at the breakaway threshold the axis "
        f"either moves in stick-slip bursts or slides continuously just behind β_ref, and in the sliding "
        f"regime I_eff sits a fraction of a W/m² above I_sat, which the exposure counts in full. "
        f"The dual-mode exposure (paper 3.08 h) and the duty cycle are therefore not robust figures of "
        f"this model: the spread above, not the tolerance band, is the measure of how far two correct "
        f"implementations may differ. E_net, the switches and the Mode II window are robust. Not tuned.")
    mc = s["monte_carlo"]
    out.append(
        f"**Monte Carlo spread.** Means {mc['vs_A']['mean']:+.2f} % (A) and {mc['vs_B']['mean']:+.2f} % (B), "
        f"std {mc['vs_A']['std']:.2f} / {mc['vs_B']['std']:.2f} pp against the paper's 1.8 / 3.1 pp; "
        f"the spread depends on the paper's unstated sampling details (one factor per parameter, "
        f"numpy default_rng({mc['seed']}) here, so the individual trials cannot match the paper's).")
    flagged = [r for r in rows if r[4] == "**no**"]
    for r in flagged:
        out.append(f"**Outside tolerance: {r[0]}.** Paper {r[1]}, ours {r[2]}, tolerance {r[3]}. "
                   f"Not tuned; to be investigated.")
    return out


def setting(base: dict, window: Options) -> str:
    """The nominal case in words: date, site, window, geometry (from the FMU defaults
    unless overridden)."""
    v = {n: value(base, "plant", n) for n in ("site.day_of_year", "site.latitude", "site.longitude",
                                              "site.utc_offset", "array.P", "linkage.L", "mech.h")}
    day = datetime.date(2025, 1, 1) + datetime.timedelta(days=int(v["site.day_of_year"]) - 1)

    def clock(t: float) -> str:
        return f"{int(t // 3600) % 24:02d}:{int(t % 3600 // 60):02d}"
    lat, lon = v["site.latitude"], v["site.longitude"]
    return (f"{day.day} {day:%B}, {abs(lat):g}° {'N' if lat >= 0 else 'S'}, "
            f"{abs(lon):g}° {'E' if lon >= 0 else 'W'}, {clock(window.start)}–{clock(window.stop)} "
            f"UTC{v['site.utc_offset']:+g}, P = {v['array.P']:g} mm, L = {v['linkage.L']:g} mm unless "
            f"stated. Sweeps use a {window.comm_step:g} s communication step (the plant substeps "
            f"internally at {v['mech.h']:g} s).")


def write_report(s: dict, out: Path, elapsed: float, n_sims: int, backend: str, nominal: str) -> Path:
    rows = report_rows(s)
    lines = [
        "# Reproduction of the paper's numbers (MODEL.md section 10)",
        "",
        f"Generated by `python -m experiments paper` (backend: {backend}; {n_sims} day simulations "
        f"in {elapsed:.0f} s on {platform.machine()}). Energies per day, {nominal}",
        "",
        "| quantity | paper | ours | tolerance | within |",
        "|---|---|---|---|---|",
    ]
    lines += [f"| {' | '.join(r)} |" for r in rows]
    lines += ["", "Figures: `fig7_tracking.png`, `fig8_irradiance.png`, `fig9_canyon.png`, "
              "`fig10_grid.png`, `fig11_energy_budget.png`, `fig12_monte_carlo.png`. "
              "Numbers: `summary.json`.", "", "## Differences from the paper", ""]
    for para in differences(s, rows):
        lines += [para, ""]
    path = out / "REPORT.md"
    path.write_text("\n".join(lines))
    return path


# --------------------------------------------------------------------------- main

def main(base: dict | None = None, window: Options | None = None, backend: str = "fmu",
         workers: int = 2, out: Path = OUT, study: Study | None = None) -> dict:
    base = merge(base)
    window = window or Options()
    study = study or Study()
    t0 = time.perf_counter()
    tasks = build_tasks(base, study, window)
    res = run_tasks(tasks, backend, workers, label="paper")
    elapsed = time.perf_counter() - t0
    s = summarise(res, study)
    s["eta_drive"] = eta_drive(base)
    s["P_mech_peak_W"] = s["eta_drive"] * s["nominal"]["dual"]["P_drive_peak_W"]
    # The tracking error at which the servo torque K_v K_p e breaks the static friction.
    s["breakaway_error_deg"] = (value(base, "plant", "mech.tau_s") / value(base, "plant", "mech.K_v")
                                / value(base, "controller", "K_p"))
    out.mkdir(parents=True, exist_ok=True)
    (out / "summary.json").write_text(json.dumps(s, indent=1))
    nominal = {c: res[("nominal", c)] for c in ("A", "B", "dual")}
    figures.fig7_tracking(nominal["dual"], out / "fig7_tracking.png")
    figures.fig8_irradiance(nominal, i_sat(base), out / "fig8_irradiance.png")
    figures.fig9_canyon({p: res[("fig9", p)] for p in FIG9_P}, out / "fig9_canyon.png")
    e = np.array([[res[("grid", p, l)].E_net / 1e3 for l in study.grid_l] for p in study.grid_p])
    nominal_pl = (value(base, "plant", "array.P"), value(base, "plant", "linkage.L"))
    figures.fig10_grid(list(study.grid_p), list(study.grid_l), e, nominal_pl, out / "fig10_grid.png")
    figures.fig11_budget(nominal, out / "fig11_energy_budget.png")
    mc = s["monte_carlo"]
    figures.fig12_monte_carlo(np.array(mc["gains_vs_A"]), np.array(mc["gains_vs_B"]), study.mc_seed,
                              out / "fig12_monte_carlo.png")
    report = write_report(s, out, elapsed, len(tasks), backend, setting(base, window))
    print(report.read_text())
    print(f"total {time.perf_counter() - t0:.1f} s")
    return s
