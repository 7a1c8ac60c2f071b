"""The practitioner's sections of the paper's REPORT.md, written from the summary alone."""

from __future__ import annotations

from ..common import PAPER
from .practitioner import CONFIGS, FLAT_L, REL, _steele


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
