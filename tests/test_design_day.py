"""MODEL.md section 10 through FMPy and the packaged FMUs, with the paper's tolerances.

One module fixture runs a reduced paper study on two workers (nominal day under both
stick-slip rules, a 2 x 2 (P, L) grid, an 8-trial Monte Carlo, the sensor-noise run, the
P_max = 0.54 bound, one K_v perturbation and one finer substep) through the same code path
as `python -m experiments paper`.
"""

from __future__ import annotations

import pytest

from experiments.common import PAPER
from experiments.engine import interface
from experiments.engine.master import Options
from experiments.engine.sweep import run_tasks
from experiments.studies import paper, paper_report

REDUCED = paper.Sizes(
    grid_p=(63.0, 75.0),
    grid_l=(250.0, 400.0),
    mc_n=8,
    mc_seed=42,
    cond_params=("mech.K_v",),
    cond_eps=(1e-10,),
    conv_h=(0.1, 0.05),
)


@pytest.fixture(scope="module")
def summary(plant_fmu, controller_fmu):
    tasks = paper.build_tasks(paper.merge({}), REDUCED, Options())
    res = run_tasks(tasks, backend="fmu", workers=2, label="test study")
    return paper.summarise(res, REDUCED)


def within(value, key):
    """(ok, message) for a value against PAPER[key] = (value, tolerance, unit)."""
    target, tol, unit = PAPER[key]
    return abs(value - target) <= tol, f"{key}: {value:.4g} {unit}, paper {target} ± {tol:.3g}"


@pytest.mark.parametrize(
    "key, path",
    [
        ("E_net_A", ("A", "E_net_kJ")),
        ("E_net_A_implied", ("A", "E_net_kJ")),
        ("t_over_A", ("A", "t_over_h")),
        ("E_net_dual", ("dual", "E_net_kJ")),
        ("t_over_B", ("B", "t_over_h")),
        ("t_over_dual", ("dual", "t_over_h")),
        ("mode2", ("dual", "mode2_h")),
        ("I_eff_peak", ("dual", "I_eff_peak")),
        ("E_standby", ("B", "E_standby_kJ")),
        ("E_standby", ("dual", "E_standby_kJ")),
    ],
)
def test_nominal_within_tolerance(summary, key, path):
    ok, msg = within(summary["nominal"][path[0]][path[1]], key)
    assert ok, msg


def test_fixed_mount_has_no_actuator_losses(summary):
    a = summary["nominal"]["A"]
    assert a["E_standby_kJ"] == 0 and a["E_drive_kJ"] == 0


def test_switches_exactly_two(summary):
    assert summary["nominal"]["dual"]["switches"] == 2
    assert summary["nominal"]["B"]["switches"] == 0  # tracking never leaves Mode I


def test_gains(summary):
    ok, msg = within(summary["gain_vs_A_pct"], "gain_vs_A")
    assert ok, msg
    ok, msg = within(summary["gain_vs_B_pct"], "gain_vs_B")
    assert ok, msg


def test_energy_balance(summary):
    for c, r in summary["nominal"].items():
        assert r["E_net_kJ"] == pytest.approx(
            r["E_bio_kJ"] - r["E_drive_kJ"] - r["E_standby_kJ"], rel=1e-9
        ), c


def test_sensor_noise_keeps_two_switches(summary):
    assert summary["noise"]["switches"] == 2
    # The noise only perturbs the switching signal for 30 minutes around noon.
    assert summary["noise"]["E_net_kJ"] == pytest.approx(
        summary["nominal"]["dual"]["E_net_kJ"], rel=0.01
    )


@pytest.mark.parametrize("config, key", [("dual", "pmax_dual"), ("B", "pmax_B"), ("A", "pmax_A")])
def test_pmax_low_bound(summary, config, key):
    ok, msg = within(summary["pmax_low"][config], key)
    assert ok, msg


def test_reduced_grid_shape(summary):
    e = {(g["P"], g["L"]): g["E_net_kJ"] for g in summary["grid"]}
    for length in REDUCED.grid_l:
        assert e[(75.0, length)] > e[(63.0, length)], f"no rise with P at L = {length}"
    for pitch in REDUCED.grid_p:
        assert e[(pitch, 400.0)] < e[(pitch, 250.0)], f"no fall with L at P = {pitch}"
    assert (summary["grid_best"]["P"], summary["grid_best"]["L"]) == (75.0, 250.0)
    ok, msg = within(summary["grid_best"]["E_net_kJ"], "grid_best")
    assert ok, msg


def test_reduced_monte_carlo_all_positive(summary):
    mc = summary["monte_carlo"]
    assert mc["n"] == REDUCED.mc_n
    assert mc["all_positive_A"] and mc["all_positive_B"]
    assert mc["vs_A"]["min"] > 0 and mc["vs_B"]["min"] > 0
    # The trials really are perturbed (not all the nominal case).
    assert mc["vs_A"]["max"] - mc["vs_A"]["min"] > 0.5


def test_monte_carlo_factors():
    """I_sat of plant and controller move together; each factor within +-10 %."""
    sets = paper.monte_carlo_overrides(50, 42, paper.merge({}))
    nominal = {n: interface.default("plant", n) for n in ("bio.I_sat", "mech.eta_drive", "array.P")}
    lo, hi = 1 - paper.MC_SPREAD, 1 + paper.MC_SPREAD
    for o in sets:
        assert o["plant"]["bio.I_sat"] == o["controller"]["I_sat"]
        for name, x0 in nominal.items():
            assert lo * x0 <= o["plant"][name] <= hi * x0, name
    assert sets == paper.monte_carlo_overrides(50, 42, paper.merge({}))  # reproducible


def test_exposure_figures(summary):
    """Dose and banded exposure for every configuration; the dual mode cuts the dose."""
    n = summary["nominal"]
    for c in ("A", "B", "dual"):
        r = n[c]
        assert r["H_over_kJm2"] > 0, c
        assert 0 < r["t_over_band_h"] < r["t_over_h"], c
    # Mode II holds I_eff at I_sat: the dose falls far more than the knife-edge count.
    reduction = summary["exposure"]["dose_reduction_dual_vs_B_pct"]
    assert reduction == pytest.approx(100 * (1 - n["dual"]["H_over_kJm2"] / n["B"]["H_over_kJm2"]))
    assert reduction > 90
    assert n["dual"]["t_over_band_h"] < 0.25 * n["B"]["t_over_band_h"]


def test_versions_conditioning_and_convergence_are_reported(summary):
    v, c, cv = summary["versions"], summary["conditioning"], summary["convergence"]
    assert summary["stiction"]["nominal"] == "v2"
    assert v["v2"]["dual"]["E_net_kJ"] == summary["nominal"]["dual"]["E_net_kJ"]
    assert (
        v["v1"]["dual"]["t_moving_s"] != v["v2"]["dual"]["t_moving_s"]
    )  # the rule reached the plant
    for ver in paper.VERSIONS:
        assert c[ver]["mech.K_v"]["values"]["E_net_kJ"][0] == v[ver]["dual"]["E_net_kJ"]
        assert len(c[ver]["mech.K_v"]["values"]["t_over_h"]) == 1 + len(REDUCED.cond_eps)
        assert cv[ver]["E_net_kJ"][0] == v[ver]["dual"]["E_net_kJ"]
        assert len(cv[ver]["H_over_kJm2"]) == len(REDUCED.conv_h)
    # Halving h under the event-located rule barely moves the energy and the dose.
    assert cv["v2"]["E_net_kJ"][1] == pytest.approx(cv["v2"]["E_net_kJ"][0], rel=1e-5)
    assert cv["v2"]["H_over_kJm2"][1] == pytest.approx(cv["v2"]["H_over_kJm2"][0], rel=1e-3)
    rows = (
        paper_report.conditioning_lines(summary)
        + paper_report.version_lines(summary)
        + paper_report.exposure_lines(summary)
    )
    assert any("knife-edge count" in line for line in rows)
