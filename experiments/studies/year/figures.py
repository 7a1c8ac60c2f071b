"""The year study's figures (PNG), drawn from the summary and the recorded weeks."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .summary import _arr
from .tasks import DAY, MONTH_START, MONTHS, OURS, STRATEGIES


def _figures(s: dict, main: dict[str, dict], out: Path) -> list[str]:
    """Every figure of the year study into ``out``; their file names, in report order."""
    import matplotlib

    matplotlib.use("Agg")
    c = _Canvas(s, main, out)
    _monthly_net_energy(c)
    if "dual" in main:
        _monthly_gain(c)
    _monthly_exposure(c)
    if "dual" in main:
        _switches_histogram(c)
    _energy_budget(c)
    _canyon_months(c)
    for kind in ("clear", "cloudy"):
        if "dual" not in main or not main["dual"]["weeks"]:
            break
        _week(c, kind)
    if s.get("thermal"):
        _thermal_monthly(c)
    return c.names


@dataclass
class _Canvas:
    """What every figure shares: the summary, the runs, the month axis and the labels."""

    s: dict
    main: dict[str, dict]
    out: Path
    names: list[str] = field(default_factory=list)

    def __post_init__(self):
        self.strategies = [c for c in STRATEGIES if c in self.main]
        self.x = np.arange(12)
        self.w = 0.8 / max(1, len(self.strategies))

    def tag(self, fig, title):
        fig.suptitle(title, fontsize=11)
        fig.text(
            0.99,
            0.005,
            f"{OURS} · {self.s['weather_file']}",
            ha="right",
            va="bottom",
            fontsize=7,
            color="dimgray",
        )

    def save(self, fig, name):
        import matplotlib.pyplot as plt

        fig.tight_layout(rect=(0, 0.03, 1, 0.95))
        fig.savefig(self.out / name, dpi=110)
        plt.close(fig)
        self.names.append(name)

    def lab(self, c):
        from ..figures import label

        return (
            label(c)
            if c != "A"
            else f"Baseline A (fixed {abs(self.s['site']['latitude']):g}°, equator-facing)"
        )

    def bar_offset(self, i: int) -> np.ndarray:
        """The month positions of the i-th strategy's bars."""
        return self.x + (i - (len(self.strategies) - 1) / 2) * self.w

    def monthly_pair(self, rows: dict, ylabels: tuple[str, str], title: str, name: str, draw):
        """Two monthly panels side by side: ``rows`` maps a strategy to its (left, right)
        series, ``draw(ax, i, c, y)`` puts the i-th strategy's series y on a panel."""
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
        for i, (c, pair) in enumerate(rows.items()):
            for ax, y in zip(axes, pair, strict=False):
                draw(ax, i, c, y)
        for ax, ylabel in zip(axes, ylabels, strict=False):
            ax.set_ylabel(ylabel)
            ax.set_xticks(self.x, MONTHS)
        axes[0].legend(fontsize=8)
        self.tag(fig, title)
        self.save(fig, name)


def _plt():
    import matplotlib.pyplot as plt

    return plt


def _colors() -> dict:
    from ..figures import COLORS

    return COLORS


def _monthly_net_energy(c: _Canvas) -> None:
    s, x, w = c.s, c.x, c.w
    fig, axes = _plt().subplots(1, 2, figsize=(12, 4.2), sharey=True)
    for ax, mode, title in zip(
        axes,
        ("sun_up", "whole_day"),
        ("standby only while the sun is up (mode 2)", "standby all day (mode 1)"),
        strict=False,
    ):
        for i, k in enumerate(c.strategies):
            ax.bar(
                c.bar_offset(i),
                s["monthly"][k][f"E_net_MJ_{mode}"],
                w,
                color=_colors()[k],
                label=c.lab(k),
            )
        ax.set_xticks(x, MONTHS)
        ax.set_title(title, fontsize=10)
        ax.axhline(0, color="k", lw=0.6)
        ax.set_ylabel("monthly net energy E_net (MJ)")
    axes[0].legend(fontsize=8)
    c.tag(fig, "Monthly net energy per strategy")
    c.save(fig, "monthly_net_energy.png")


def _monthly_gain(c: _Canvas) -> None:
    fig, ax = _plt().subplots(figsize=(8, 4.2))
    for other, ls in (("A", "-"), ("B", "--")):
        if other not in c.main:
            continue
        for mode, mk in (("sun_up", "o"), ("whole_day", "s")):
            ax.plot(
                c.x,
                c.s["monthly"][f"gain_dual_over_{other}_pct"][mode],
                ls,
                marker=mk,
                color=_colors()[other],
                label=f"over {other}, standby {mode.replace('_', ' ')}",
            )
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xticks(c.x, MONTHS)
    ax.set_ylabel("gain of dual-mode in E_net (%)")
    ax.legend(fontsize=8)
    c.tag(fig, "Monthly gain of dual-mode over Baselines A and B")
    c.save(fig, "monthly_gain.png")


def _monthly_exposure(c: _Canvas) -> None:
    m = c.s["monthly"]
    c.monthly_pair(
        {k: (m[k]["H_over_MJm2"], m[k]["t_over_band_h"]) for k in c.strategies},
        (
            "dose H_over above I_sat (MJ/m²)",
            "banded exposure t_over_band (h above I_sat + 20 W/m²)",
        ),
        "Monthly over-saturation: exposure dose and banded exposure",
        "monthly_exposure.png",
        lambda ax, i, k, y: ax.bar(c.bar_offset(i), y, c.w, color=_colors()[k], label=c.lab(k)),
    )


def _switches_histogram(c: _Canvas) -> None:
    sw = _arr(c.main["dual"], "switches")
    fig, ax = _plt().subplots(figsize=(7, 4))
    ax.hist(sw, bins=np.arange(-0.5, sw.max() + 1.5, 1), color=_colors()["dual"], edgecolor="k")
    ax.set_xlabel("mode switches in a day (dual-mode)")
    ax.set_ylabel("days")
    c.tag(fig, "Mode switches per day")
    c.save(fig, "switches_histogram.png")


def _energy_budget(c: _Canvas) -> None:
    fig, ax = _plt().subplots(figsize=(9, 4.5))
    xs, ticks = [], []
    for i, k in enumerate(c.strategies):
        r = c.s["strategies"][k]
        for j, mode in enumerate(("sun_up", "whole_day")):
            xp = i * 2.6 + j
            xs.append(xp)
            ticks.append(f"{k}\n{'sun up' if mode == 'sun_up' else 'all day'}")
            first = xp == 0
            ax.bar(xp, r["E_bio_MJ"], 0.8, color="tab:green", label="E_bio" if first else None)
            ax.bar(
                xp, -r["E_drive_MJ"], 0.8, color="tab:orange", label="−E_drive" if first else None
            )
            ax.bar(
                xp,
                -r["E_standby_MJ"][mode],
                0.8,
                bottom=-r["E_drive_MJ"],
                color="tab:purple",
                label="−E_standby" if first else None,
            )
            ax.plot(
                [xp - 0.4, xp + 0.4],
                [r["E_net_MJ"][mode]] * 2,
                "k",
                lw=2,
                label="E_net" if first else None,
            )
    ax.set_xticks(xs, ticks, fontsize=8)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_ylabel("energy over the run (MJ)")
    ax.legend(fontsize=8)
    c.tag(fig, "Energy budget of the year, both standby modes")
    c.save(fig, "energy_budget.png")


def _canyon_months(c: _Canvas) -> None:
    cy, x = c.s["canyon"], c.x
    fig, ax = _plt().subplots(figsize=(8, 4))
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
    c.tag(fig, "Canyon effect: days in which the canyon blocks all direct light")
    c.save(fig, "canyon_months.png")


def _week(c: _Canvas, kind: str) -> None:
    """The clearest or cloudiest week: tilt, irradiance and mode of dual-mode (and B)."""
    s, main, colors = c.s, c.main, _colors()
    wk = {w["start_day"]: w for w in main["dual"]["weeks"]}.get(s["weeks"].get(kind))
    if wk is None:
        return
    t_d = np.array(wk["time"]) / DAY
    fig, axes = _plt().subplots(3, 1, figsize=(11, 7.5), sharex=True)
    axes[0].plot(t_d, wk["beta"], color=colors["dual"], lw=0.8, label="tilt β (dual-mode)")
    if "B" in main:
        wb = {w["start_day"]: w for w in main["B"]["weeks"]}.get(s["weeks"][kind])
        if wb is not None:
            axes[0].plot(
                np.array(wb["time"]) / DAY,
                wb["beta"],
                color=colors["B"],
                lw=0.6,
                label="tilt β (Baseline B)",
            )
    axes[0].set_ylabel("tilt (deg)")
    axes[0].legend(fontsize=8)
    axes[1].plot(t_d, wk["I_av"], color="tab:olive", lw=0.6, label="I_av (sensor)")
    axes[1].plot(t_d, wk["I_eff"], color=colors["dual"], lw=0.8, label="I_eff (dual-mode)")
    axes[1].set_ylabel("W/m²")
    axes[1].legend(fontsize=8)
    axes[2].step(t_d, wk["mode"], where="post", color="k", lw=0.8)
    axes[2].set_yticks([1, 2], ["I track", "II defocus"])
    axes[2].set_xlabel("day of year (0 = 1 January 00:00 local standard time)")
    d0 = s["weeks"][kind]
    where = "of the summer half" if MONTH_START[3] <= d0 < MONTH_START[9] else "of the run"
    c.tag(
        fig,
        f"The {'clearest' if kind == 'clear' else 'cloudiest'} week {where} "
        f"(days {d0}-{d0 + 6}): tilt, mode, I_eff, I_av",
    )
    c.save(fig, f"week_{kind}.png")


def _thermal_monthly(c: _Canvas) -> None:
    c.monthly_pair(
        {
            k: (r["monthly_T_peak_C"], r["monthly_hours_above_T_max"])
            for k, r in c.s["thermal"].items()
        },
        ("monthly peak culture temperature T_peak (°C)", "hours at or above T_max"),
        "Thermal coupling (BpvThermal): monthly peak temperature and hours above T_max",
        "thermal_monthly.png",
        lambda ax, i, k, y: ax.plot(c.x, y, "o-", color=_colors()[k], label=c.lab(k)),
    )
