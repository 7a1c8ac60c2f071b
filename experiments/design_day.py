"""``python -m experiments run``: the nominal design day for the three configurations.

Prints the daily energy budget in the spirit of the paper's Fig. 11 beside the paper's
values, writes ``results/design_day/trajectories.csv`` and Figs. 7, 8 and 11.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import figures, interface
from .common import PAPER, REPO, Result, gain_pct
from .master import Options
from .sweep import run_tasks, tasks_for_all

OUT = REPO / "results" / "design_day"


def simulate_design_day(overrides: dict | None = None, opt: Options | None = None,
                        backend: str = "fmu", workers: int = 2) -> dict[str, Result]:
    """The three configurations, recorded at every communication point."""
    opt = opt or Options(record=True)
    res = run_tasks(tasks_for_all("day", overrides, opt), backend, workers, label="design day")
    return {c: res[("day", c)] for c in ("A", "B", "dual")}


def eta_drive(overrides: dict | None) -> float:
    """The drive efficiency in effect (to turn electrical P_drive into mechanical power)."""
    return value(overrides, "plant", "mech.eta_drive")


def i_sat(overrides: dict | None) -> float:
    """The controller's setpoint in effect."""
    return value(overrides, "controller", "I_sat")


def value(overrides: dict | None, fmu: str, name: str) -> float:
    """A parameter as overridden, else the FMU's declared default."""
    given = (overrides or {}).get(fmu, {}).get(name)
    return float(interface.default(fmu, name) if given is None else given)


#: Labels of the three exposure figures of MODEL.md section 7, as every report shows them.
T_OVER_LABEL = "time above I_sat (knife-edge count)"
T_BAND_LABEL = "time above I_sat + {band:g} W/m² (banded)"
DOSE_LABEL = "exposure dose above I_sat, H_over"


def dose_reduction_pct(dual: Result, b: Result) -> float:
    """How much less exposure dose the dual mode takes than continuous tracking, in %."""
    return 100.0 * (1.0 - dual.H_over / b.H_over)


def budget_rows(res: dict[str, Result], eta: float, band: float | None = None) -> list[tuple[str, str, str]]:
    """(quantity, ours, paper) rows of the daily budget table.  The paper column says where
    each figure comes from: printed in the paper, implied by it, or none (only ours)."""
    a, b, d = res["A"], res["B"], res["dual"]
    band = value(None, "plant", "bio.exposure_band") if band is None else band
    a_implied = PAPER["E_net_A_implied"][0]
    rows = []
    for q, attr in (("gross biological output", "E_bio"), ("standby loss", "E_standby"),
                    ("driving loss", "E_drive"), ("net yield", "E_net")):
        paper = {"E_standby": "126.0 kJ (trackers; paper)",
                 "E_net": f"1482.6 kJ (dual; paper), {a_implied:.1f} kJ (A; implied by +6.3 %)"
                 }.get(attr, "- (not printed)")
        ours = " / ".join(f"{getattr(r, attr) / 1e3:.1f}" for r in (a, b, d)) + " kJ"
        rows.append((q + " (A / B / dual)", ours, paper))
    rows += [
        ("dual-mode gain over A", f"{gain_pct(d.E_net, a.E_net):+.2f} %", f"{PAPER['gain_vs_A'][0]:+.1f} % (paper)"),
        ("dual-mode gain over B", f"{gain_pct(d.E_net, b.E_net):+.2f} %", f"{PAPER['gain_vs_B'][0]:+.1f} % (paper)"),
        (DOSE_LABEL + " (A / B / dual)",
         " / ".join(f"{r.H_over / 1e3:.1f}" for r in (a, b, d)) + " kJ/m²", "- (not printed)"),
        ("dose reduction, dual vs B", f"{dose_reduction_pct(d, b):.1f} %", "- (not printed)"),
        (T_BAND_LABEL.format(band=band) + " (A / B / dual)",
         " / ".join(f"{r.t_over_band / 3600:.2f}" for r in (a, b, d)) + " h", "- (not printed)"),
        (T_OVER_LABEL + " (A / B / dual)",
         " / ".join(f"{r.t_over / 3600:.2f}" for r in (a, b, d)) + " h",
         "- / 5.28 / 3.08 h (paper; A not printed)"),
        ("mode switches (dual)", f"{d.switches}", "2 (paper)"),
        ("Mode II duration", f"{d.mode2_time / 3600:.2f} h", "5.28 h (paper)"),
        ("noon peak of I_eff (dual)", f"{d.I_eff_peak:.1f} W/m²", "571 W/m² (paper)"),
        ("duty cycle t_moving/run (B / dual)",
         f"{100 * b.duty_cycle:.2f} / {100 * d.duty_cycle:.2f} %", "0.21 % (paper)"),
        ("peak driving power, electrical (B / dual)",
         f"{b.P_drive_peak:.2f} / {d.P_drive_peak:.2f} W", "- (not printed)"),
        ("peak driving power, mechanical (B / dual)",
         f"{eta * b.P_drive_peak:.2f} / {eta * d.P_drive_peak:.2f} W", "9.5 W (paper)"),
    ]
    return rows


def print_budget(res: dict[str, Result], eta: float, band: float | None = None) -> None:
    rows = budget_rows(res, eta, band)
    w = max(len(r[0]) for r in rows)
    wo = max(len(r[1]) for r in rows)
    print(f"\nDaily energy budget, design day (cf. paper Fig. 11)\n{'quantity':<{w}}  {'ours':>{wo}}  paper")
    print("-" * (w + wo + 44))
    for q, ours, paper in rows:
        print(f"{q:<{w}}  {ours:>{wo}}  {paper}")


def write_trajectories(res: dict[str, Result], path: Path) -> Path:
    """One CSV: time, then ``<config>.<signal>`` for every recorded signal."""
    t = res["dual"].traj["time"]
    cols, names = [t], ["time"]
    for c in ("A", "B", "dual"):
        tr = res[c].traj
        if not np.array_equal(tr["time"], t):
            raise ValueError("configurations recorded on different time grids")
        for k, signal in tr.items():
            if k != "time":
                cols.append(signal)
                names.append(f"{c}.{k}")
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=",".join(names), comments="", fmt="%.10g")
    return path


def write_figures(res: dict[str, Result], out: Path, overrides: dict | None) -> list[Path]:
    return [figures.fig7_tracking(res["dual"], out / "fig7_tracking.png"),
            figures.fig8_irradiance(res, i_sat(overrides), out / "fig8_irradiance.png"),
            figures.fig11_budget(res, out / "fig11_energy_budget.png")]


def main(overrides: dict | None = None, opt: Options | None = None, backend: str = "fmu",
         out: Path = OUT, workers: int = 2) -> dict[str, Result]:
    res = simulate_design_day(overrides, opt, backend, workers)
    print_budget(res, eta_drive(overrides), value(overrides, "plant", "bio.exposure_band"))
    csv = write_trajectories(res, out / "trajectories.csv")
    figs = write_figures(res, out, overrides)
    print(f"\nwrote {csv.relative_to(REPO) if csv.is_relative_to(REPO) else csv}")
    for f in figs:
        print(f"wrote {f.relative_to(REPO) if f.is_relative_to(REPO) else f}")
    return res
