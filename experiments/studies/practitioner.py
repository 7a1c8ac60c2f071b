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
    out = {
        "break_even": break_even(res, base, nominal),
        "sensitivity": sensitivity(res, base, nominal, practice),
        "miscalibration": {
            kind: miscalibration(res, base, nominal, practice, kind)
            for kind in ("culture", "controller", "both")
        },
        "noise_switching": noise_switching(res, base, nominal, practice),
        "calibration": calibration(res, base, nominal),
    }
    if grid is not None:
        out["notes"] = extras(res, base, grid)
    return out


def break_even(res: dict, base: dict, nominal: dict) -> dict:
    """The crossings and their verification runs: the day's energy at each crossing."""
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
    return x


def sensitivity(res: dict, base: dict, nominal: dict, practice: Practice) -> list[dict]:
    """Each parameter 10 % down and up: the dual-mode day and the gains."""
    g0 = _gains(*(nominal[c] for c in CONFIGS))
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
    return sens


def miscalibration(
    res: dict, base: dict, nominal: dict, practice: Practice, kind: str
) -> list[dict]:
    """I_sat miscalibrated in the culture, the controller or both, per value."""
    isat0 = value(base, "plant", "bio.I_sat")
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


def noise_switching(res: dict, base: dict, nominal: dict, practice: Practice) -> dict:
    """Sensor noise around each switching instant, and the paper's noise window."""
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
    noise["paper_window"] = _paper_window(base, nominal["dual"])
    clean = [
        s
        for j, s in enumerate(practice.noise_sigmas)
        if all(w["switches"][k] == nominal["dual"].switches for w in windows for k in range(j + 1))
    ]
    noise["robust_up_to_sigma"] = max(clean) if clean else 0.0
    return noise


def _paper_window(base: dict, dual) -> dict:
    """The paper's window (the plant's default noise window): how far I_av stays above
    the exit threshold there, and how much of it the array spends on the tilt clamp."""
    tr = dual.traj
    t0, t1 = (value(base, "plant", n) for n in ("sensor.noise_start", "sensor.noise_stop"))
    inside = (tr["time"] >= t0) & (tr["time"] < t1)
    lo, hi = dual.limits
    on_clamp = np.minimum(np.abs(tr["beta"] - lo), np.abs(tr["beta"] - hi)) < 0.01
    exit_threshold = value(base, "controller", "I_sat") - value(base, "controller", "dI_hys")
    return {
        "start_s": t0,
        "stop_s": t1,
        "I_av_min": float(tr["I_av"][inside].min()),
        "margin_W_m2": float(tr["I_av"][inside].min()) - exit_threshold,
        "on_clamp_fraction": float(on_clamp[inside].mean()),
    }


def calibration(res: dict, base: dict, nominal: dict) -> dict:
    """I_sat against the literature's I_k, the runs at I_k, and each day's dose in PAR."""
    ik = i_k_total_w_m2()
    r_ik = {c: res[("ik", c)] for c in CONFIGS}
    return {
        "I_sat": value(base, "plant", "bio.I_sat"),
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
