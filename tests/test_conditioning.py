"""Conditioning of the nominal dual-mode day through the built FMUs (MODEL.md section 6).

A relative change of 1e-10 in the servo gain K_v means nothing physically; a
well-conditioned model must answer it with changes of the same order of smallness in
every figure but those that count threshold crossings, which may move by a few substeps.
Under the event-located stick-slip rule (mech.stiction = 2, the default) the figures are
held to the bands below.  Under end-of-substep capture (1, the first version) the Mode II
loop may switch between two regimes, so its exposure and duty cycle are only printed.
"""

from __future__ import annotations

import pytest

from experiments.engine import interface
from experiments.engine.master import Options
from experiments.engine.sweep import run_tasks

EPS = (-1e-10, 1e-10)
#: How far K_v * (1 +- 1e-10) may move the dual-mode figures under the event-located rule.
T_OVER_ABS_H = 0.02
T_MOVING_REL = 0.03
H_OVER_REL = 5e-4
E_NET_REL = 1e-6
#: E_net stays well conditioned under either rule (the Mode II window does not move).
E_NET_REL_CAPTURE = 1e-4


def stiction(item: str) -> int:
    return interface.choice("plant", "mech.stiction", item)


@pytest.fixture(scope="module")
def perturbed(plant_fmu, controller_fmu):
    """{(rule, eps): Result} of the dual-mode day, eps = 0 and +-1e-10 on K_v, both rules."""
    k_v = interface.default("plant", "mech.K_v")
    opt = Options(record=False)
    tasks = [
        (
            (item, eps),
            "dual",
            {"plant": {"mech.stiction": stiction(item), "mech.K_v": k_v * (1 + eps)}},
            opt,
        )
        for item in ("event_located", "capture")
        for eps in (0.0, *EPS)
    ]
    return run_tasks(tasks, backend="fmu", workers=2, label="conditioning")


def spread_line(res: dict, item: str) -> str:
    runs = [res[(item, eps)] for eps in (0.0, *EPS)]

    def span(attr, scale=1.0):
        values = [getattr(r, attr) * scale for r in runs]
        return min(values), max(values)

    parts = [
        f"{name} {lo:.{prec}f}..{hi:.{prec}f} {unit}"
        for name, (lo, hi), prec, unit in (
            ("E_net", span("E_net", 1e-3), 4, "kJ"),
            ("t_over", span("t_over", 1 / 3600), 3, "h"),
            ("t_over_band", span("t_over_band", 1 / 3600), 3, "h"),
            ("H_over", span("H_over", 1e-3), 3, "kJ/m2"),
            ("t_moving", span("t_moving"), 0, "s"),
        )
    ]
    return f"mech.stiction = {stiction(item)} ({item}), K_v x (1 + {{0, +-1e-10}}): " + ", ".join(
        parts
    )


def test_event_located_rule_is_well_conditioned(perturbed, capsys):
    nominal = perturbed[("event_located", 0.0)]
    assert nominal.switches == 2 and nominal.t_moving > 0 and nominal.H_over > 0
    with capsys.disabled():
        print("\n" + spread_line(perturbed, "event_located"))
    for eps in EPS:
        r = perturbed[("event_located", eps)]
        assert r.switches == nominal.switches, eps
        assert abs(r.t_over - nominal.t_over) <= T_OVER_ABS_H * 3600.0, (
            eps,
            r.t_over,
            nominal.t_over,
        )
        assert abs(r.t_moving / nominal.t_moving - 1) <= T_MOVING_REL, (
            eps,
            r.t_moving,
            nominal.t_moving,
        )
        assert abs(r.H_over / nominal.H_over - 1) <= H_OVER_REL, (eps, r.H_over, nominal.H_over)
        assert abs(r.E_net / nominal.E_net - 1) <= E_NET_REL, (eps, r.E_net, nominal.E_net)
        assert abs(r.t_over_band - nominal.t_over_band) <= T_OVER_ABS_H * 3600.0, eps


def test_capture_rule_spread_is_documented(perturbed, capsys):
    """The first version's spread, printed; only its E_net is held to a band."""
    with capsys.disabled():
        print("\n" + spread_line(perturbed, "capture"))
    nominal = perturbed[("capture", 0.0)]
    for eps in EPS:
        r = perturbed[("capture", eps)]
        assert r.switches == nominal.switches == 2, eps
        assert abs(r.E_net / nominal.E_net - 1) <= E_NET_REL_CAPTURE, (eps, r.E_net, nominal.E_net)


def test_the_two_rules_are_different_runs(perturbed):
    """The parameter reaches the plant: the rules give different moving times."""
    assert perturbed[("capture", 0.0)].t_moving != perturbed[("event_located", 0.0)].t_moving
