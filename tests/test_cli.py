"""Command-line overrides and scenario files (no simulation)."""

from __future__ import annotations

import json

import pytest

from experiments.__main__ import main
from experiments.common import REPO
from experiments.master import coerce, load_scenario, merge, parse_set


def test_parse_set():
    o = parse_set(["plant.array.P=75", "controller.K_p=1.0", "plant.mech.start_aligned=false"])
    assert o == {"plant": {"array.P": "75", "mech.start_aligned": "false"}, "controller": {"K_p": "1.0"}}
    for bad in ("array.P=75", "plant.array.P", "model.x=1"):
        with pytest.raises(ValueError):
            parse_set([bad])


def test_example_scenario_toml():
    overrides, window = load_scenario(REPO / "experiments" / "scenarios" / "example.toml")
    assert window == {"start": 28800.0, "stop": 64800.0}
    p, c = overrides["plant"], overrides["controller"]
    assert p["site.latitude"] == 23.5 and p["site.day_of_year"] == 172
    assert p["array.P"] == 69 and p["linkage.L"] == 300
    assert p["sensor.noise_sigma"] == 0 and p["sensor.noise_seed"] == 7
    assert p["bio.I_sat"] == 450 and c["I_sat"] == 450 and c["K_p"] == 1.25


def test_scenario_json_and_errors(tmp_path):
    f = tmp_path / "s.json"
    f.write_text(json.dumps({"geometry": {"D": 48, "stroke": 250}, "window": {"start": 43200, "stop": 45000}}))
    overrides, window = load_scenario(f)
    assert overrides["plant"] == {"array.D": 48, "linkage.stroke": 250}
    assert window == {"start": 43200.0, "stop": 45000.0}
    f.write_text(json.dumps({"weather": {"x": 1}}))
    with pytest.raises(ValueError, match="unknown section"):
        load_scenario(f)


def test_merge_later_wins():
    m = merge({"plant": {"a": 1, "b": 2}}, {"plant": {"b": 3}, "controller": {"K_p": 1}}, None)
    assert m == {"plant": {"a": 1, "b": 3}, "controller": {"K_p": 1}}


class _Var:
    def __init__(self, type_, name="x", items=()):
        self.type, self.name = type_, name
        self.declaredType = type("T", (), {"items": [type("I", (), {"name": n}) for n in items]})


def test_coerce_types():
    assert coerce(_Var("Real"), "75") == 75.0
    assert coerce(_Var("Integer"), "172") == 172
    assert coerce(_Var("Boolean"), "false") is False and coerce(_Var("Boolean"), "true") is True
    assert coerce(_Var("Enumeration", items=("tracker", "fixed")), "fixed") == 2
    assert coerce(_Var("Enumeration", items=("tracker", "fixed")), "2") == 2
    with pytest.raises(ValueError):
        coerce(_Var("Integer"), "1.5")
    with pytest.raises(ValueError):
        coerce(_Var("Boolean"), "maybe")


def test_run_rejects_bad_plant_step():
    with pytest.raises(SystemExit):
        main(["run", "--plant-step", "0.3"])
