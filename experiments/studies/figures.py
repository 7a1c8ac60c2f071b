"""The paper's figures (7-12) from simulation results, drawn with matplotlib's Agg backend."""

from __future__ import annotations

import io
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; no display on the build machine
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..common import LABELS, Result, write_atomic  # noqa: E402
from ..engine import interface  # noqa: E402

COLORS = {"A": "tab:gray", "B": "tab:blue", "dual": "tab:red"}


def _hours(t: np.ndarray) -> np.ndarray:
    return np.asarray(t) / 3600.0


def label(config: str) -> str:
    """Legend text of a configuration; Baseline A with its plane (the FMU defaults)."""
    if config != "A":
        return LABELS[config]
    tilt, facing = (
        interface.default("plant", n) for n in ("mount.fixed_tilt", "mount.fixed_azimuth")
    )
    compass = {0.0: "N", 90.0: "E", 180.0: "S", 270.0: "W"}.get(facing % 360.0, f"{facing:g}°")
    return f"Baseline A (fixed {tilt:g}° {compass})"


def _mode2_spans(traj: dict) -> list[tuple[float, float]]:
    """(start, end) in hours of every interval in Mode II (defocusing)."""
    on = np.asarray(traj["mode"]) == interface.choice("controller", "mode", "defocusing")
    t = _hours(traj["time"])
    edges = np.flatnonzero(np.diff(np.concatenate(([0], on.astype(int), [0]))))
    return [(t[a], t[min(b, len(t) - 1)]) for a, b in zip(edges[::2], edges[1::2], strict=False)]


def _shade_mode2(ax, traj: dict) -> None:
    for i, (a, b) in enumerate(_mode2_spans(traj)):
        ax.axvspan(a, b, color="gold", alpha=0.25, label="Mode II" if i == 0 else None)


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, dpi=130, format=Path(path).suffix.lstrip(".") or "png")
    plt.close(fig)
    return write_atomic(path, buf.getvalue())  # never a truncated figure after Ctrl-C


def fig7_tracking(dual: Result, path: Path) -> Path:
    """Zenith reference, commanded and actual tilt; Mode II shaded; linkage limits dotted.
    β_ref is drawn dashed over β (they lie within a fraction of a degree), and the lower
    panel shows their difference."""
    tr = dual.traj
    t = _hours(tr["time"])
    fig, (ax, ax2) = plt.subplots(
        2, 1, figsize=(8, 6), sharex=True, gridspec_kw={"height_ratios": [3, 1]}
    )
    _shade_mode2(ax, tr)
    ax.plot(t, tr["sun_zenith"], "k:", lw=1.2, label="zenith reference θz")
    ax.plot(t, tr["beta"], color="tab:red", lw=2.4, alpha=0.7, label="actual tilt β")
    ax.plot(
        t,
        tr["beta_ref"],
        color="tab:blue",
        lw=1.2,
        ls=(0, (4, 3)),
        label="commanded β_ref (dashed)",
    )
    _shade_mode2(ax2, tr)
    err = np.asarray(tr["beta_ref"]) - np.asarray(tr["beta"])
    ax2.plot(t, err, color="tab:blue", lw=0.8)
    # The steps at the mode switches would flatten the rest: clip them and say so.
    lim = 1.0
    ax2.set_ylim(-lim, lim)
    k = int(np.argmax(np.abs(err)))
    if abs(err[k]) > lim:
        ax2.annotate(
            f"clipped: {err[k]:+.1f}° at the switch",
            xy=(t[k], np.sign(err[k]) * lim * 0.9),
            xytext=(t[k] + 0.3, -0.8 * np.sign(err[k]) * lim),
            fontsize=7,
            arrowprops={"arrowstyle": "->"},
        )
    ax2.set_ylabel("β_ref − β (deg)")
    ax2.set_xlabel("local time (h)")
    ax2.grid(alpha=0.3)
    lo, hi = dual.limits
    for i, b in enumerate((lo, hi)):
        ax.axhline(
            b,
            color="tab:purple",
            ls=":",
            lw=1.2,
            label=f"linkage limits ±{abs(hi):.1f}°" if i == 0 else None,
        )
    ax.set_ylabel("angle (deg)")
    ax.set_title("Fig. 7 - tracking trajectories under dual-mode control")
    ax.legend(loc="lower left", fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def fig8_irradiance(
    results: dict[str, Result], i_sat: float, path: Path, dose_mol: dict[str, float] | None = None
) -> Path:
    """I_eff of the three strategies, the I_sat line and the Mode II window; the area
    above I_sat shaded per strategy (its integral is the dose H_over), with the banded
    exposure hours and the doses in a box."""
    fig, ax = plt.subplots(figsize=(8, 5))
    _shade_mode2(ax, results["dual"].traj)
    text = []
    for c in ("A", "B", "dual"):
        r = results[c]
        tr = r.traj
        t, i_eff = _hours(tr["time"]), np.asarray(tr["I_eff"])
        ax.plot(t, i_eff, color=COLORS[c], lw=1.4, label=label(c))
        ax.fill_between(t, i_sat, i_eff, where=i_eff > i_sat, color=COLORS[c], alpha=0.18, lw=0)
        mol = f", {dose_mol[c]:.2f} mol/m² PAR" if dose_mol else ""
        text.append(
            f"{c}: dose {r.H_over / 1e3:.0f} kJ/m²{mol}; "
            f"{r.t_over_band / 3600:.2f} h banded, {r.t_over / 3600:.2f} h knife-edge"
        )
    ax.text(
        0.99,
        0.98,
        "above I_sat (shaded):\n" + "\n".join(text),
        transform=ax.transAxes,
        ha="right",
        va="top",
        fontsize=7,
        bbox={"boxstyle": "round", "fc": "w", "alpha": 0.85},
    )
    ax.axhline(i_sat, color="k", ls="--", lw=1, label=f"I_sat = {i_sat:.0f} W/m²")
    # Room above the curves for the box.
    ax.set_ylim(top=1.22 * max(float(np.max(results[c].traj["I_eff"])) for c in results))
    peak = results["dual"].I_eff_peak
    ax.annotate(
        f"dual-mode peak {peak:.0f} W/m²",
        xy=(12, peak),
        xytext=(13.2, peak + 80),
        arrowprops={"arrowstyle": "->"},
        fontsize=8,
    )
    ax.set_xlabel("local time (h)")
    ax.set_ylabel("effective irradiance I_eff (W/m²)")
    ax.set_title("Fig. 8 - effective irradiance of the three strategies")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def fig9_canyon(curves: dict[float, Result], path: Path) -> Path:
    """Canyon factor xi and effective beam irradiance xi*DNI for several pitches."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    colors = plt.cm.viridis(np.linspace(0.1, 0.85, len(curves)))
    dni_shown = False
    for color, (pitch, res) in zip(colors, sorted(curves.items()), strict=False):
        tr = res.traj
        t = _hours(tr["time"])
        a1.plot(t, tr["xi"], color=color, label=f"P = {pitch:g} mm")
        a2.plot(t, tr["xi"] * tr["dni"], color=color, label=f"P = {pitch:g} mm")
        if not dni_shown:
            a2.plot(t, tr["dni"], "k--", lw=1, label="unshaded DNI")
            dni_shown = True
        lit = np.flatnonzero(tr["xi"] > 0)
        if lit.size:  # where the canyon shadow starts/stops covering the whole tube
            for ax in (a1, a2):
                for k in (lit[0], lit[-1]):
                    ax.axvline(t[k], color=color, ls=":", lw=1)
    a1.set_ylabel("canyon factor ξ (dimensionless)")
    a2.set_ylabel("beam irradiance (W/m²)")
    for ax in (a1, a2):
        ax.set_xlabel("local time (h)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    a1.set_title("Fig. 9a - shading penalty factor")
    a2.set_title("Fig. 9b - effective beam irradiance")
    return _save(fig, path)


def fig10_grid(
    pitches: list[float],
    lengths: list[float],
    energy_kj: np.ndarray,
    nominal: tuple[float, float],
    path: Path,
) -> Path:
    """Heat map of dual-mode net energy over (P, L) with the optimum and the nominal point."""
    fig, ax = plt.subplots(figsize=(7.5, 5))
    im = ax.imshow(
        energy_kj.T,
        origin="lower",
        aspect="auto",
        cmap="viridis",
        extent=(pitches[0] - 1, pitches[-1] + 1, lengths[0] - 12.5, lengths[-1] + 12.5),
    )
    fig.colorbar(im, ax=ax, label="daily net energy (kJ)")
    for i, p in enumerate(pitches):
        for j, length in enumerate(lengths):
            ax.text(
                p, length, f"{energy_kj[i, j]:.0f}", ha="center", va="center", fontsize=6, color="w"
            )
    i, j = np.unravel_index(np.argmax(energy_kj), energy_kj.shape)
    ax.plot(
        pitches[i],
        lengths[j],
        "k*",
        ms=20,
        mfc="none",
        mew=1.5,
        label=f"optimum {energy_kj[i, j]:.1f} kJ (P = {pitches[i]:g}, L = {lengths[j]:g})",
    )
    ax.plot(
        *nominal,
        "s",
        color="tab:red",
        mfc="none",
        ms=22,
        mew=1.8,
        label=f"nominal P = {nominal[0]:g}, L = {nominal[1]:g}",
    )
    ax.set_xlabel("tube pitch P (mm)")
    ax.set_ylabel("link length L (mm)")
    ax.set_title("Fig. 10 - dual-mode daily net energy over (P, L)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, fontsize=8)
    return _save(fig, path)


def fig11_budget(results: dict[str, Result], path: Path) -> Path:
    """Stacked bars: net yield, standby loss and driving loss summing to gross output."""
    configs = ["A", "B", "dual"]
    net = np.array([results[c].E_net for c in configs]) / 1e3
    standby = np.array([results[c].E_standby for c in configs]) / 1e3
    drive = np.array([results[c].E_drive for c in configs]) / 1e3
    x = np.arange(len(configs))
    fig, ax = plt.subplots(figsize=(7, 4.8))
    ax.bar(x, net, color=[COLORS[c] for c in configs], label="net yield")
    ax.bar(x, standby, bottom=net, color="w", edgecolor="k", hatch="//", label="standby loss")
    ax.bar(
        x, drive, bottom=net + standby, color="w", edgecolor="k", hatch="xx", label="driving loss"
    )
    for xi, n, d, g in zip(x, net, drive, net + standby + drive, strict=False):
        ax.text(xi, n / 2, f"net\n{n:.1f} kJ", ha="center", va="center", color="w", fontsize=9)
        # The driving loss is far too thin to see as a bar segment: print it.
        ax.text(xi, g + 15, f"gross {g:.1f} kJ\n(drive {d:.2f} kJ)", ha="center", fontsize=8)
    # The dual mode's gains, the figures the budget is drawn for.
    gains = [f"{100 * (net[2] / net[k] - 1):+.1f} % vs {configs[k]}" for k in (0, 1)]
    ax.text(
        x[2],
        net[2] * 0.18,
        "\n".join(gains),
        ha="center",
        va="center",
        color="w",
        fontsize=9,
        fontweight="bold",
    )
    ax.set_xticks(x, [label(c) for c in configs], fontsize=8)
    ax.set_ylabel("daily energy (kJ)")
    ax.set_ylim(0, 1.25 * (net + standby + drive).max())
    ax.set_title("Fig. 11 - daily energy budget (gross = net + standby + drive)")
    ax.legend(loc="upper left", ncol=3, fontsize=8)
    return _save(fig, path)


def fig12_monte_carlo(gain_a: np.ndarray, gain_b: np.ndarray, seed: int, path: Path) -> Path:
    """Box plot of the Monte Carlo gains over A and B with jittered trial points."""
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    data = [gain_a, gain_b]
    ax.boxplot(data, whis=1.5, widths=0.45, showfliers=False)
    rng = np.random.default_rng(seed)
    for k, d in enumerate(data, start=1):
        ax.plot(k + rng.uniform(-0.12, 0.12, d.size), d, "o", ms=3, alpha=0.6)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks(
        [1, 2],
        [
            f"vs Baseline A\n{gain_a.mean():+.1f} ± {gain_a.std(ddof=1):.1f} %",
            f"vs Baseline B\n{gain_b.mean():+.1f} ± {gain_b.std(ddof=1):.1f} %",
        ],
    )
    ax.set_ylabel("daily net energy gain (%)")
    ax.set_title(f"Fig. 12 - Monte Carlo, N = {gain_a.size}, ±10 % on I_sat, η_drive, P")
    ax.grid(alpha=0.3, axis="y")
    return _save(fig, path)


def fig13_break_even(x: dict, nominal: dict[str, Result], path: Path) -> Path:
    """Net energy vs P_max for A, B and dual (lines through the two simulated points), the
    simulated points, the crossings (with their verification runs) and the paper's P_max."""
    p_lo, p0 = x["P_max_points"]
    p = np.linspace(0.0, 1.15 * max(p0, x["P_max_vs_A"]), 200)
    fig, ax = plt.subplots(figsize=(8, 5))
    for c in ("A", "B", "dual"):
        s, b = x["slope_kJ_per_W_m2"][c], x["intercept_kJ"][c]
        ax.plot(p, s * p + b, color=COLORS[c], lw=1.4, label=label(c))
        ax.plot([p_lo, p0], [s * p_lo + b, s * p0 + b], "o", color=COLORS[c], ms=5)
    v = x["verification"]
    for which, other, mk in (("P_max_vs_A", "A", "D"), ("P_max_vs_B", "B", "s")):
        px = x[which]
        ax.axvline(px, color=COLORS[other], ls=":", lw=1)
        ax.plot(
            px,
            v[which]["E_net_dual_kJ"],
            mk,
            color="k",
            mfc="none",
            ms=9,
            label=f"dual = {other} at P_max = {px:.3g} W/m² (simulated)",
        )
    ax.axvline(
        p_lo, color="tab:green", ls="--", lw=1, label=f"paper's experimental P_max = {p_lo:g} W/m²"
    )
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("maximum power density P_max (W/m²)")
    ax.set_ylabel("daily net energy E_net (kJ)")
    ax.set_title("Break-even: net energy vs P_max (dots: simulated; lines: through them)")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    return _save(fig, path)


def fig14_tornado(rows: list[dict], path: Path) -> Path:
    """Tornado chart: change of the dual-mode E_net and of the gain over A at −10 % / +10 %."""
    order = sorted(
        rows, key=lambda r: max(abs(r["minus"]["dE_net_dual_kJ"]), abs(r["plus"]["dE_net_dual_kJ"]))
    )
    fig, axes = plt.subplots(1, 3, figsize=(13, 5.5), sharey=True)
    y = np.arange(len(order))
    for ax, k, title, unit in (
        (axes[0], "dE_net_dual_kJ", "dual-mode E_net", "kJ"),
        (axes[1], "d_gain_vs_A_pp", "gain over A", "pp"),
        (axes[2], "d_gain_vs_B_pp", "gain over B", "pp"),
    ):
        ax.barh(y, [r["minus"][k] for r in order], color="tab:blue", alpha=0.8, label="−10 %")
        ax.barh(y, [r["plus"][k] for r in order], color="tab:red", alpha=0.6, label="+10 %")
        ax.axvline(0, color="k", lw=0.8)
        ax.set_xlabel(f"change of {title} ({unit})")
        ax.grid(alpha=0.3, axis="x")
    axes[0].set_yticks(y, [r["label"] for r in order], fontsize=8)
    axes[0].legend(fontsize=8, loc="lower right")
    fig.suptitle("One-at-a-time sensitivity, each parameter ±10 % (ours)")
    return _save(fig, path)


def fig15_noise(z: dict, path: Path) -> Path:
    """Mode switches per day and E_net against the noise σ, noise around each switching instant."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    sigma = np.array(z["sigma"])
    for w, name, mk in zip(
        z["windows"],
        ("window at the entry to Mode II", "window at the exit"),
        ("o-", "s--"),
        strict=False,
    ):
        a1.plot(sigma, w["switches"], mk, label=name)
        a2.plot(sigma, w["E_net_kJ"], mk, label=name)
    a1.set_ylabel("mode switches per day (count)")
    a2.set_ylabel("daily net energy E_net (kJ)")
    sec = a1.secondary_xaxis(
        "top", functions=(lambda s: s * z["attenuation"], lambda s: s / z["attenuation"])
    )
    sec.set_xlabel("filtered σ (W/m²)")
    for ax in (a1, a2):
        ax.set_xlabel("sensor noise σ (W/m²)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    a1.set_title(f"±{z['half_window_s'] / 60:g} min of noise around each switch", fontsize=10)
    return _save(fig, path)
