"""The year study's summary: daily series from the runs into annual and monthly figures,
both standby modes, the diffuse share, the canyon months, the thermal totals."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .tasks import DAY, MONTH_START, MONTHS, OURS


def _arr(res: dict, key: str) -> np.ndarray:
    return np.array([np.nan if x is None else x for x in res["daily"][key]], dtype=float)


def _with_whole_day_standby(res: dict) -> dict[str, np.ndarray]:
    """Daily E_standby and E_net under both standby modes (see the module docstring)."""
    e_bio, e_drive = _arr(res, "E_bio"), _arr(res, "E_drive")
    if res["config"] == "A":
        zero = np.zeros_like(e_bio)
        return {
            "E_standby_sun": zero,
            "E_net_sun": e_bio - e_drive,
            "E_standby_whole": zero,
            "E_net_whole": e_bio - e_drive,
        }
    whole = np.full_like(e_bio, res["P_standby"] * DAY)
    return {
        "E_standby_sun": _arr(res, "E_standby"),
        "E_net_sun": _arr(res, "E_net"),
        "E_standby_whole": whole,
        "E_net_whole": e_bio - e_drive - whole,
    }


def monthly(x: np.ndarray, start_day: int = 0, how=np.sum) -> np.ndarray:
    """Monthly aggregate of a daily series that starts on ``start_day``; NaN for months
    the run does not reach."""
    day = start_day + np.arange(len(x))
    month = np.searchsorted(MONTH_START, day % 365, side="right") - 1
    return np.array([how(x[month == m]) if np.any(month == m) else np.nan for m in range(12)])


def _gain(a: float, b: float) -> float:
    """Gain of a over b in percent; NaN where b <= 0, where a percentage would mislead
    (over a loss, a better result would show as a negative gain)."""
    return 100.0 * (a / b - 1.0) if b > 0 else math.nan


def summarise(
    main: dict[str, dict],
    no_diffuse: dict[str, dict],
    thermal: dict[str, dict],
    weather_file: Path,
    site: dict,
    weeks: dict[str, int],
) -> dict:
    s: dict = {
        "weather_file": Path(weather_file).name,
        "site": site,
        "days": None,
        "strategies": {},
        "gains_pct": {},
        "monthly": {},
        "weeks": weeks,
        "provenance": OURS,
    }
    for c, r in main.items():
        s["days"] = r["days"]
        sb = _with_whole_day_standby(r)
        sw = _arr(r, "switches")
        row = {
            "E_bio_MJ": float(_arr(r, "E_bio").sum() / 1e6),
            "E_drive_MJ": float(_arr(r, "E_drive").sum() / 1e6),
            "E_standby_MJ": {
                "whole_day": float(sb["E_standby_whole"].sum() / 1e6),
                "sun_up": float(sb["E_standby_sun"].sum() / 1e6),
            },
            "E_net_MJ": {
                "whole_day": float(sb["E_net_whole"].sum() / 1e6),
                "sun_up": float(sb["E_net_sun"].sum() / 1e6),
            },
            "t_over_h": float(_arr(r, "t_over").sum() / 3600),
            "t_over_band_h": float(_arr(r, "t_over_band").sum() / 3600),
            "H_over_MJm2": float(_arr(r, "H_over").sum() / 1e6),
            "mode2_h": float(_arr(r, "mode2_time").sum() / 3600),
            "switches_per_day": {
                "median": float(np.median(sw)),
                "max": int(sw.max()),
                "mean": float(sw.mean()),
                "total": int(sw.sum()),
            },
            "long_step_s": r.get("long_step_s", 0),
        }
        if c in no_diffuse:
            nd = no_diffuse[c]
            nsb = _with_whole_day_standby(nd)
            row["diffuse"] = {
                "E_bio_MJ_without": float(_arr(nd, "E_bio").sum() / 1e6),
                "E_bio_MJ_from_diffuse": row["E_bio_MJ"] - float(_arr(nd, "E_bio").sum() / 1e6),
                "E_net_MJ_without": {
                    "whole_day": float(nsb["E_net_whole"].sum() / 1e6),
                    "sun_up": float(nsb["E_net_sun"].sum() / 1e6),
                },
                "share_of_E_bio_pct": 100.0
                * (1 - _arr(nd, "E_bio").sum() / _arr(r, "E_bio").sum()),
                "method": "a second run with the plant's dhi_in held at 0",
            }
        s["strategies"][c] = row
        start = r["start_day"]
        s["monthly"][c] = {
            "E_net_MJ_whole_day": (monthly(sb["E_net_whole"], start) / 1e6).tolist(),
            "E_net_MJ_sun_up": (monthly(sb["E_net_sun"], start) / 1e6).tolist(),
            "E_bio_MJ": (monthly(_arr(r, "E_bio"), start) / 1e6).tolist(),
            "H_over_MJm2": (monthly(_arr(r, "H_over"), start) / 1e6).tolist(),
            "t_over_band_h": (monthly(_arr(r, "t_over_band"), start) / 3600).tolist(),
            "t_over_h": (monthly(_arr(r, "t_over"), start) / 3600).tolist(),
            "switches": monthly(_arr(r, "switches"), start).tolist(),
        }
    any_r = next(iter(main.values()))
    start = any_r["start_day"]
    xi_max = _arr(any_r, "xi_max")
    s["canyon"] = {
        "days_without_direct_light": int(np.sum(xi_max == 0.0)),
        "monthly_days_blocked": monthly((xi_max == 0.0).astype(float), start).tolist(),
        "monthly_days": monthly(np.ones_like(xi_max), start).tolist(),
        "monthly_beam_passed_pct": (
            100 * monthly(_arr(any_r, "H_beam_av"), start) / monthly(_arr(any_r, "H_dni"), start)
        ).tolist(),
        "months_all_blocked": [
            MONTHS[m]
            for m in range(12)
            if monthly((xi_max == 0.0).astype(float), start)[m]
            == monthly(np.ones_like(xi_max), start)[m]
        ],
    }
    for other in ("A", "Astar", "B"):
        if "dual" in main and other in main:
            d, o = s["strategies"]["dual"], s["strategies"][other]
            s["gains_pct"][f"dual_over_{other}"] = {
                m: _gain(d["E_net_MJ"][m], o["E_net_MJ"][m]) for m in ("whole_day", "sun_up")
            }
            if other == "Astar" and "B" in main:
                b = s["strategies"]["B"]
                s["gains_pct"]["B_over_Astar"] = {
                    m: _gain(b["E_net_MJ"][m], o["E_net_MJ"][m]) for m in ("whole_day", "sun_up")
                }
            s["monthly"][f"gain_dual_over_{other}_pct"] = {
                m: [
                    _gain(a, b)
                    for a, b in zip(
                        s["monthly"]["dual"][f"E_net_MJ_{m}"],
                        s["monthly"][other][f"E_net_MJ_{m}"],
                        strict=False,
                    )
                ]
                for m in ("whole_day", "sun_up")
            }
    if thermal:
        s["thermal"] = _summarise_thermal(main, thermal)
    return s


def _summarise_thermal(main: dict[str, dict], thermal: dict[str, dict]) -> dict:
    out = {}
    for c, r in thermal.items():
        start = r["start_day"]
        e_cool = _arr(r, "E_cool")
        sb = _with_whole_day_standby(r)
        out[c] = {
            "T_peak_C": float(np.nanmax(_arr(r, "T_peak"))),
            "hours_above_T_max": float(_arr(r, "t_above_T_max").sum() / 3600),
            "mean_f_T": float(np.nanmean(_arr(r, "f_T_mean"))),
            "E_bio_MJ_with_thermal": float(_arr(r, "E_bio").sum() / 1e6),
            "E_bio_MJ_without_thermal": float(_arr(main[c], "E_bio").sum() / 1e6)
            if c in main
            else None,
            "E_cool_MJ": float(e_cool.sum() / 1e6),
            "E_net_MJ_sun_up": float(sb["E_net_sun"].sum() / 1e6),
            "system_E_net_MJ_sun_up": float((sb["E_net_sun"] - e_cool).sum() / 1e6),
            "system_E_net_MJ_whole_day": float((sb["E_net_whole"] - e_cool).sum() / 1e6),
            "cooling": r["item"].get("cooling", False),
            "monthly_T_peak_C": monthly(_arr(r, "T_peak"), start, np.max).tolist(),
            "monthly_hours_above_T_max": (monthly(_arr(r, "t_above_T_max"), start) / 3600).tolist(),
            "monthly_E_bio_MJ": (monthly(_arr(r, "E_bio"), start) / 1e6).tolist(),
            "monthly_E_cool_MJ": (monthly(e_cool, start) / 1e6).tolist(),
        }
    return out


def _clean(x):
    """JSON without NaN: NaN and infinities become null."""
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, (np.floating, np.integer)):
        return _clean(x.item())
    return x
