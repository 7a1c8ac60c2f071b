"""``python -m experiments paper``: everything of MODEL.md section 10.

Runs the nominal day, Fig. 9 (canyon factor for three pitches), the 7 x 9 (P, L) grid
(Fig. 10), the Monte Carlo study (Fig. 12), the sensor-noise run and the P_max = 0.54
bound, and, for both stick-slip rules (mech.stiction, MODEL.md section 6), the nominal
day, its conditioning (K_v, J, tau_s perturbed by round-off-sized amounts) and its
convergence in the substep, and the practitioner's studies of ``experiments.studies.practitioner``
(break-even, sensitivity, miscalibration, noise at the switching instants), on a pool of
two workers; then writes
``results/paper/REPORT.md``, ``results/paper/summary.json`` and the figures.  The report
leads with the exposure figures that mean something (dose, banded hours) and labels
every figure as the paper's, implied by the paper, or ours.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..common import REPO, gain_pct, write_atomic
from ..engine import interface
from ..engine.master import Options, merge
from ..engine.runner import Done, Study, executor_arguments
from ..engine.sweep import day_batch, tasks_for_all
from . import day, figures, practitioner
from .design_day import (
    dose_reduction_pct,
    eta_drive,
    i_sat,
    value,
)
from .paper_report import setting, write_report
from .paper_setup import (  # noqa: F401 (re-exported: the study's sizes)
    COND_FIGURES,
    COND_PARAMS,
    CONV_H,
    FIG9_P,
    FLAT_L,
    FLAT_REL,
    GRID_L,
    GRID_P,
    MC_N,
    MC_SEED,
    MC_SPREAD,
    NOISE,
    PMAX_LOW,
    SENSITIVITY_EPS,
    SYMBOLS,
    VERSIONS,
)

OUT = REPO / "results" / "paper"


@dataclass
class Sizes:
    """Sizes of the studies (reduced for tests)."""

    grid_p: tuple = tuple(GRID_P)
    grid_l: tuple = tuple(GRID_L)
    mc_n: int = MC_N
    mc_seed: int = MC_SEED
    cond_params: tuple = COND_PARAMS
    cond_eps: tuple = SENSITIVITY_EPS
    conv_h: tuple = CONV_H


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
        out.append(
            merge(
                base,
                {
                    "plant": {
                        "bio.I_sat": isat0 * f_isat,
                        "mech.eta_drive": eta0 * f_eta,
                        "array.P": p0 * f_p,
                    },
                    "controller": {"I_sat": isat0_ctrl * f_isat},
                },
            )
        )
    return out


def stiction(version: str) -> int:
    """mech.stiction of a version ("v1", "v2"), from the plant's description."""
    return interface.choice("plant", "mech.stiction", VERSIONS[version])


def base_version(base: dict) -> str:
    """The version the nominal runs use (the plant's default unless overridden)."""
    st = int(value(base, "plant", "mech.stiction"))
    return next(v for v in VERSIONS if stiction(v) == st)


def build_tasks(base: dict, study: Sizes, window: Options) -> list:
    """Every simulation of the paper, long ones first so the two workers stay busy."""
    sweep = Options(window.start, window.stop, window.comm_step, plant_substeps=1, record=False)
    recorded = Options(window.start, window.stop, window.comm_step, plant_substeps=1, record=True)
    nominal_v, h0 = base_version(base), value(base, "plant", "mech.h")
    # Convergence in the substep (the finest first), then the nominal day under the other
    # stick-slip rule; the base rule's h0 runs are the nominal ones.
    tasks = [
        (("conv", v, h), "dual", merge(base, {"plant": {"mech.h": h}}, version_overrides(v)), sweep)
        for h in sorted(study.conv_h)
        if h != h0
        for v in VERSIONS
    ]
    tasks += tasks_for_all("nominal", base, recorded)
    for v in VERSIONS:
        if v != nominal_v:
            tasks += tasks_for_all(("version", v), merge(base, version_overrides(v)), recorded)
    tasks += [
        (("grid", p, L), "dual", merge(base, {"plant": {"array.P": p, "linkage.L": L}}), sweep)
        for p in study.grid_p
        for L in study.grid_l
    ]
    mc = monte_carlo_overrides(study.mc_n, study.mc_seed, base)
    for c in ("B", "dual", "A"):
        tasks += [(("mc", i, c), c, o, sweep) for i, o in enumerate(mc)]
    tasks.append((("noise",), "dual", merge(base, {"plant": NOISE}), sweep))
    tasks += tasks_for_all("pmax", merge(base, {"plant": {"bio.P_max": PMAX_LOW}}), sweep)
    for v in VERSIONS:
        vb = merge(base, version_overrides(v))
        for name in study.cond_params:
            x0 = value(base, "plant", name)
            # K_v under the base rule is recorded: summary.json's "conditioning_K_v" keeps the
            # Mode II duration and the noon peak beside the totals.
            opt = recorded if (v == nominal_v and name == "mech.K_v") else sweep
            tasks += [
                (("cond", v, name, eps), "dual", merge(vb, {"plant": {name: x0 * (1 + eps)}}), opt)
                for eps in study.cond_eps
            ]
    fig9 = Options(window.start, window.stop, comm_step=60.0, record=True)
    tasks += [(("fig9", p), "A", merge(base, {"plant": {"array.P": p}}), fig9) for p in FIG9_P]
    return tasks


def version_overrides(version: str) -> dict:
    return {"plant": {"mech.stiction": stiction(version)}}


def version_result(res: dict, base: dict, version: str, config: str):
    """The nominal day of ``config`` under ``version`` (the nominal run for the base rule)."""
    return (
        res[("nominal", config)]
        if version == base_version(base)
        else res[(("version", version), config)]
    )


# --------------------------------------------------------------------------- analysis


def stats(x: np.ndarray) -> dict[str, float]:
    return {
        "mean": float(x.mean()),
        "std": float(x.std(ddof=1)) if x.size > 1 else 0.0,
        "min": float(x.min()),
        "max": float(x.max()),
    }


def summarise(res: dict, study: Sizes, base: dict | None = None) -> dict:
    """summary.json content from the task results."""
    base = merge(base)
    nominal = {c: res[("nominal", c)] for c in ("A", "B", "dual")}
    keys = (
        "E_net_kJ",
        "E_bio_kJ",
        "E_drive_kJ",
        "E_standby_kJ",
        "t_over_h",
        "t_over_band_h",
        "H_over_kJm2",
    )
    s: dict = {"nominal": {c: {k: r.summary()[k] for k in keys} for c, r in nominal.items()}}
    d = nominal["dual"].summary()
    s["nominal"]["dual"].update(
        {
            k: d[k]
            for k in (
                "switches",
                "mode2_h",
                "I_eff_peak",
                "t_moving_s",
                "P_drive_peak_W",
                "duty_cycle_pct",
            )
        }
    )
    s["nominal"]["B"].update(
        {
            k: nominal["B"].summary()[k]
            for k in ("switches", "t_moving_s", "P_drive_peak_W", "duty_cycle_pct")
        }
    )
    s["gain_vs_A_pct"] = gain_pct(nominal["dual"].E_net, nominal["A"].E_net)
    s["gain_vs_B_pct"] = gain_pct(nominal["dual"].E_net, nominal["B"].E_net)
    s["exposure"] = {
        "band_W_m2": value(base, "plant", "bio.exposure_band"),
        "dose_reduction_dual_vs_B_pct": dose_reduction_pct(nominal["dual"], nominal["B"]),
        "dose_reduction_dual_vs_A_pct": dose_reduction_pct(nominal["dual"], nominal["A"]),
    }
    s["grid"] = grid = grid_rows(res, study)
    s["grid_best"] = max(grid, key=lambda g: g["E_net_kJ"])
    s["grid_shape"] = grid_shape(study, grid)
    s["monte_carlo"] = monte_carlo(res, study)
    noise = res[("noise",)]
    s["noise"] = {"switches": noise.switches, "E_net_kJ": noise.E_net / 1e3, **NOISE}
    s["pmax_low"] = {c: res[("pmax", c)].E_net / 1e3 for c in ("A", "B", "dual")}
    nominal_v = base_version(base)
    s["stiction"] = {"nominal": nominal_v, "values": {v: stiction(v) for v in VERSIONS}}
    s["conditioning_K_v"] = conditioning_k_v(res, nominal["dual"], nominal_v, study)
    s["versions"] = versions(res, base)
    s["conditioning"] = conditioning(res, base, study)
    s["convergence"] = convergence(res, base, study)
    return s


def grid_rows(res: dict, study: Sizes) -> list[dict]:
    """E_net over the (P, L) grid (Fig. 10)."""
    return [
        {"P": p, "L": L, "E_net_kJ": res[("grid", p, L)].E_net / 1e3}
        for p in study.grid_p
        for L in study.grid_l
    ]


def monte_carlo(res: dict, study: Sizes) -> dict:
    """The gains of dual-mode over A and B across the Monte Carlo runs (Fig. 12)."""
    ga = np.array(
        [
            gain_pct(res[("mc", i, "dual")].E_net, res[("mc", i, "A")].E_net)
            for i in range(study.mc_n)
        ]
    )
    gb = np.array(
        [
            gain_pct(res[("mc", i, "dual")].E_net, res[("mc", i, "B")].E_net)
            for i in range(study.mc_n)
        ]
    )
    return {
        "n": study.mc_n,
        "seed": study.mc_seed,
        "vs_A": stats(ga),
        "vs_B": stats(gb),
        "all_positive_A": bool((ga > 0).all()),
        "all_positive_B": bool((gb > 0).all()),
        "gains_vs_A": ga.tolist(),
        "gains_vs_B": gb.tolist(),
    }


def conditioning_k_v(res: dict, dual, nominal_v: str, study: Sizes) -> dict:
    """The nominal dual-mode figures with K_v perturbed by round-off-sized amounts."""
    runs = [dual] + [res[("cond", nominal_v, "mech.K_v", eps)] for eps in study.cond_eps]
    return {
        "K_v_rel_perturbation": [0.0, *study.cond_eps],
        "stiction": nominal_v,
        **{
            k: [r.summary()[k] for r in runs]
            for k in (
                "E_net_kJ",
                "t_over_h",
                "t_over_band_h",
                "H_over_kJm2",
                "t_moving_s",
                "mode2_h",
                "switches",
                "I_eff_peak",
            )
        },
    }


def versions(res: dict, base: dict) -> dict:
    """The nominal day under each stick-slip rule."""
    version_keys = (
        *COND_FIGURES,
        "E_bio_kJ",
        "E_drive_kJ",
        "switches",
        "mode2_h",
        "I_eff_peak",
        "duty_cycle_pct",
    )
    out = {
        v: {
            c: {k: version_result(res, base, v, c).summary()[k] for k in version_keys}
            for c in ("A", "B", "dual")
        }
        for v in VERSIONS
    }
    for v in VERSIONS:
        out[v]["gain_vs_A_pct"] = gain_pct(
            *(version_result(res, base, v, c).E_net for c in ("dual", "A"))
        )
        out[v]["gain_vs_B_pct"] = gain_pct(
            *(version_result(res, base, v, c).E_net for c in ("dual", "B"))
        )
        out[v]["dose_reduction_dual_vs_B_pct"] = dose_reduction_pct(
            version_result(res, base, v, "dual"), version_result(res, base, v, "B")
        )
    return out


def conditioning(res: dict, base: dict, study: Sizes) -> dict:
    """Per version and parameter: the dual-mode figures at 0 and every perturbation, and
    their spread (max - min); E_net's and H_over's also relative to the nominal value, in %."""
    params = study.cond_params
    out: dict = {"rel_perturbation": [0.0, *study.cond_eps], "parameters": list(params)}
    for v in VERSIONS:
        nominal = version_result(res, base, v, "dual")
        out[v] = {}
        for name in params:
            runs = [nominal] + [res[("cond", v, name, eps)] for eps in study.cond_eps]
            values = {k: [r.summary()[k] for r in runs] for k in (*COND_FIGURES, "switches")}
            spread = {k: max(x) - min(x) for k, x in values.items()}
            max_dev = {k: max(abs(y - x[0]) for y in x) for k, x in values.items()}
            for k in ("E_net_kJ", "H_over_kJm2", "t_moving_s"):
                spread[k + "_rel_pct"] = 100.0 * spread[k] / abs(values[k][0])
                max_dev[k + "_rel_pct"] = 100.0 * max_dev[k] / abs(values[k][0])
            out[v][name] = {"values": values, "spread": spread, "max_dev": max_dev}
        out[v]["all"] = {
            "spread": {
                k: max(out[v][n]["spread"][k] for n in params) for k in out[v][params[0]]["spread"]
            }
        }
    return out


def convergence(res: dict, base: dict, study: Sizes) -> dict:
    """Per version: the dual-mode figures at each substep h of CONV_H."""
    h0 = value(base, "plant", "mech.h")
    out: dict = {"h": list(study.conv_h)}
    for v in VERSIONS:
        runs = [
            version_result(res, base, v, "dual") if h == h0 else res[("conv", v, h)]
            for h in study.conv_h
        ]
        out[v] = {k: [r.summary()[k] for r in runs] for k in (*COND_FIGURES, "switches")}
    return out


def grid_shape(study: Sizes, grid: list[dict]) -> dict:
    """The qualitative claims on the (P, L) surface, measured."""
    e = np.array([[g["E_net_kJ"] for g in grid if g["P"] == p] for p in study.grid_p])  # [P, L]
    ls = np.array(study.grid_l)
    rises_with_p = bool((np.diff(e, axis=0) > 0).all())
    flat = ls <= FLAT_L
    spread = (e[:, flat].max(axis=1) - e[:, flat].min(axis=1)) / e[:, flat].mean(axis=1)
    beyond = ls >= FLAT_L
    falls_beyond = bool((np.diff(e[:, beyond], axis=1) < 0).all()) if beyond.sum() > 1 else False
    return {
        "rises_with_P": rises_with_p,
        "flat_max_rel_spread": float(spread.max()) if flat.any() else None,
        "flat_for_small_L": bool(flat.any() and spread.max() <= FLAT_REL),
        "falls_beyond_L": bool(falls_beyond),
    }


# --------------------------------------------------------------------------- study


@dataclass
class Plan:
    """The paper's base overrides, window and sizes."""

    base: dict
    window: Options
    backend: str
    out: Path
    sizes: Sizes = field(default_factory=Sizes)
    practice: practitioner.Practice | None = None


def arguments(p) -> None:
    day.arguments(p)
    executor_arguments(p)
    p.add_argument("--out", metavar="DIR", help="output directory (default results/paper)")


def plan(args) -> Plan:
    """The base overrides and window checked (as for ``run``), and the output directory."""
    overrides, start, stop = day.overrides_and_window(args)
    out = Path(args.out) if args.out else OUT
    return Plan(merge(overrides), Options(start, stop), args.backend, out)


def paper_tasks(plan: Plan):
    """The paper's and the practitioner's runs (asked for twice: made once); then the
    crossings to verify and the switching instants, which come from the first batch."""
    base, window = plan.base, plan.window
    first = build_tasks(base, plan.sizes, window) + practitioner.tasks(base, window, plan.practice)
    done = yield day_batch(first, plan.backend, "paper")
    second = practitioner.verify_tasks(done, base, window, plan.practice)
    yield day_batch(second, plan.backend, "verify")


def paper_summary(plan: Plan, res: Done) -> dict:
    base = plan.base
    s = summarise(res, plan.sizes, base)
    s.update(practitioner.summarise(res, base, plan.practice, s["grid"]))
    s["workers"] = res.runs.workers
    s["eta_drive"] = eta_drive(base)
    s["P_mech_peak_W"] = s["eta_drive"] * s["nominal"]["dual"]["P_drive_peak_W"]
    # The tracking error at which the servo torque K_v K_p e breaks the static friction.
    s["breakaway_error_deg"] = (
        value(base, "plant", "mech.tau_s")
        / value(base, "plant", "mech.K_v")
        / value(base, "controller", "K_p")
    )
    return s


def write_figures(plan: Plan, s: dict, res: dict) -> None:
    """Figs. 7 to 15 into ``plan.out``."""
    base, out, sizes = plan.base, plan.out, plan.sizes
    nominal = {c: res[("nominal", c)] for c in ("A", "B", "dual")}
    figures.fig7_tracking(nominal["dual"], out / "fig7_tracking.png")
    figures.fig8_irradiance(
        nominal,
        i_sat(base),
        out / "fig8_irradiance.png",
        dose_mol={c: s["calibration"]["dose_mol_PAR"][c] for c in nominal},
    )
    figures.fig9_canyon({p: res[("fig9", p)] for p in FIG9_P}, out / "fig9_canyon.png")
    e = np.array([[res[("grid", p, L)].E_net / 1e3 for L in sizes.grid_l] for p in sizes.grid_p])
    nominal_pl = (value(base, "plant", "array.P"), value(base, "plant", "linkage.L"))
    figures.fig10_grid(
        list(sizes.grid_p), list(sizes.grid_l), e, nominal_pl, out / "fig10_grid.png"
    )
    figures.fig11_budget(nominal, out / "fig11_energy_budget.png")
    mc = s["monte_carlo"]
    figures.fig12_monte_carlo(
        np.array(mc["gains_vs_A"]),
        np.array(mc["gains_vs_B"]),
        sizes.mc_seed,
        out / "fig12_monte_carlo.png",
    )
    figures.fig13_break_even(s["break_even"], nominal, out / "fig13_break_even.png")
    figures.fig14_tornado(s["sensitivity"], out / "fig14_sensitivity.png")
    figures.fig15_noise(s["noise_switching"], out / "fig15_noise.png")


def paper_report(plan: Plan, s: dict, done: Done) -> None:
    """summary.json, the figures and REPORT.md (printed)."""
    plan.out.mkdir(parents=True, exist_ok=True)
    write_atomic(plan.out / "summary.json", json.dumps(s, indent=1))
    write_figures(plan, s, done)
    report = write_report(
        s, plan.out, done.runs.sims, plan.backend, setting(plan.base, plan.window)
    )
    print(report.read_text())


STUDY = Study(
    name="paper",
    help="reproduce MODEL.md section 10 into results/paper/",
    arguments=arguments,
    plan=plan,
    tasks=paper_tasks,
    summarise=paper_summary,
    report=paper_report,
)
