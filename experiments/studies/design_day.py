"""``python -m experiments run``: the nominal design day for the three configurations.

Prints the daily energy budget in the spirit of the paper's Fig. 11 beside the paper's
values, writes ``results/design_day/trajectories.csv`` and Figs. 7, 8 and 11.

``run --thermal`` couples BpvThermal (MODEL.md section 12): constant ambient 30 °C and
2 m/s, or with ``--weather FILE`` BpvWeather's (section 11) on the design day's date
(the plant's ``site.day_of_year``) in the file's year at the file's site.  The budget
gains the culture's peak temperature, the time at or above T_max, the mean f_T and,
with cooling on, its electricity E_cool and the system's net E_net - E_cool; a figure
of T(t) and f_T(t) is written beside the others.
"""

from __future__ import annotations

import functools
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..common import (
    LABELS,
    PAPER,
    REPO,
    THERMAL_FMU,
    WEATHER_FMU,
    Result,
    fmt_or_na,
    gain_pct,
    write_atomic,
)
from ..engine import interface
from ..engine.master import FmuFiles, Options, run
from ..engine.runner import Batch, Done, Runs, Study, UsageError, executor_arguments
from ..engine.sweep import day_batch, tasks_for_all
from . import day, figures

OUT = REPO / "results" / "design_day"
CONFIGS = ("A", "B", "dual")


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
    """How much less exposure dose the dual mode takes than continuous tracking, in %;
    NaN when tracking takes none (I_eff never above I_sat: nothing to reduce)."""
    if not b.H_over > 0.0:
        return math.nan
    return 100.0 * (1.0 - dual.H_over / b.H_over)


def budget_rows(
    res: dict[str, Result], eta: float, band: float | None = None
) -> list[tuple[str, str, str]]:
    """(quantity, ours, paper) rows of the daily budget table.  The paper column says where
    each figure comes from: printed in the paper, implied by it, or none (only ours)."""
    a, b, d = res["A"], res["B"], res["dual"]
    band = value(None, "plant", "bio.exposure_band") if band is None else band
    a_implied = PAPER["E_net_A_implied"][0]
    rows = []
    for q, attr in (
        ("gross biological output", "E_bio"),
        ("standby loss", "E_standby"),
        ("driving loss", "E_drive"),
        ("net yield", "E_net"),
    ):
        paper = {
            "E_standby": "126.0 kJ (trackers; paper)",
            "E_net": f"1482.6 kJ (dual; paper), {a_implied:.1f} kJ (A; implied by +6.3 %)",
        }.get(attr, "- (not printed)")
        ours = " / ".join(f"{getattr(r, attr) / 1e3:.1f}" for r in (a, b, d)) + " kJ"
        rows.append((q + " (A / B / dual)", ours, paper))
    rows += [
        (
            "dual-mode gain over A",
            fmt_or_na(gain_pct(d.E_net, a.E_net), "{:+.2f} %"),
            f"{PAPER['gain_vs_A'][0]:+.1f} % (paper)",
        ),
        (
            "dual-mode gain over B",
            fmt_or_na(gain_pct(d.E_net, b.E_net), "{:+.2f} %"),
            f"{PAPER['gain_vs_B'][0]:+.1f} % (paper)",
        ),
        (
            DOSE_LABEL + " (A / B / dual)",
            " / ".join(f"{r.H_over / 1e3:.1f}" for r in (a, b, d)) + " kJ/m²",
            "- (not printed)",
        ),
        (
            "dose reduction, dual vs B",
            fmt_or_na(dose_reduction_pct(d, b), "{:.1f} %"),
            "- (not printed)",
        ),
        (
            T_BAND_LABEL.format(band=band) + " (A / B / dual)",
            " / ".join(f"{r.t_over_band / 3600:.2f}" for r in (a, b, d)) + " h",
            "- (not printed)",
        ),
        (
            T_OVER_LABEL + " (A / B / dual)",
            " / ".join(f"{r.t_over / 3600:.2f}" for r in (a, b, d)) + " h",
            "- / 5.28 / 3.08 h (paper; A not printed)",
        ),
        ("mode switches (dual)", f"{d.switches}", "2 (paper)"),
        ("Mode II duration", f"{d.mode2_time / 3600:.2f} h", "5.28 h (paper)"),
        ("noon peak of I_eff (dual)", f"{d.I_eff_peak:.1f} W/m²", "571 W/m² (paper)"),
        (
            "duty cycle t_moving/run (B / dual)",
            f"{100 * b.duty_cycle:.2f} / {100 * d.duty_cycle:.2f} %",
            "0.21 % (paper)",
        ),
        (
            "peak driving power, electrical (B / dual)",
            f"{b.P_drive_peak:.2f} / {d.P_drive_peak:.2f} W",
            "- (not printed)",
        ),
        (
            "peak driving power, mechanical (B / dual)",
            f"{eta * b.P_drive_peak:.2f} / {eta * d.P_drive_peak:.2f} W",
            "9.5 W (paper)",
        ),
    ]
    return rows


def thermal_rows(res: dict[str, Result], t_max: float) -> list[tuple[str, str, str]]:
    """Budget rows of the coupled thermal FMU (none without it); E_cool and the system
    net only when the culture was cooled."""
    runs = [res[c] for c in ("A", "B", "dual")]
    if not all(r.thermal for r in runs):
        return []
    beyond = "- (beyond the paper)"

    def each(f, unit):
        return " / ".join(f(r) for r in runs) + unit

    rows = [
        (
            "culture peak temperature T_peak (A / B / dual)",
            each(lambda r: f"{r.T_peak:.2f}", " °C"),
            beyond,
        ),
        (
            f"time at or above T_max = {t_max:g} °C (A / B / dual)",
            each(lambda r: f"{r.t_above_T_max / 3600:.2f}", " h"),
            beyond,
        ),
        (
            "mean temperature factor f_T (A / B / dual)",
            each(lambda r: f"{r.f_T_mean:.4f}", ""),
            beyond,
        ),
    ]
    if any(r.E_cool > 0 for r in runs):
        rows += [
            (
                "cooling electricity E_cool (A / B / dual)",
                each(lambda r: f"{r.E_cool / 1e3:.1f}", " kJ"),
                beyond,
            ),
            (
                "system net E_net - E_cool (A / B / dual)",
                each(lambda r: f"{r.E_system / 1e3:.1f}", " kJ"),
                beyond,
            ),
        ]
    return rows


def print_budget(
    res: dict[str, Result],
    eta: float,
    band: float | None = None,
    extra: list[tuple[str, str, str]] | None = None,
) -> None:
    rows = budget_rows(res, eta, band) + (extra or [])
    w = max(len(r[0]) for r in rows)
    wo = max(len(r[1]) for r in rows)
    print(
        f"\nDaily energy budget, design day (cf. paper Fig. 11)\n{'quantity':<{w}}  "
        f"{'ours':>{wo}}  paper"
    )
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
    buf = io.StringIO()
    np.savetxt(
        buf, np.column_stack(cols), delimiter=",", header=",".join(names), comments="", fmt="%.10g"
    )
    return write_atomic(path, buf.getvalue())


def write_figures(res: dict[str, Result], out: Path, overrides: dict | None) -> list[Path]:
    return [
        figures.fig7_tracking(res["dual"], out / "fig7_tracking.png"),
        figures.fig8_irradiance(res, i_sat(overrides), out / "fig8_irradiance.png"),
        figures.fig11_budget(res, out / "fig11_energy_budget.png"),
    ]


def simulate_coupled(
    overrides: dict | None, opt: Options, thermal: bool, weather: Path | str | None
) -> dict[str, Result]:
    """The three configurations with the thermal and/or weather FMU, one after the other
    through the master.  With weather the window moves to the design day's date
    (``site.day_of_year``) in the weather file's year (t = 0: 1 January 00:00)."""
    overrides = {k: dict(v) for k, v in (overrides or {}).items()}
    if weather is not None:
        day = int(value(overrides, "plant", "site.day_of_year"))
        shift = (day - 1) * 86400.0
        opt = Options(
            opt.start + shift, opt.stop + shift, opt.comm_step, opt.plant_substeps, opt.record
        )
        overrides.setdefault("weather", {})["file"] = str(Path(weather).resolve())
        overrides["plant"] = {
            k: v for k, v in overrides.get("plant", {}).items() if k != "site.day_of_year"
        }
    files = FmuFiles(
        weather=WEATHER_FMU if weather is not None else None,
        thermal=THERMAL_FMU if thermal else None,
    )
    try:
        return {c: run(files, c, overrides, opt) for c in ("A", "B", "dual")}
    finally:
        files.cleanup()


def fig_thermal(res: dict[str, Result], t_max: float, path: Path) -> Path:
    """Culture temperature T(t) and temperature factor f_T(t) of the three strategies."""
    import matplotlib.pyplot as plt

    fig, (ax_t, ax_f) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for c in ("A", "B", "dual"):
        tr = res[c].traj
        clock = (tr["time"] % 86400.0) / 3600.0
        ax_t.plot(clock, tr["thermal.T"], label=LABELS[c])
        ax_f.plot(clock, tr["thermal.f_T"], label=LABELS[c])
        if "weather.t_amb" in tr and c == "A":
            ax_t.plot(clock, tr["weather.t_amb"], color="grey", ls=":", label="ambient t_amb")
    ax_t.axhline(t_max, color="red", ls="--", lw=0.8, label=f"T_max = {t_max:g} °C")
    ax_t.set_ylabel("culture temperature T (°C)")
    ax_f.set_ylabel("temperature factor f_T")
    ax_f.set_xlabel("local clock time (h)")
    ax_t.legend(fontsize=8)
    ax_t.grid(alpha=0.3)
    ax_f.grid(alpha=0.3)
    return figures._save(fig, path)


# --------------------------------------------------------------------------- study


@dataclass
class Plan:
    """The design day's overrides, window and couplings."""

    overrides: dict
    opt: Options
    backend: str
    thermal: bool
    weather: Path | str | None
    out: Path


def arguments(p) -> None:
    day.arguments(p)
    executor_arguments(p)
    p.add_argument(
        "--plant-step",
        type=float,
        help="plant doStep size inside each controller step (default: the "
        "plant's DefaultExperiment step)",
    )
    p.add_argument(
        "--thermal",
        action="store_true",
        help="couple BpvThermal (ambient 30 °C, 2 m/s unless --weather)",
    )
    p.add_argument(
        "--weather",
        metavar="FILE",
        help="couple BpvWeather reading FILE (TMY3, EPW or CSV), on the design day's date",
    )
    p.add_argument("--out", metavar="DIR", help="output directory (default results/design_day)")


def plan(args) -> Plan:
    """The overrides, window and couplings checked; coupled runs refuse executor options."""
    coupled = args.thermal or args.weather is not None
    if coupled:
        # The coupled runs go one after the other through this process's master.
        ignored = [
            o
            for o, given in (
                ("--scheduler", args.scheduler),
                ("--resume", args.resume),
                ("--workers", args.workers),
            )
            if given is not None
        ]
        if ignored:
            raise UsageError(
                f"run --thermal/--weather runs the three configurations in this process: "
                f"{', '.join(ignored)} would be ignored; leave "
                f"{'them' if len(ignored) > 1 else 'it'} out"
            )
        if args.weather is not None and not Path(args.weather).is_file():
            # A FIFO or device would block the reader; a missing file would fail later.
            what = "no such file" if not Path(args.weather).exists() else "not a regular file"
            raise UsageError(f"--weather {args.weather}: {what}")
        if args.backend != "fmu":
            raise ValueError("--thermal and --weather need the FMU backend")
    overrides, start, stop = day.overrides_and_window(args)
    # The controller's natural step is the communication step; the plant may take smaller ones.
    comm = interface.experiment("controller")[2]
    plant_step = (
        args.plant_step if args.plant_step is not None else interface.experiment("plant")[2]
    )
    n_sub = round(comm / plant_step)
    if n_sub < 1 or abs(n_sub * plant_step - comm) > 1e-12 * comm:
        raise UsageError(f"--plant-step must divide the communication step {comm:g} s")
    return Plan(
        overrides,
        Options(start, stop, comm, n_sub, True),
        args.backend,
        args.thermal,
        args.weather,
        Path(args.out) if args.out else OUT,
    )


def day_tasks(plan: Plan):
    """The three configurations: on the executor, or coupled in this process."""
    if plan.thermal or plan.weather is not None:
        yield Batch("coupled design day", list(CONFIGS), functools.partial(_coupled_runs, plan))
    else:
        yield day_batch(tasks_for_all("day", plan.overrides, plan.opt), plan.backend, "design day")


def _coupled_runs(plan: Plan, configs: list, runs: Runs, label: str) -> dict:
    runs.sims += len(configs)
    res = simulate_coupled(plan.overrides, plan.opt, plan.thermal, plan.weather)
    return {("day", c): res[c] for c in configs}


def summarise(plan: Plan, done: Done) -> dict[str, Result]:
    return {c: done[("day", c)] for c in CONFIGS}


def report(plan: Plan, res: dict[str, Result], done: Done) -> None:
    """The budget printed; the trajectories and the figures written."""
    overrides, out = plan.overrides, plan.out
    t_max = value(overrides, "thermal", "T_max") if plan.thermal else math.nan
    print_budget(
        res,
        eta_drive(overrides),
        value(overrides, "plant", "bio.exposure_band"),
        thermal_rows(res, t_max) if plan.thermal else None,
    )
    csv = write_trajectories(res, out / "trajectories.csv")
    figs = write_figures(res, out, overrides)
    if plan.thermal:
        figs.append(fig_thermal(res, t_max, out / "fig_thermal.png"))
    print(f"\nwrote {csv.relative_to(REPO) if csv.is_relative_to(REPO) else csv}")
    for f in figs:
        print(f"wrote {f.relative_to(REPO) if f.is_relative_to(REPO) else f}")


STUDY = Study(
    name="run",
    help="co-simulate the design day for the three configurations",
    arguments=arguments,
    plan=plan,
    tasks=day_tasks,
    summarise=summarise,
    report=report,
)
