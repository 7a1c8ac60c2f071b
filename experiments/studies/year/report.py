"""The year study's REPORT.md, written from the summary alone."""

from __future__ import annotations

import math

from .summary import _gain
from .tasks import MONTHS, OURS


def _baseline(s: dict, key: str) -> str:
    """How the report names a baseline."""
    if key == "Astar":
        return f"A* (the best fixed tilt, {s['Astar']['tilt_deg']:.1f}°)" if "Astar" in s else "A*"
    return f"Baseline {key}"


def _fmt(x, f="{:.1f}"):
    return "n/a" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f.format(x)


def report(s: dict, figures: list[str]) -> str:
    """REPORT.md of the summary ``s`` and the figures' file names."""
    L = _header(s) + _annual(s) + _gains(s) + _diffuse(s) + _canyon(s) + _monthly(s)
    L += _thermal_section(s) if s.get("thermal") else _thermal_pointer()
    L += _weeks(s) + ["## Figures", ""] + [f"- `{n}`" for n in figures] + [""]
    return "\n".join(L + _how_run(s))


def _header(s: dict) -> list[str]:
    site = s["site"]
    return [
        f"# Year-round study: {s['weather_file']} "
        f"({site['latitude']:g}° N, {site['longitude']:g}° E, UTC{site['utc_offset']:+g})",
        "",
        f"*Every figure and number here is {OURS}.* The paper simulates one cloudless design "
        "day; this is the model run for "
        f"{s['days']} days from 1 January 00:00 local standard time (t = 0, site.day_of_year = 1), "
        "driven by the weather file through BpvWeather (dni → dni_in, dhi → dhi_in, sky.source = "
        "2), "
        "the plant's site taken from the file's header. Baseline A is tilted at |latitude| = "
        f"{abs(site['latitude']):g}°, facing the equator (MODEL.md §9). Co-simulation: the Rust "
        "master `cosim/src/bin/year/` (fmi crate), Gauss–Seidel at 1 s, night in exact "
        "long steps (bit-identical to 1 s steps, tested).",
        "",
    ]


def _annual(s: dict) -> list[str]:
    """The table of annual figures per strategy."""
    st = s["strategies"]
    L = [
        "## Annual figures",
        "",
        "| strategy | E_net, standby all day (MJ) | E_net, standby sun up (MJ) | E_bio (MJ) | "
        "E_drive (MJ) | E_standby all day / sun up (MJ) | H_over (MJ/m²) | t_over_band (h) | "
        "t_over (h) | Mode II (h) | switches/day median, max |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c, r in st.items():
        sw = r["switches_per_day"]
        L.append(
            f"| {c} | {r['E_net_MJ']['whole_day']:.1f} | {r['E_net_MJ']['sun_up']:.1f} | "
            f"{r['E_bio_MJ']:.1f} | {r['E_drive_MJ']:.2f} | {r['E_standby_MJ']['whole_day']:.1f} / "
            f"{r['E_standby_MJ']['sun_up']:.1f} | {r['H_over_MJm2']:.1f} | "
            f"{r['t_over_band_h']:.0f} | "
            f"{r['t_over_h']:.0f} | {r['mode2_h']:.0f} | {sw['median']:g}, {sw['max']} |"
        )
    L.append("")
    return L


def _gains(s: dict) -> list[str]:
    """The gains of dual-mode, A*, the dose, and why dual-mode loses where it does."""
    st, L = s["strategies"], []
    g = s["gains_pct"]
    if g:
        L += ["Gains of dual-mode in annual net energy:", ""]
        for other in ("A", "Astar", "B"):
            if f"dual_over_{other}" in g:
                v = g[f"dual_over_{other}"]
                L.append(
                    f"- over {_baseline(s, other)}: **{v['whole_day']:+.1f} %** with standby all "
                    f"day, **{v['sun_up']:+.1f} %** with the electronics asleep at night."
                )
        if "B_over_Astar" in g:
            v = g["B_over_Astar"]
            L.append(
                f"- (Baseline B over A*: {v['whole_day']:+.1f} % all day, {v['sun_up']:+.1f} % "
                "sun up.)"
            )
        if "Astar" in s:
            a = s["Astar"]
            L.append(
                f"- A* is the fixed mount at the tilt that maximises this year's E_bio "
                f"(MODEL.md §13, quasi-static, golden section to 0.1°): {a['tilt_deg']:.1f}° "
                f"facing the equator, {a['E_bio_MJ_quasi_static']:.1f} MJ quasi-static, "
                f"{a['E_bio_MJ_fmu']:.1f} MJ in the FMU run; a year-round comparison is fair "
                "only against it (the culture saturates and much of its light is diffuse, so "
                "the best tilt is far below the latitude). `results/design/` asks the "
                "question for every strategy, spacing and standby."
            )
        if "dual" in st:
            for other in ("A", "B"):
                if other in st and st[other]["H_over_MJm2"] > 0:
                    L.append(
                        "- over-saturation dose H_over of dual-mode: "
                        f"{st['dual']['H_over_MJm2']:.1f} MJ/m², "
                        f"{100 * st['dual']['H_over_MJm2'] / st[other]['H_over_MJm2']:.0f} % of "
                        "Baseline "
                        f"{other}'s; banded exposure {st['dual']['t_over_band_h']:.0f} h against "
                        f"{st[other]['t_over_band_h']:.0f} h."
                    )
        L.append("")
        loses = [
            o
            for o in ("A", "Astar", "B")
            if f"dual_over_{o}" in g and min(g[f"dual_over_{o}"].values()) < 0
        ]
        if loses:
            L += _why_loses(s, loses)
    return L


def _diffuse(s: dict) -> list[str]:
    """What diffuse light contributes (from the runs without it)."""
    st, L = s["strategies"], []
    if any("diffuse" in r for r in st.values()):
        L += [
            "## What diffuse light contributes",
            "",
            "Measured by a second run of each strategy with the plant's `dhi_in` held at 0 "
            "(the controller then also sees I_dif = 0).",
            "",
            "| strategy | E_bio with diffuse (MJ) | without (MJ) | from diffuse (MJ) | share of "
            "E_bio | "
            "E_net without diffuse, sun up (MJ) |",
            "|---|---|---|---|---|---|",
        ]
        for c, r in st.items():
            if "diffuse" in r:
                d = r["diffuse"]
                L.append(
                    f"| {c} | {r['E_bio_MJ']:.1f} | {d['E_bio_MJ_without']:.1f} | "
                    f"{d['E_bio_MJ_from_diffuse']:.1f} | {d['share_of_E_bio_pct']:.1f} % | "
                    f"{d['E_net_MJ_without']['sun_up']:.1f} |"
                )
        L.append("")
    return L


def _canyon(s: dict) -> list[str]:
    """The days the canyon blocks all direct light, by month."""
    site, cy = s["site"], s["canyon"]
    L = [
        "## The canyon",
        "",
        f"At the paper's pitch the canyon factor ξ = max(0, 1 − (D/P)·cot α) is 0 below 35.9° sun "
        f"altitude. At {site['latitude']:g}° N the noon sun stays below that on "
        f"{cy['days_without_direct_light']} days of the run: on those days **no direct light "
        "reaches "
        "the culture at all, on any mount**; only diffuse light does.",
    ]
    some = [
        f"{int(n)} of {int(t)} days of {MONTHS[m]}"
        for m, (n, t) in enumerate(
            zip(cy["monthly_days_blocked"], cy["monthly_days"], strict=False)
        )
        if n is not None and t is not None and n == n and n > 0
    ]
    if some:
        L.append(
            "Days on which the canyon blocks all direct light: "
            + ", ".join(some)
            + (
                f" — the whole of {', '.join(cy['months_all_blocked'])}"
                if cy["months_all_blocked"]
                else ""
            )
            + ". On those days tracking gains nothing."
        )
    L += [
        "",
        "| month | " + " | ".join(MONTHS) + " |",
        "|---|" + "---|" * 12,
        "| days with ξ = 0 all day | "
        + " | ".join(_fmt(v, "{:.0f}") for v in cy["monthly_days_blocked"])
        + " |",
        "| beam passed ξ·DNI/DNI (%) | "
        + " | ".join(_fmt(v, "{:.0f}") for v in cy["monthly_beam_passed_pct"])
        + " |",
        "",
    ]
    return L


def _monthly(s: dict) -> list[str]:
    """Monthly net energy per strategy and the monthly gains."""
    st = s["strategies"]
    L = [
        "## Monthly net energy (MJ, standby sun up / all day)",
        "",
        "| strategy | " + " | ".join(MONTHS) + " |",
        "|---|" + "---|" * 12,
    ]
    for c in st:
        m = s["monthly"][c]
        L.append(
            f"| {c} | "
            + " | ".join(
                f"{_fmt(a)} / {_fmt(b)}"
                for a, b in zip(m["E_net_MJ_sun_up"], m["E_net_MJ_whole_day"], strict=False)
            )
            + " |"
        )
    for other in ("A", "Astar", "B"):
        key = f"gain_dual_over_{other}_pct"
        if key in s["monthly"]:
            L.append(
                f"| dual over {other} (%) | "
                + " | ".join(
                    f"{_fmt(a, '{:+.1f}')} / {_fmt(b, '{:+.1f}')}"
                    for a, b in zip(
                        s["monthly"][key]["sun_up"], s["monthly"][key]["whole_day"], strict=False
                    )
                )
                + " |"
            )
    L.append("")
    return L


def _thermal_pointer() -> list[str]:
    """Where the thermal coupling is reported when this run has none."""
    return [
        "Thermal coupling (BpvThermal) is reported by `python -m experiments year --thermal`; "
        "the "
        "committed run is `results/year/thermal/REPORT.md` (`--thermal --no-diffuse-runs --out "
        "results/year/thermal`).",
        "",
    ]


def _weeks(s: dict) -> list[str]:
    """The two recorded weeks."""
    L: list[str] = []
    if s["weeks"]:
        L += [
            "## Two weeks",
            "",
            f"Clearest week of the summer half from day {s['weeks'].get('clear')}, cloudiest from "
            "day "
            f"{s['weeks'].get('cloudy')} (by the week's DNI sum): `week_clear.png`, "
            "`week_cloudy.png` "
            "(tilt, mode, I_eff, I_av, sampled once a minute).",
            "",
        ]
    return L


def _how_run(s: dict) -> list[str]:
    """The command and how standby all day is derived."""
    return [
        "## How it was run",
        "",
        f"`{s.get('command') or 'python -m experiments year'}` with {s.get('workers', 2)} runs "
        "in parallel (its wall times are in `run.log` beside this report, not committed). "
        "Standby all day is derived from the sun-up run exactly (the plant's standby mode changes "
        "only "
        "the standby accumulator; tests/test_year.py checks it against a mode-1 run).",
        "",
    ]


def _why_loses(s: dict, losers: list[str]) -> list[str]:
    """The loss taken apart in the run's own numbers: standby, the canyon months, diffuse."""
    st = s["strategies"]
    d = st["dual"]
    L = ["### Where dual-mode loses, and why", ""]
    for o in losers:
        r = st[o]
        before = d["E_bio_MJ"] - d["E_drive_MJ"] - (r["E_bio_MJ"] - r["E_drive_MJ"])
        L.append(
            f"- Against {o}: E_bio {d['E_bio_MJ']:.1f} vs {r['E_bio_MJ']:.1f} MJ, drive "
            f"{d['E_drive_MJ']:.2f} vs {r['E_drive_MJ']:.2f} MJ, so before standby dual-mode is "
            f"{before:+.1f} MJ; standby then costs it {d['E_standby_MJ']['whole_day']:.1f} MJ "
            "(all day) / "
            f"{d['E_standby_MJ']['sun_up']:.1f} MJ (sun up) against {o}'s "
            f"{r['E_standby_MJ']['whole_day']:.1f} / {r['E_standby_MJ']['sun_up']:.1f} MJ."
        )
        if "diffuse" in d and "diffuse" in r:
            L.append(
                f"  Diffuse light gives dual-mode {d['diffuse']['E_bio_MJ_from_diffuse']:.1f} MJ "
                "of E_bio and "
                f"{o} {r['diffuse']['E_bio_MJ_from_diffuse']:.1f} MJ; without diffuse light "
                "(dhi_in = 0) "
                f"dual-mode's E_bio is {d['diffuse']['E_bio_MJ_without']:.1f} MJ against "
                f"{r['diffuse']['E_bio_MJ_without']:.1f} MJ: the tracker gains on the beam and "
                "loses on the sky, its aperture tilted by |β| (up to the linkage limit) seeing "
                "(1 + cos |β|)/2 of it, the fixed panel (1 + cos β_f)/2."
            )
    blocked = s["canyon"]["months_all_blocked"]
    if blocked and "A" in losers:
        m = s["monthly"]
        idx = [MONTHS.index(b) for b in blocked]
        dual_bio = sum(m["dual"]["E_bio_MJ"][i] for i in idx)
        a_bio = sum(m["A"]["E_bio_MJ"][i] for i in idx)
        L.append(
            f"- In {', '.join(blocked)} the canyon passes no direct light at all, so pointing "
            "gains "
            f"nothing: E_bio there is {dual_bio:.1f} MJ for dual-mode and {a_bio:.1f} MJ for A "
            "(diffuse only, seen by each aperture as (1 + cos γ)/2 of the sky)."
        )
    L.append("")
    return L


def _thermal_section(s: dict) -> list[str]:
    th = s["thermal"]
    L = [
        "## Thermal coupling (BpvThermal, f_T → bio_scale)",
        "",
        "Weather t_amb and wind_speed and the plant's I_eff drive the lumped heat balance of "
        "MODEL.md "
        "§12 (defaults: representative, not calibrated); its temperature factor f_T scales P_bio.",
        "",
        "| strategy | T_peak (°C) | hours ≥ T_max | mean f_T | E_bio without / with thermal (MJ) | "
        "E_cool (MJ) | plant E_net sun up (MJ) | system E_net − E_cool, sun up / all day (MJ) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for c, r in th.items():
        L.append(
            f"| {c}{' (cooling)' if r['cooling'] else ''} | {r['T_peak_C']:.1f} | "
            f"{r['hours_above_T_max']:.0f} | "
            f"{r['mean_f_T']:.3f} | {_fmt(r['E_bio_MJ_without_thermal'])} / "
            f"{r['E_bio_MJ_with_thermal']:.1f} | "
            f"{r['E_cool_MJ']:.1f} | {r['E_net_MJ_sun_up']:.1f} | "
            f"{r['system_E_net_MJ_sun_up']:.1f} / "
            f"{r['system_E_net_MJ_whole_day']:.1f} |"
        )
    if "dual" in th:
        for other in ("A", "B"):
            if other in th:
                d, o = th["dual"], th[other]
                diff = {
                    m: d[f"system_E_net_MJ_{m}"] - o[f"system_E_net_MJ_{m}"]
                    for m in ("whole_day", "sun_up")
                }
                pct = {m: _gain(d[f"system_E_net_MJ_{m}"], o[f"system_E_net_MJ_{m}"]) for m in diff}
                without = s["gains_pct"].get(f"dual_over_{other}", {})
                L.append(
                    f"- dual-mode over {other} with thermal coupling (system E_net): "
                    f"{diff['whole_day']:+.1f} MJ ({_fmt(pct['whole_day'], '{:+.1f}')} %) standby "
                    "all day, "
                    f"{diff['sun_up']:+.1f} MJ ({_fmt(pct['sun_up'], '{:+.1f}')} %) sun up; a "
                    "percentage "
                    f"is n/a where {other}'s system E_net is not positive "
                    f"(without: {_fmt(without.get('whole_day'), '{:+.1f}')} % / "
                    f"{_fmt(without.get('sun_up'), '{:+.1f}')} %); "
                    f"E_bio {d['E_bio_MJ_with_thermal']:.1f} vs {o['E_bio_MJ_with_thermal']:.1f} "
                    "MJ, "
                    f"hours at or above T_max {d['hours_above_T_max']:.0f} vs "
                    f"{o['hours_above_T_max']:.0f}."
                )
    L += ["", "| monthly T_peak (°C) | " + " | ".join(MONTHS) + " |", "|---|" + "---|" * 12]
    for c, r in th.items():
        L.append(f"| {c} | " + " | ".join(_fmt(v) for v in r["monthly_T_peak_C"]) + " |")
    L += ["", "| monthly hours ≥ T_max | " + " | ".join(MONTHS) + " |", "|---|" + "---|" * 12]
    for c, r in th.items():
        L.append(
            f"| {c} | "
            + " | ".join(_fmt(v, "{:.0f}") for v in r["monthly_hours_above_T_max"])
            + " |"
        )
    L.append("")
    return L
