"""The analyses a practitioner needs beside the paper's numbers, for ``make paper``:
break-even power density and standby power, one-at-a-time sensitivity (±10 %), a
miscalibrated controller, sensor noise around the actual switching instants, and the
calibration note on I_sat.

Tasks are built in two phases: ``tasks`` (independent of any result) runs with the
paper's simulations; ``verify_tasks`` needs the nominal day and the first phase (the
crossings to verify, the switching instants to put the noise around).  Runs with the
same configuration and overrides are made once (``dedupe``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..common import PAPER, gain_pct
from ..engine.master import Options, merge
from .design_day import value

#: L up to which the paper calls the (P, L) surface flat (mm).
FLAT_L = 275.0
#: The paper's experimental power density (W/m²), the second point of every E_net line.
P_MAX_EXPERIMENTAL = 0.54
#: One-at-a-time relative change of the sensitivity study.
REL = 0.10
#: (key, label, fmu, parameter, unit, configurations whose result it can change).  D/P is
#: changed through D (the factor of eq. 4 is linear in D/P); a change of L moves the
#: linkage limits, and the controller's clamp follows them (MODEL.md section 8).
SENSITIVITY = (
    ("I_sat_culture", "I_sat of the culture", "plant", "bio.I_sat", "W/m²", ("A", "B", "dual")),
    ("I_sat_controller", "I_sat of the controller", "controller", "I_sat", "W/m²", ("dual",)),
    ("P_max", "P_max", "plant", "bio.P_max", "W/m²", ("A", "B", "dual")),
    ("I_peak", "I_peak (sky brightness)", "plant", "sky.I_peak", "W/m²", ("A", "B", "dual")),
    ("D_over_P", "D/P (through D)", "plant", "array.D", "mm", ("A", "B", "dual")),
    ("L", "L (link length)", "plant", "linkage.L", "mm", ("B", "dual")),
    ("K_v", "K_v", "plant", "mech.K_v", "N·m/(deg/s)", ("B", "dual")),
    ("tau_s", "τ_s", "plant", "mech.tau_s", "N·m", ("B", "dual")),
    ("tau_c", "τ_c", "plant", "mech.tau_c", "N·m", ("B", "dual")),
    ("J", "J", "plant", "mech.J", "kg·m²", ("B", "dual")),
    ("eta_drive", "η_drive", "plant", "mech.eta_drive", "", ("B", "dual")),
    ("P_standby", "P_standby", "plant", "mech.P_standby", "W", ("B", "dual")),
    ("tau_f", "τ_f", "controller", "tau_f", "s", ("dual",)),
    ("dI_hys", "ΔI_hys", "controller", "dI_hys", "W/m²", ("dual",)),
    ("K_p", "K_p", "controller", "K_p", "1/s", ("B", "dual")),
)
#: Culture's (or controller's) I_sat of the miscalibration study, W/m².
MISCAL_ISAT = (405.0, 427.5, 450.0, 472.5, 495.0)
#: Sensor-noise sweep around the switching instants: σ (W/m²), half-width of each window (s).
NOISE_SIGMAS = (0.0, 25.0, 50.0, 75.0, 100.0, 150.0)
NOISE_HALF_WINDOW = 900.0
NOISE_SEED = 7
#: The paper's rapid-light-curve parameter I_k (µmol m⁻² s⁻¹, Fig. 6), the PAR photon
#: flux per watt (µmol/J) and the PAR share of total solar irradiance: standard conversions.
I_K_UMOL, UMOL_PER_J, PAR_FRACTION = 239.0, 4.57, 0.45
CONFIGS = ("A", "B", "dual")


@dataclass
class Practice:
    """Sizes of the practitioner's studies (reduced for tests)."""

    sensitivity: tuple = tuple(row[0] for row in SENSITIVITY)
    miscal_isat: tuple = MISCAL_ISAT
    noise_sigmas: tuple = NOISE_SIGMAS

    def rows(self) -> tuple:
        return tuple(row for row in SENSITIVITY if row[0] in self.sensitivity)


def _steele(x: float) -> float:
    """Steele's f_bio at I / I_sat = x (MODEL.md section 4)."""
    return x * math.exp(1.0 - x)


def i_k_total_w_m2() -> float:
    """I_k as total solar irradiance (W/m²)."""
    return I_K_UMOL / UMOL_PER_J / PAR_FRACTION


def dose_mol_par(h_over_kjm2: float) -> float:
    """A dose above I_sat (kJ/m² of total solar) as mol photons/m² of PAR."""
    return h_over_kjm2 * 1e3 * PAR_FRACTION * UMOL_PER_J / 1e6


def param_overrides(base: dict, fmu: str, name: str, x: float) -> dict:
    """Overrides that set one parameter. The master gives the controller the plant's
    linkage limits as its clamp (MODEL.md section 8), so an L row moves both."""
    return merge(base, {fmu: {name: x}})


# --------------------------------------------------------------------------- tasks


def tasks(base: dict, window: Options, practice: Practice | None = None) -> list:
    """Sensitivity, miscalibration and calibration runs (before deduplication)."""
    practice = practice or Practice()
    opt = Options(window.start, window.stop, window.comm_step, plant_substeps=1, record=False)
    out = []
    for key, _, fmu, name, _, configs in practice.rows():
        x0 = value(base, fmu, name)
        for sign in (-1, 1):
            o = param_overrides(base, fmu, name, x0 * (1 + sign * REL))
            out += [(("sens", key, sign, c), c, o, opt) for c in configs]
    for isat in practice.miscal_isat:
        if isat == value(base, "plant", "bio.I_sat"):
            continue
        culture = merge(base, {"plant": {"bio.I_sat": isat}})
        out += [(("miscal", "culture", isat, c), c, culture, opt) for c in CONFIGS]
        out.append(
            (
                ("miscal", "controller", isat, "dual"),
                "dual",
                merge(base, {"controller": {"I_sat": isat}}),
                opt,
            )
        )
        out.append(
            (
                ("miscal", "both", isat, "dual"),
                "dual",
                merge(culture, {"controller": {"I_sat": isat}}),
                opt,
            )
        )
    ik = i_k_total_w_m2()
    both = merge(base, {"plant": {"bio.I_sat": ik}, "controller": {"I_sat": ik}})
    out += [(("ik", c), c, both, opt) for c in CONFIGS]
    return out


def switch_instants(dual) -> list[float]:
    """The times (s) at which the nominal dual-mode day changes mode."""
    tr = dual.traj
    k = np.flatnonzero(np.diff(np.asarray(tr["mode"])) != 0)
    return [float(tr["time"][i + 1]) for i in k]


def crossings(res: dict, base: dict) -> dict:
    """The break-even points from two simulations per configuration (nominal P_max and
    the paper's 0.54 W/m²): E_net is linear in P_max at a fixed trajectory (MODEL.md
    section 4; no trajectory depends on P_max), so two points fix each line."""
    p0 = value(base, "plant", "bio.P_max")
    nominal = {c: res[("nominal", c)] for c in CONFIGS}
    low = {c: res[("pmax", c)] for c in CONFIGS}
    p1 = P_MAX_EXPERIMENTAL
    slope = {c: (nominal[c].E_net - low[c].E_net) / (p0 - p1) for c in CONFIGS}
    icept = {c: nominal[c].E_net - slope[c] * p0 for c in CONFIGS}
    # Where each line's E_bio share is exactly proportional: a check that the lines are lines.
    lin = max(abs(low[c].E_bio / nominal[c].E_bio - p1 / p0) for c in CONFIGS if nominal[c].E_bio)

    def cross(a, b):
        return (icept[b] - icept[a]) / (slope[a] - slope[b])

    run_length = nominal["dual"].run_length
    # Standby at which dual-mode = A at the nominal P_max: E_standby = P_standby * run length.
    p_sb = (nominal["dual"].E_bio - nominal["dual"].E_drive - nominal["A"].E_net) / run_length
    d_bio_a = (nominal["dual"].E_bio - nominal["A"].E_bio) / p0
    d_bio_b = (nominal["dual"].E_bio - nominal["B"].E_bio) / p0
    return {
        "P_max_vs_A": cross("dual", "A"),
        "P_max_vs_B": cross("dual", "B"),
        "P_standby_vs_A": p_sb,
        "closed_form": {
            "P_max_vs_A": nominal["dual"].E_standby / d_bio_a,
            "P_max_vs_B": (nominal["dual"].E_drive - nominal["B"].E_drive) / d_bio_b,
            "P_standby_vs_A": (nominal["dual"].E_bio - nominal["A"].E_bio) / run_length,
        },
        "slope_kJ_per_W_m2": {c: slope[c] / 1e3 for c in CONFIGS},
        "intercept_kJ": {c: icept[c] / 1e3 for c in CONFIGS},
        "linearity_rel_dev": lin,
        "P_max_points": [p1, p0],
    }


def verify_tasks(res: dict, base: dict, window: Options, practice: Practice | None = None) -> list:
    """The runs that need the first phase: one at each crossing, and the noise sweep."""
    practice = practice or Practice()
    opt = Options(window.start, window.stop, window.comm_step, plant_substeps=1, record=False)
    x = crossings(res, base)
    out = []
    for which, other in (("P_max_vs_A", "A"), ("P_max_vs_B", "B")):
        o = merge(base, {"plant": {"bio.P_max": x[which]}})
        out += [(("verify", which, c), c, o, opt) for c in ("dual", other)]
    out.append(
        (
            ("verify", "P_standby_vs_A", "dual"),
            "dual",
            merge(base, {"plant": {"mech.P_standby": x["P_standby_vs_A"]}}),
            opt,
        )
    )
    for i, t in enumerate(switch_instants(res[("nominal", "dual")])):
        for sigma in practice.noise_sigmas[1:]:
            noise = {
                "sensor.noise_sigma": sigma,
                "sensor.noise_seed": NOISE_SEED,
                "sensor.noise_start": t - NOISE_HALF_WINDOW,
                "sensor.noise_stop": t + NOISE_HALF_WINDOW,
            }
            out.append((("noise_sw", i, sigma), "dual", merge(base, {"plant": noise}), opt))
    return out


# --------------------------------------------------------------------------- analysis


def _figures(r) -> dict:
    return {
        "E_net_kJ": r.E_net / 1e3,
        "H_over_kJm2": r.H_over / 1e3,
        "t_over_band_h": r.t_over_band / 3600.0,
        "switches": int(r.switches),
    }


def _gains(a, b, d) -> dict:
    return {
        "gain_vs_A_pct": gain_pct(d.E_net, a.E_net),
        "gain_vs_B_pct": gain_pct(d.E_net, b.E_net),
    }


def summarise(
    res: dict, base: dict, practice: Practice | None = None, grid: list[dict] | None = None
) -> dict:
    """summary.json's break_even, sensitivity, miscalibration, noise_switching, calibration,
    and with the paper's ``grid`` the figures of the provenance notes (``notes``)."""
    practice = practice or Practice()
    nominal = {c: res[("nominal", c)] for c in CONFIGS}
    g0 = _gains(*(nominal[c] for c in CONFIGS))
    x = crossings(res, base)
    day = {}
    for which, other in (("P_max_vs_A", "A"), ("P_max_vs_B", "B")):
        d, o = res[("verify", which, "dual")], res[("verify", which, other)]
        # "The day's energy" at the crossing: the baseline's gross biological output there.
        day[which] = {
            "E_net_dual_kJ": d.E_net / 1e3,
            f"E_net_{other}_kJ": o.E_net / 1e3,
            "difference_kJ": (d.E_net - o.E_net) / 1e3,
            "E_bio_day_kJ": o.E_bio / 1e3,
            "difference_pct_of_day": 100.0 * (d.E_net - o.E_net) / o.E_bio,
        }
    d = res[("verify", "P_standby_vs_A", "dual")]
    day["P_standby_vs_A"] = {
        "E_net_dual_kJ": d.E_net / 1e3,
        "E_net_A_kJ": nominal["A"].E_net / 1e3,
        "difference_kJ": (d.E_net - nominal["A"].E_net) / 1e3,
        "E_bio_day_kJ": nominal["A"].E_bio / 1e3,
        "difference_pct_of_day": 100.0 * (d.E_net - nominal["A"].E_net) / nominal["A"].E_bio,
    }
    x["verification"] = day
    x["P_max_paper_experimental"] = P_MAX_EXPERIMENTAL
    x["P_standby_nominal"] = value(base, "plant", "mech.P_standby")

    sens = []
    for key, label, fmu, name, unit, configs in practice.rows():
        x0 = value(base, fmu, name)
        row = {
            "param": key,
            "label": label,
            "fmu": fmu,
            "name": name,
            "unit": unit,
            "nominal": x0,
            "configs": list(configs),
        }
        for sign, side in ((-1, "minus"), (1, "plus")):
            r = {c: res[("sens", key, sign, c)] if c in configs else nominal[c] for c in CONFIGS}
            g = _gains(*(r[c] for c in CONFIGS))
            row[side] = {
                "value": x0 * (1 + sign * REL),
                "E_net_dual_kJ": r["dual"].E_net / 1e3,
                "dE_net_dual_kJ": (r["dual"].E_net - nominal["dual"].E_net) / 1e3,
                "dE_net_dual_pct": gain_pct(r["dual"].E_net, nominal["dual"].E_net),
                **g,
                "d_gain_vs_A_pp": g["gain_vs_A_pct"] - g0["gain_vs_A_pct"],
                "d_gain_vs_B_pp": g["gain_vs_B_pct"] - g0["gain_vs_B_pct"],
                "H_over_dual_kJm2": r["dual"].H_over / 1e3,
            }
        sens.append(row)

    isat0 = value(base, "plant", "bio.I_sat")

    def miscal(kind: str) -> list[dict]:
        rows = []
        for isat in practice.miscal_isat:
            if isat == isat0:
                r = dict(nominal)
            elif kind == "controller":
                r = {**nominal, "dual": res[("miscal", "controller", isat, "dual")]}
            else:
                r = {c: res[("miscal", "culture", isat, c)] for c in CONFIGS}
                if kind == "both":
                    r["dual"] = res[("miscal", "both", isat, "dual")]
            rows.append(
                {
                    "I_sat_culture": isat0 if kind == "controller" else isat,
                    "I_sat_controller": isat0 if kind == "culture" else isat,
                    **_gains(*(r[c] for c in CONFIGS)),
                    **{k: v for k, v in _figures(r["dual"]).items()},
                    "dose_mol_PAR": dose_mol_par(r["dual"].H_over / 1e3),
                    "H_over_B_kJm2": r["B"].H_over / 1e3,
                }
            )
        return rows

    mis = {"culture": miscal("culture"), "controller": miscal("controller"), "both": miscal("both")}

    instants = switch_instants(nominal["dual"])
    a = math.exp(-value(base, "controller", "Ts") / value(base, "controller", "tau_f"))
    filt = math.sqrt((1 - a) / (1 + a))
    windows = []
    for i, t in enumerate(instants):
        runs = [nominal["dual"]] + [res[("noise_sw", i, s)] for s in practice.noise_sigmas[1:]]
        windows.append(
            {
                "instant_s": t,
                "start_s": t - NOISE_HALF_WINDOW,
                "stop_s": t + NOISE_HALF_WINDOW,
                "switches": [int(r.switches) for r in runs],
                "E_net_kJ": [r.E_net / 1e3 for r in runs],
            }
        )
    noise = {
        "sigma": list(practice.noise_sigmas),
        "seed": NOISE_SEED,
        "half_window_s": NOISE_HALF_WINDOW,
        "filter_a": a,
        "attenuation": filt,
        "sigma_filtered": [s * filt for s in practice.noise_sigmas],
        "dI_hys": value(base, "controller", "dI_hys"),
        "windows": windows,
    }
    # The paper's window (the plant's default noise window): how far I_av stays above the
    # exit threshold there, and how much of it the array spends on the tilt clamp.
    tr = nominal["dual"].traj
    t0, t1 = (value(base, "plant", n) for n in ("sensor.noise_start", "sensor.noise_stop"))
    inside = (tr["time"] >= t0) & (tr["time"] < t1)
    lo, hi = nominal["dual"].limits
    on_clamp = np.minimum(np.abs(tr["beta"] - lo), np.abs(tr["beta"] - hi)) < 0.01
    exit_threshold = value(base, "controller", "I_sat") - value(base, "controller", "dI_hys")
    noise["paper_window"] = {
        "start_s": t0,
        "stop_s": t1,
        "I_av_min": float(tr["I_av"][inside].min()),
        "margin_W_m2": float(tr["I_av"][inside].min()) - exit_threshold,
        "on_clamp_fraction": float(on_clamp[inside].mean()),
    }
    clean = [
        s
        for j, s in enumerate(practice.noise_sigmas)
        if all(w["switches"][k] == nominal["dual"].switches for w in windows for k in range(j + 1))
    ]
    noise["robust_up_to_sigma"] = max(clean) if clean else 0.0

    ik = i_k_total_w_m2()
    r_ik = {c: res[("ik", c)] for c in CONFIGS}
    cal = {
        "I_sat": isat0,
        "I_k_umol": I_K_UMOL,
        "umol_per_J": UMOL_PER_J,
        "PAR_fraction": PAR_FRACTION,
        "I_k_PAR_W_m2": I_K_UMOL / UMOL_PER_J,
        "I_k_total_W_m2": ik,
        "at_I_k": {
            **_gains(*(r_ik[c] for c in CONFIGS)),
            **{c: _figures(r_ik[c]) for c in CONFIGS},
        },
        "dose_mol_PAR": {c: dose_mol_par(nominal[c].H_over / 1e3) for c in CONFIGS},
    }
    out = {
        "break_even": x,
        "sensitivity": sens,
        "miscalibration": mis,
        "noise_switching": noise,
        "calibration": cal,
    }
    if grid is not None:
        out["notes"] = extras(res, base, grid)
    return out


def travel_deg(r) -> float:
    """Total travel of the axis (deg) from a recorded run: a lower bound of ∫|ω| dt."""
    return float(np.abs(np.diff(r.traj["beta"])).sum())


def extras(res: dict, base: dict, grid: list[dict]) -> dict:
    """Figures for the provenance notes: the analytic noon clamp, the travel bound on the
    duty cycle, the servo's power cap, the grid optimum's tie."""
    d = res[("nominal", "dual")]
    tr = d.traj
    k = int(np.argmin(tr["sun_zenith"]))
    beta_min = d.limits[0]
    beam = float(tr["xi"][k] * tr["dni"][k])
    clamp = beam * math.cos(math.radians(tr["sun_zenith"][k] - beta_min))
    # The clamp that would give the paper's noon peak at the same noon beam.
    peak_paper = PAPER["I_eff_peak"][0]
    limit_for_paper = math.degrees(math.acos(peak_paper / beam)) - float(tr["sun_zenith"][k])
    w_max = value(base, "controller", "omega_max")
    run_length = d.run_length
    travel = {c: travel_deg(res[("nominal", c)]) for c in ("B", "dual")}
    kv = value(base, "plant", "mech.K_v")
    cap_mech = kv * w_max**2 / 4.0 * math.pi / 180.0
    top = max(grid, key=lambda g: g["E_net_kJ"])
    row = sorted((g for g in grid if g["P"] == top["P"]), key=lambda g: g["L"])
    return {
        "noon": {
            "zenith_deg": float(tr["sun_zenith"][k]),
            "beam_W_m2": beam,
            "beta_min_deg": beta_min,
            "I_eff_clamp_W_m2": clamp,
            "limit_for_paper_peak_deg": limit_for_paper,
        },
        "travel": {
            c: {
                "travel_deg": travel[c],
                "t_min_s": travel[c] / w_max,
                "duty_min_pct": 100.0 * travel[c] / w_max / run_length,
            }
            for c in travel
        },
        "servo_cap": {
            "P_mech_W": cap_mech,
            "P_elec_W": cap_mech / value(base, "plant", "mech.eta_drive"),
        },
        "grid_tie": {
            "P": top["P"],
            "L_best": top["L"],
            "L": [g["L"] for g in row],
            "below_best_J": [1e3 * (top["E_net_kJ"] - g["E_net_kJ"]) for g in row],
        },
    }


# --------------------------------------------------------------------------- report


def _clock(t: float) -> str:
    return f"{int(t // 3600) % 24:02d}:{int(t % 3600 // 60):02d}:{int(t % 60):02d}"


def break_even_lines(s: dict) -> list[str]:
    x = s["break_even"]
    v, cf = x["verification"], x["closed_form"]
    p_lo, p0 = x["P_max_points"]
    lines = [
        "## Break-even power density and standby",
        "",
        "The dual mode beats the fixed mount only while its extra biological energy exceeds the "
        "tracker's parasitics (standby and drive). No trajectory depends on P_max (it scales "
        "P_bio, "
        "MODEL.md section 4, and nothing feeds back), so each configuration's E_net is a straight "
        "line in "
        f"P_max, fixed by two simulations: P_max = {p0:g} and {p_lo:g} W/m² (the runs of the "
        "table above; "
        f"the ratio of their E_bio matches {p_lo:g}/{p0:g} to {x['linearity_rel_dev']:.1e}). The "
        "crossing of "
        "two lines is the break-even; one more simulation at it checks it. Likewise E_standby = "
        "P_standby × run length, and no trajectory depends on P_standby. The closed-form estimate "
        "P_break ≈ E_standby / ((E_bio,dual − E_bio,A)/P_max) ignores the drive energy. All "
        "figures ours "
        "except the paper's experimental P_max.",
        "",
        "| break-even | from simulations (ours) | closed form (ours) | check: simulation at the "
        "crossing (ours) |",
        "|---|---|---|---|",
        f"| P_max where dual-mode = Baseline A | **{x['P_max_vs_A']:.3f} W/m²** | "
        f"{cf['P_max_vs_A']:.3f} W/m² | "
        f"dual − A = {v['P_max_vs_A']['difference_kJ'] * 1e3:+.2g} J "
        f"({v['P_max_vs_A']['difference_pct_of_day']:+.1e} % of A's "
        f"{v['P_max_vs_A']['E_bio_day_kJ']:.1f} kJ) |",
        f"| P_max where dual-mode = Baseline B | **{x['P_max_vs_B']:.4f} W/m²** | "
        f"{cf['P_max_vs_B']:.4f} W/m² | "
        f"dual − B = {v['P_max_vs_B']['difference_kJ'] * 1e3:+.2g} J "
        f"({v['P_max_vs_B']['difference_pct_of_day']:+.1e} % of B's "
        f"{v['P_max_vs_B']['E_bio_day_kJ']:.2f} kJ) |",
        f"| P_standby where dual-mode = A at P_max = {p0:g} W/m² | **{x['P_standby_vs_A']:.3f} "
        "W** | "
        f"{cf['P_standby_vs_A']:.3f} W | dual − A = "
        f"{v['P_standby_vs_A']['difference_kJ'] * 1e3:+.2g} J "
        f"({v['P_standby_vs_A']['difference_pct_of_day']:+.1e} % of A's "
        f"{v['P_standby_vs_A']['E_bio_day_kJ']:.1f} kJ) |",
        "",
        f"Against the paper's experimental {p_lo:g} W/m² (paper): the dual mode needs "
        f"{x['P_max_vs_A']:.2f} W/m², {x['P_max_vs_A'] / p_lo:.1f} times the measured power "
        "density, "
        f"before it pays for its tracker against a fixed mount; at {p_lo:g} W/m² the fixed mount "
        "yields "
        f"{s['pmax_low']['A']:.1f} kJ and the dual mode {s['pmax_low']['dual']:.1f} kJ a day "
        "(ours). Against "
        f"continuous tracking it wins at any P_max above {x['P_max_vs_B']:.4f} W/m² — both carry "
        "the same "
        "standby, and the dual mode's extra drive energy is tiny. At the nominal P_max the "
        "standby budget "
        f"could grow from {x['P_standby_nominal']:.2f} W to {x['P_standby_vs_A']:.2f} W before the "
        "gain over A vanishes. Slopes of the lines (kJ per W/m² of P_max, ours): "
        + ", ".join(f"{c} {x['slope_kJ_per_W_m2'][c]:.2f}" for c in CONFIGS)
        + ". Figure: `fig13_break_even.png`.",
        "",
    ]
    return lines


def sensitivity_lines(s: dict) -> list[str]:
    rows = s["sensitivity"]
    g_a, g_b, e0 = s["gain_vs_A_pct"], s["gain_vs_B_pct"], s["nominal"]["dual"]["E_net_kJ"]
    lines = [
        f"## One-at-a-time sensitivity (±{100 * REL:.0f} %)",
        "",
        f"Each parameter scaled by 1 ∓ {REL:g} alone, the others at their defaults; only the "
        "configurations a parameter can affect are re-run (I_sat of the controller, τ_f and "
        "ΔI_hys act "
        "on the dual mode only, K_p on both trackers; A has no actuator). The culture's and the "
        "controller's I_sat move separately here, "
        "unlike the Monte Carlo. Changes from the nominal dual-mode E_net "
        f"({e0:.1f} kJ) and from the gains over A ({g_a:+.2f} %) and over B ({g_b:+.2f} %). All "
        "figures "
        "ours.",
        "",
        "| parameter | nominal | −10 %: ΔE_net dual (kJ) | Δgain vs A (pp) | Δgain vs B (pp) | "
        "+10 %: ΔE_net dual (kJ) | Δgain vs A (pp) | Δgain vs B (pp) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        m, p = r["minus"], r["plus"]
        cells = [
            _delta(side[k])
            for side in (m, p)
            for k in ("dE_net_dual_kJ", "d_gain_vs_A_pp", "d_gain_vs_B_pp")
        ]
        nominal = f"{r['nominal']:g} {r['unit']}".rstrip()
        lines.append(f"| {r['label']} | {nominal} | {' | '.join(cells)} |")
    mech = max(
        (
            abs(r[k]["dE_net_dual_kJ"])
            for r in rows
            if r["param"] in MECHANICAL
            for k in ("minus", "plus")
        ),
        default=0.0,
    )
    top_a = largest(rows, "d_gain_vs_A_pp")
    top_e = largest(rows, "dE_net_dual_kJ")
    lines += [
        "",
        "Largest effects on the gain over A: "
        + "; ".join(
            f"{r['label']} ({r['minus']['d_gain_vs_A_pp']:+.2f} / "
            f"{r['plus']['d_gain_vs_A_pp']:+.2f} pp)"
            for r in top_a
        )
        + ". On the dual-mode E_net: "
        + "; ".join(
            f"{r['label']} ({r['minus']['dE_net_dual_kJ']:+.1f} / "
            f"{r['plus']['dE_net_dual_kJ']:+.1f} kJ)"
            for r in top_e
        )
        + ". The mechanical parameters (K_v, τ_s, τ_c, J, η_drive) move E_net by "
        f"at most {mech:.2f} kJ: "
        "the drive energy is a fraction of a kJ a day. Tornado chart: `fig14_sensitivity.png`.",
        "",
    ]
    return lines


def _delta(x: float) -> str:
    """A change, to 0.01 where that shows it, else in scientific notation."""
    return f"{x:+.2f}" if abs(x) >= 0.05 or x == 0 else f"{x:+.1e}"


MECHANICAL = ("K_v", "tau_s", "tau_c", "J", "eta_drive")


def largest(rows: list[dict], k: str, n: int = 3) -> list[dict]:
    """The n rows with the largest |change| of figure k at either side."""
    return sorted(rows, key=lambda r: -max(abs(r["minus"][k]), abs(r["plus"][k])))[:n]


def miscalibration_lines(s: dict) -> list[str]:
    m = s["miscalibration"]
    lines = [
        "## Miscalibrated controller",
        "",
        "In the paper's Monte Carlo (and ours, which follows it) the controller's I_sat moves "
        "with the "
        "culture's, so the controller always knows the truth. Here one of them moves and the other "
        "stays at 450 W/m²; the last block moves both together for comparison. Dose H_over above "
        "the "
        "culture's I_sat (kJ/m² of total solar and mol photons/m² of PAR, see the calibration "
        "note). "
        "All figures ours.",
        "",
        "| case | culture I_sat (W/m²) | controller I_sat (W/m²) | gain vs A (%) | gain vs B (%) | "
        "dual dose (kJ/m²) | dual dose (mol/m² PAR) | dual banded time (h) | switches |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    names = {
        "culture": "culture varies",
        "controller": "controller varies",
        "both": "both together",
    }
    for kind in ("culture", "controller", "both"):
        for r in m[kind]:
            lines.append(
                f"| {names[kind]} | {r['I_sat_culture']:g} | {r['I_sat_controller']:g} | "
                f"{r['gain_vs_A_pct']:+.2f} | {r['gain_vs_B_pct']:+.2f} | {r['H_over_kJm2']:.1f} | "
                f"{r['dose_mol_PAR']:.2f} | {r['t_over_band_h']:.2f} | {r['switches']} |"
            )
    lines += ["", miscalibration_text(m), ""]
    return lines


def miscalibration_text(m: dict) -> str:
    c, k, b = m["culture"], m["controller"], m["both"]
    lo, hi = c[0], c[-1]
    worst = min(c + k, key=lambda r: r["gain_vs_A_pct"])
    return (
        f"With the culture at {lo['I_sat_culture']:g}…{hi['I_sat_culture']:g} W/m² and the "
        "controller "
        f"at {lo['I_sat_controller']:g} W/m², the gain over A runs {lo['gain_vs_A_pct']:+.2f}…"
        f"{hi['gain_vs_A_pct']:+.2f} % (calibrated: {b[0]['gain_vs_A_pct']:+.2f}…"
        f"{b[-1]['gain_vs_A_pct']:+.2f} %) "
        f"and over B {lo['gain_vs_B_pct']:+.2f}…{hi['gain_vs_B_pct']:+.2f} %; the dose on the "
        "culture "
        f"goes from {lo['H_over_kJm2']:.0f} to {hi['H_over_kJm2']:.0f} kJ/m² (calibrated: "
        f"{b[0]['H_over_kJm2']:.0f}…{b[-1]['H_over_kJm2']:.0f}). With the controller at "
        f"{k[0]['I_sat_controller']:g}…{k[-1]['I_sat_controller']:g} W/m² and the culture at "
        f"{k[0]['I_sat_culture']:g}, the gain over A is {k[0]['gain_vs_A_pct']:+.2f}…"
        f"{k[-1]['gain_vs_A_pct']:+.2f} % "
        "(largest when calibrated) and the dose "
        f"{k[0]['H_over_kJm2']:.0f}…{k[-1]['H_over_kJm2']:.0f} kJ/m². "
        "The energy barely cares about the calibration; the dose does. A controller set too high "
        "for its "
        f"culture (culture {lo['I_sat_culture']:g}) lets a dose of {lo['H_over_kJm2']:.0f} kJ/m² "
        "through "
        f"against {b[0]['H_over_kJm2']:.0f} when calibrated. Lowest gain over A in the table: "
        f"{worst['gain_vs_A_pct']:+.2f} % (culture {worst['I_sat_culture']:g}, controller "
        f"{worst['I_sat_controller']:g} W/m²); the dual mode stays ahead of A and B throughout"
        + (
            ""
            if all(r["gain_vs_A_pct"] > 0 and r["gain_vs_B_pct"] > 0 for r in c + k + b)
            else " — **except where a gain above is negative**"
        )
        + "."
    )


def noise_lines(s: dict) -> list[str]:
    z = s["noise_switching"]
    n0 = s["nominal"]["dual"]
    a, att = z["filter_a"], z["attenuation"]
    pw = z["paper_window"]
    lines = [
        "## Noise where it matters",
        "",
        f"The paper's noise window ({_clock(pw['start_s'])[:5]}–{_clock(pw['stop_s'])[:5]}) lies "
        f"{pw['margin_W_m2']:.0f} W/m² or more above the exit threshold (I_av ≥ "
        f"{pw['I_av_min']:.0f} W/m² "
        f"there), with the array on the tilt clamp {100 * pw['on_clamp_fraction']:.0f} % of the "
        "time "
        "(ours), so σ = 50 W/m² cannot provoke a switch there. Here the same kind of noise (a new "
        f"Gaussian draw every second, seed {z['seed']}) is added to I_av for "
        f"±{z['half_window_s'] / 60:g} min "
        "around each of the two switching instants of the clean day ("
        + " and ".join(_clock(w["instant_s"]) for w in z["windows"])
        + " local time), one window per run, for σ = "
        + ", ".join(f"{x:g}" for x in z["sigma"])
        + " W/m². The 15 s filter (a = exp(−Ts/τ_f) = "
        f"{a:.4f}) passes white noise as σ_filtered = σ·√((1 − a)/(1 + a)) = {att:.3f}·σ; the "
        "hysteresis "
        f"band is ±{z['dI_hys']:g} W/m². All figures ours.",
        "",
        "| σ (W/m²) | σ_filtered (W/m²) | switches, window at the entry | E_net (kJ) | "
        "switches, window at the exit | E_net (kJ) |",
        "|---|---|---|---|---|---|",
    ]
    w0, w1 = (z["windows"] + [None, None])[:2]
    for j, sigma in enumerate(z["sigma"]):
        cells = [f"{w['switches'][j]} | {w['E_net_kJ'][j]:.2f}" if w else "– | –" for w in (w0, w1)]
        lines.append(f"| {sigma:g} | {z['sigma_filtered'][j]:.1f} | {' | '.join(cells)} |")
    r = z["robust_up_to_sigma"]
    lines += [
        "",
        f"The day keeps its {n0['switches']} switches in both windows up to σ = {r:g} W/m² "
        "(σ_filtered = "
        f"{r * att:.1f} W/m², {2 * z['dI_hys'] / max(r * att, 1e-9):.1f} times smaller than the "
        f"{2 * z['dI_hys']:g} W/m² width of the hysteresis band): the filter, not the hysteresis "
        "alone, "
        "makes the switching robust — unfiltered, σ = 50 W/m² would exceed the band's half-width. "
        "One seed per σ, so the count at a given σ is one sample. Figure: `fig15_noise.png`.",
        "",
    ]
    return lines


def calibration_lines(s: dict) -> list[str]:
    c, rows = s["calibration"], {r["param"]: r for r in s["sensitivity"]}
    m = s["miscalibration"]["both"]
    at = c["at_I_k"]
    n = s["nominal"]
    lines = [
        "## Calibration note (Fig. 6)",
        "",
        f"The rapid-light-curve fit of the paper's Fig. 6 gives I_k ≈ {c['I_k_umol']:g} µmol m⁻² "
        "s⁻¹ "
        "(a figure MODEL.md section 10 does not list, so it is not in any paper column here). At "
        f"{c['umol_per_J']:g} µmol/J that is {c['I_k_PAR_W_m2']:.0f} W/m² of PAR, and at a PAR "
        "fraction of "
        f"{c['PAR_fraction']:g} about {c['I_k_total_W_m2']:.0f} W/m² of total solar irradiance — "
        "well below "
        f"the I_sat = {c['I_sat']:g} W/m² of the model (MODEL.md section 4). If I_k marks where "
        "the "
        "culture saturates, the model's culture saturates at "
        f"{c['I_sat'] / c['I_k_total_W_m2']:.1f} times "
        "the irradiance the paper's own light curve suggests.",
        "",
        "How the gains move with I_sat (ours): culture and controller together at "
        + ", ".join(f"{r['I_sat_culture']:g}" for r in m)
        + " W/m² give gains over A of "
        + ", ".join(f"{r['gain_vs_A_pct']:+.2f}" for r in m)
        + " % and over B of "
        + ", ".join(f"{r['gain_vs_B_pct']:+.2f}" for r in m)
        + " %; the culture's I_sat alone ±10 % moves "
        f"the gain over A by {rows['I_sat_culture']['minus']['d_gain_vs_A_pp']:+.2f} / "
        f"{rows['I_sat_culture']['plus']['d_gain_vs_A_pp']:+.2f} pp. At I_sat = "
        f"{c['I_k_total_W_m2']:.0f} "
        "W/m² (culture and controller together, one more simulation per configuration) the gain "
        "over A is "
        f"{at['gain_vs_A_pct']:+.2f} % and over B {at['gain_vs_B_pct']:+.2f} % (E_net A / B / dual "
        f"{at['A']['E_net_kJ']:.1f} / {at['B']['E_net_kJ']:.1f} / {at['dual']['E_net_kJ']:.1f} kJ, "
        f"{at['dual']['switches']} switches). Steele's response falls steeply above I_sat (at "
        "I_sat = "
        f"{c['I_k_total_W_m2']:.0f} W/m² it puts f_bio(1000 W/m²) at "
        f"{_steele(1000.0 / c['I_k_total_W_m2']):.3f}), "
        "so these figures show how much of the result rests on the calibration of I_sat; they are "
        "not "
        "a prediction for a culture whose response above I_k nobody has measured here.",
        "",
        "Doses in photons (ours, the same conversion applied to the dose above I_sat): A "
        + f"{c['dose_mol_PAR']['A']:.2f}, B {c['dose_mol_PAR']['B']:.2f}, dual-mode "
        f"{c['dose_mol_PAR']['dual']:.2f} "
        f"mol photons/m² of PAR a day ({n['A']['H_over_kJm2']:.0f} / {n['B']['H_over_kJm2']:.0f} / "
        f"{n['dual']['H_over_kJm2']:.1f} kJ/m²).",
        "",
    ]
    return lines


def provenance_notes(s: dict) -> list[str]:
    """Paragraphs for "Differences from the paper": what each compared figure means."""
    e, n, mc = s["notes"], s["nominal"], s["monte_carlo"]
    noon, tv, cap, tie = e["noon"], e["travel"], e["servo_cap"], e["grid_tie"]
    peak = PAPER["I_eff_peak"][0]
    return [
        f"**Noon peak of I_eff.** Ours is {n['dual']['I_eff_peak']:.1f} W/m² against {peak:.0f} "
        "W/m² (paper). "
        "On the tilt clamp it is fixed by geometry: I_peak·ξ·cos(θ_z − β_min) = "
        f"{noon['beam_W_m2']:.1f} × "
        f"cos({noon['zenith_deg']:.2f}° + {abs(noon['beta_min_deg']):.3f}°) = "
        f"{noon['I_eff_clamp_W_m2']:.1f} "
        f"W/m² at the noon zenith (ours, analytic). {peak:.0f} W/m² would need a clamp at "
        f"{noon['limit_for_paper_peak_deg']:.2f}°, which does not fit the linkage limit of "
        f"±{abs(noon['beta_min_deg']):.3f}° at L = 300 mm that matches the paper's ±55.6° "
        "(MODEL.md section 5).",
        f"**Duty cycle, lower bound.** A duty cycle cannot be below total travel / ω_max: the axis "
        f"travels {tv['B']['travel_deg']:.1f}° in Baseline B and {tv['dual']['travel_deg']:.1f}° "
        "in the dual "
        f"mode (sum of |Δβ| at the 1 s points), i.e. at least {tv['B']['t_min_s']:.0f} s and "
        f"{tv['dual']['t_min_s']:.0f} s of motion, duty cycles ≥ {tv['B']['duty_min_pct']:.3f} % "
        "(B) and "
        f"≥ {tv['dual']['duty_min_pct']:.3f} % (dual), ours. The paper's 0.21 % (paper) for the "
        "dual mode "
        "is B's bound from travel to within rounding, not the dual mode's, which travels twice as "
        "far "
        "(out to the defocus angle and back in Mode II).",
        "**Peak driving power, structural cap.** With the velocity servo τ_drive = K_v (u − ω), "
        "the "
        f"mechanical power τ_drive·ω peaks at ω = u/2, so it cannot exceed K_v·ω_max²/4 = "
        f"{cap['P_mech_W']:.3f} W ({cap['P_elec_W']:.3f} W electrical; this model's constants, "
        "ours). The "
        "paper's 9.5 W (paper) is out of reach of this servo law, whatever the trajectory.",
        f"**Monte Carlo, the choices made.** N = {mc['n']}, one independent U(0.9, 1.1) factor "
        "per trial "
        f"for each of I_sat, η_drive and P, numpy default_rng({mc['seed']}); the controller's "
        "I_sat is "
        "scaled with the culture's (the controller knows the truth in every trial; section "
        "Miscalibrated "
        "controller drops that assumption).",
        f"**Grid optimum, a near tie.** At P = {tie['P']:g} mm the optimum L = {tie['L_best']:g} "
        "mm beats "
        + ", ".join(
            f"L = {x:g} by {d:.3g} J"
            for x, d in zip(tie["L"], tie["below_best_J"], strict=False)
            if x <= FLAT_L and x != tie["L_best"]
        )
        + f" (ours), against a tolerance of ±{PAPER['grid_best'][1]:.1f} kJ on the optimum: the "
        "location "
        f"within L ≤ {FLAT_L:g} mm is "
        "decided by joules. Each grid point's controller clamps β_ref to that point's linkage "
        "limits (the master copies them, MODEL.md section 8): ±61.2° and wider for L ≤ 275 mm.",
    ]


def findings_lines(s: dict) -> list[str]:
    """The few figures that decide feasibility, at the top of the report (all ours)."""
    x, m, z = s["break_even"], s["miscalibration"], s["noise_switching"]
    top = largest(s["sensitivity"], "d_gain_vs_A_pp")
    c = m["culture"]
    return [
        "## For a practitioner",
        "",
        "- **Break-even P_max** (ours, from simulations): the dual mode beats the fixed mount "
        "only above "
        f"**{x['P_max_vs_A']:.2f} W/m²**, and continuous tracking above **{x['P_max_vs_B']:.4f} "
        "W/m²**; the "
        f"paper's experimental {x['P_max_paper_experimental']:g} W/m² (paper) is far below the "
        "first, so at "
        "that power density the fixed mount wins. At the nominal 7.7 W/m² the tracker's standby "
        "may grow "
        f"to {x['P_standby_vs_A']:.2f} W before the gain over A vanishes.",
        "- **Largest ±10 % sensitivities of the gain over A** (ours): "
        + "; ".join(
            f"{r['label']} {r['minus']['d_gain_vs_A_pp']:+.2f} / "
            f"{r['plus']['d_gain_vs_A_pp']:+.2f} pp"
            for r in top
        )
        + ".",
        "- **Miscalibration** (ours): culture I_sat "
        f"{c[0]['I_sat_culture']:g}…{c[-1]['I_sat_culture']:g} W/m² "
        f"under a controller set to {c[0]['I_sat_controller']:g}: gain over A "
        f"{c[0]['gain_vs_A_pct']:+.2f}…"
        f"{c[-1]['gain_vs_A_pct']:+.2f} %, over B "
        f"{c[0]['gain_vs_B_pct']:+.2f}…{c[-1]['gain_vs_B_pct']:+.2f} %, "
        f"dose {c[0]['H_over_kJm2']:.0f}…{c[-1]['H_over_kJm2']:.0f} kJ/m² (calibrated "
        f"{m['both'][0]['H_over_kJm2']:.0f}…{m['both'][-1]['H_over_kJm2']:.0f}): the gain "
        "survives, the "
        "photoprotection does not when the controller's I_sat is too high.",
        f"- **Noise at the switching instants** (ours): {s['nominal']['dual']['switches']} "
        "switches a day up "
        f"to σ = {z['robust_up_to_sigma']:g} W/m² (±{z['half_window_s'] / 60:g} min around each "
        "switch); "
        "more beyond.",
        "",
    ]


# --------------------------------------------------------------------------- report


def report(s: dict) -> dict[str, list[str]]:
    """The practitioner's parts of the paper's REPORT.md, by where they go: the findings
    at the top, the practice sections after the paper's table, the provenance notes
    among the differences."""
    return {
        "findings": findings_lines(s),
        "practice": break_even_lines(s)
        + sensitivity_lines(s)
        + miscalibration_lines(s)
        + noise_lines(s)
        + calibration_lines(s),
        "notes": provenance_notes(s),
    }
