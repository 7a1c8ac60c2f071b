"""The year study's figures (PNG), drawn from the summary and the recorded weeks."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .summary import _arr
from .tasks import DAY, MONTH_START, MONTHS, OURS, STRATEGIES


def _figures(s: dict, main: dict[str, dict], out: Path) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..figures import COLORS, label

    def tag(fig, title):
        fig.suptitle(title, fontsize=11)
        fig.text(
            0.99,
            0.005,
            f"{OURS} · {s['weather_file']}",
            ha="right",
            va="bottom",
            fontsize=7,
            color="dimgray",
        )

    def save(fig, name):
        fig.tight_layout(rect=(0, 0.03, 1, 0.95))
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
        names.append(name)

    def lab(c):
        return (
            label(c)
            if c != "A"
            else f"Baseline A (fixed {abs(s['site']['latitude']):g}°, equator-facing)"
        )

    names: list[str] = []
    strategies = [c for c in STRATEGIES if c in main]
    x = np.arange(12)
    w = 0.8 / max(1, len(strategies))

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True)
    for ax, mode, title in zip(
        axes,
        ("sun_up", "whole_day"),
        ("standby only while the sun is up (mode 2)", "standby all day (mode 1)"),
        strict=False,
    ):
        for i, c in enumerate(strategies):
            ax.bar(
                x + (i - (len(strategies) - 1) / 2) * w,
                s["monthly"][c][f"E_net_MJ_{mode}"],
                w,
                color=COLORS[c],
                label=lab(c),
            )
        ax.set_xticks(x, MONTHS)
        ax.set_title(title, fontsize=10)
        ax.axhline(0, color="k", lw=0.6)
        ax.set_ylabel("monthly net energy E_net (MJ)")
    axes[0].legend(fontsize=8)
    tag(fig, "Monthly net energy per strategy")
    save(fig, "monthly_net_energy.png")

    if "dual" in main:
        fig, ax = plt.subplots(figsize=(8, 4.2))
        for other, ls in (("A", "-"), ("B", "--")):
            if other not in main:
                continue
            for mode, mk in (("sun_up", "o"), ("whole_day", "s")):
                ax.plot(
                    x,
                    s["monthly"][f"gain_dual_over_{other}_pct"][mode],
                    ls,
                    marker=mk,
                    color=COLORS[other],
                    label=f"over {other}, standby {mode.replace('_', ' ')}",
                )
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xticks(x, MONTHS)
        ax.set_ylabel("gain of dual-mode in E_net (%)")
        ax.legend(fontsize=8)
        tag(fig, "Monthly gain of dual-mode over Baselines A and B")
        save(fig, "monthly_gain.png")

    def monthly_pair(rows: dict, ylabels: tuple[str, str], title: str, name: str, draw) -> None:
        """Two monthly panels side by side: ``rows`` maps a strategy to its (left, right)
        series, ``draw(ax, i, c, y)`` puts the i-th strategy's series y on a panel."""
        fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
        for i, (c, pair) in enumerate(rows.items()):
            for ax, y in zip(axes, pair, strict=False):
                draw(ax, i, c, y)
        for ax, ylabel in zip(axes, ylabels, strict=False):
            ax.set_ylabel(ylabel)
            ax.set_xticks(x, MONTHS)
        axes[0].legend(fontsize=8)
        tag(fig, title)
        save(fig, name)

    monthly_pair(
        {c: (s["monthly"][c]["H_over_MJm2"], s["monthly"][c]["t_over_band_h"]) for c in strategies},
        (
            "dose H_over above I_sat (MJ/m²)",
            "banded exposure t_over_band (h above I_sat + 20 W/m²)",
        ),
        "Monthly over-saturation: exposure dose and banded exposure",
        "monthly_exposure.png",
        lambda ax, i, c, y: ax.bar(
            x + (i - (len(strategies) - 1) / 2) * w, y, w, color=COLORS[c], label=lab(c)
        ),
    )

    if "dual" in main:
        sw = _arr(main["dual"], "switches")
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.hist(sw, bins=np.arange(-0.5, sw.max() + 1.5, 1), color=COLORS["dual"], edgecolor="k")
        ax.set_xlabel("mode switches in a day (dual-mode)")
        ax.set_ylabel("days")
        tag(fig, "Mode switches per day")
        save(fig, "switches_histogram.png")

    fig, ax = plt.subplots(figsize=(9, 4.5))
    xs, ticks = [], []
    for i, c in enumerate(strategies):
        r = s["strategies"][c]
        for j, mode in enumerate(("sun_up", "whole_day")):
            xp = i * 2.6 + j
            xs.append(xp)
            ticks.append(f"{c}\n{'sun up' if mode == 'sun_up' else 'all day'}")
            ax.bar(xp, r["E_bio_MJ"], 0.8, color="tab:green", label="E_bio" if xp == 0 else None)
            ax.bar(
                xp, -r["E_drive_MJ"], 0.8, color="tab:orange", label="−E_drive" if xp == 0 else None
            )
            ax.bar(
                xp,
                -r["E_standby_MJ"][mode],
                0.8,
                bottom=-r["E_drive_MJ"],
                color="tab:purple",
                label="−E_standby" if xp == 0 else None,
            )
            ax.plot(
                [xp - 0.4, xp + 0.4],
                [r["E_net_MJ"][mode]] * 2,
                "k",
                lw=2,
                label="E_net" if xp == 0 else None,
            )
    ax.set_xticks(xs, ticks, fontsize=8)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_ylabel("energy over the run (MJ)")
    ax.legend(fontsize=8)
    tag(fig, "Energy budget of the year, both standby modes")
    save(fig, "energy_budget.png")

    cy = s["canyon"]
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.bar(
        x, np.array(cy["monthly_days_blocked"]), color="tab:brown", label="days with ξ = 0 all day"
    )
    ax.plot(x, cy["monthly_days"], "k_", ms=20, label="days in the month (run)")
    ax2 = ax.twinx()
    ax2.plot(
        x, cy["monthly_beam_passed_pct"], "o-", color="tab:orange", label="beam passed ξ·DNI / DNI"
    )
    ax2.set_ylabel("beam passed by the canyon (%)")
    ax.set_ylabel("days")
    ax.set_xticks(x, MONTHS)
    ax.legend(loc="upper left", fontsize=8)
    ax2.legend(loc="upper right", fontsize=8)
    tag(fig, "Canyon effect: days in which the canyon blocks all direct light")
    save(fig, "canyon_months.png")

    for kind in ("clear", "cloudy"):
        if "dual" not in main or not main["dual"]["weeks"]:
            break
        wk = {w["start_day"]: w for w in main["dual"]["weeks"]}.get(s["weeks"].get(kind))
        if wk is None:
            continue
        t_d = np.array(wk["time"]) / DAY
        fig, axes = plt.subplots(3, 1, figsize=(11, 7.5), sharex=True)
        axes[0].plot(t_d, wk["beta"], color=COLORS["dual"], lw=0.8, label="tilt β (dual-mode)")
        if "B" in main:
            wb = {w["start_day"]: w for w in main["B"]["weeks"]}.get(s["weeks"][kind])
            if wb is not None:
                axes[0].plot(
                    np.array(wb["time"]) / DAY,
                    wb["beta"],
                    color=COLORS["B"],
                    lw=0.6,
                    label="tilt β (Baseline B)",
                )
        axes[0].set_ylabel("tilt (deg)")
        axes[0].legend(fontsize=8)
        axes[1].plot(t_d, wk["I_av"], color="tab:olive", lw=0.6, label="I_av (sensor)")
        axes[1].plot(t_d, wk["I_eff"], color=COLORS["dual"], lw=0.8, label="I_eff (dual-mode)")
        axes[1].set_ylabel("W/m²")
        axes[1].legend(fontsize=8)
        axes[2].step(t_d, wk["mode"], where="post", color="k", lw=0.8)
        axes[2].set_yticks([1, 2], ["I track", "II defocus"])
        axes[2].set_xlabel("day of year (0 = 1 January 00:00 local standard time)")
        d0 = s["weeks"][kind]
        where = "of the summer half" if MONTH_START[3] <= d0 < MONTH_START[9] else "of the run"
        tag(
            fig,
            f"The {'clearest' if kind == 'clear' else 'cloudiest'} week {where} "
            f"(days {d0}-{d0 + 6}): tilt, mode, I_eff, I_av",
        )
        save(fig, f"week_{kind}.png")

    if s.get("thermal"):
        monthly_pair(
            {
                c: (r["monthly_T_peak_C"], r["monthly_hours_above_T_max"])
                for c, r in s["thermal"].items()
            },
            ("monthly peak culture temperature T_peak (°C)", "hours at or above T_max"),
            "Thermal coupling (BpvThermal): monthly peak temperature and hours above T_max",
            "thermal_monthly.png",
            lambda ax, i, c, y: ax.plot(x, y, "o-", color=COLORS[c], label=lab(c)),
        )
    return names
