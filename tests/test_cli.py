"""Command-line overrides and scenario files (no simulation)."""

from __future__ import annotations

import json

import pytest

from experiments.__main__ import main
from experiments.common import REPO
from experiments.engine import interface
from experiments.engine.master import coerce, load_scenario, merge, parse_set


def test_parse_set():
    o = parse_set(["plant.array.P=75", "controller.K_p=1.0", "plant.mech.start_aligned=false"])
    assert o == {
        "plant": {"array.P": "75", "mech.start_aligned": "false"},
        "controller": {"K_p": "1.0"},
        "weather": {},
        "thermal": {},
    }
    o = parse_set(["weather.file=/data/x.epw", "thermal.cool.enabled=true"])
    assert o["weather"] == {"file": "/data/x.epw"} and o["thermal"] == {"cool.enabled": "true"}
    for bad in ("array.P=75", "plant.array.P", "model.x=1"):
        with pytest.raises(ValueError):
            parse_set([bad])


def test_example_scenario_toml(plant_fmu, controller_fmu):
    """Every section maps onto real variables, and the example is the nominal case: each
    value it sets is the FMU's default (so it cannot drift from them unnoticed)."""
    overrides, window = load_scenario(REPO / "experiments" / "scenarios" / "example.toml")
    assert (window["start"], window["stop"]) == interface.experiment("plant")[:2]
    p, c = overrides["plant"], overrides["controller"]
    assert {"site.latitude", "array.P", "linkage.L", "sensor.noise_sigma", "bio.I_sat"} <= set(p)
    assert {"K_p", "I_sat"} <= set(c)
    for fmu, values in overrides.items():
        for name, value in values.items():
            assert value == interface.default(fmu, name), (fmu, name, value)


def test_scenario_json_and_errors(tmp_path, plant_fmu):
    f = tmp_path / "s.json"
    f.write_text(
        json.dumps(
            {"geometry": {"D": 48, "stroke": 250}, "window": {"start": 43200, "stop": 45000}}
        )
    )
    overrides, window = load_scenario(f)
    assert overrides["plant"] == {"array.D": 48, "linkage.stroke": 250}
    assert window == {"start": 43200.0, "stop": 45000.0}
    f.write_text(json.dumps({"climate": {"x": 1}}))
    with pytest.raises(ValueError, match="unknown section"):
        load_scenario(f)


def test_merge_later_wins():
    m = merge({"plant": {"a": 1, "b": 2}}, {"plant": {"b": 3}, "controller": {"K_p": 1}}, None)
    assert m == {"plant": {"a": 1, "b": 3}, "controller": {"K_p": 1}, "weather": {}, "thermal": {}}
    m = merge(m, {"thermal": {"C": 2e6}}, {"thermal": {"C": 3e6}, "weather": {"file": "a.csv"}})
    assert m["thermal"] == {"C": 3e6} and m["weather"] == {"file": "a.csv"}


def test_scenario_weather_and_thermal_sections(tmp_path, plant_fmu):
    f = tmp_path / "s.toml"
    f.write_text('[weather]\nfile = "/data/x.epw"\n[thermal]\n"cool.enabled" = true\nT_max = 40\n')
    overrides, _ = load_scenario(f)
    assert overrides["weather"] == {"file": "/data/x.epw"}
    assert overrides["thermal"] == {"cool.enabled": True, "T_max": 40}
    f.write_text("[thermal]\nT_maximum = 40\n")
    with pytest.raises(ValueError, match="BpvThermal has no variable for scenario key 'T_maximum'"):
        load_scenario(f)


def test_coerce_types(plant_fmu):
    """Strings from the command line become the variable's type; a choice parameter
    also takes the name of one of its values (Enumeration or Integer alike)."""
    iface = interface.of("plant")

    def c(name, value):
        return coerce(
            iface.var(name), value, iface.choices(name) if iface.is_choice(name) else None
        )

    assert c("array.P", "75") == 75.0
    assert c("site.day_of_year", "172") == 172
    assert c("mech.start_aligned", "false") is False and c("mech.start_aligned", "true") is True
    fixed = iface.choice("mount.type", "fixed")
    assert c("mount.type", "fixed") == fixed and c("mount.type", str(fixed)) == fixed
    with pytest.raises(ValueError, match="not one of"):
        c("mount.type", "gimbal")
    with pytest.raises(ValueError):
        c("site.day_of_year", "1.5")
    with pytest.raises(ValueError):
        c("mech.start_aligned", "maybe")


def test_scenario_keys_are_checked_against_the_description(tmp_path, plant_fmu):
    f = tmp_path / "s.json"
    f.write_text(json.dumps({"geometry": {"pitch": 70}}))
    with pytest.raises(ValueError, match="no variable for scenario key 'pitch'"):
        load_scenario(f)


def test_run_rejects_bad_plant_step():
    with pytest.raises(SystemExit):
        main(["run", "--plant-step", "0.3"])


def test_run_thermal_design_day_with_cooling(run_into, tmp_path, capsys, plant_fmu, controller_fmu):
    res = run_into(
        [
            "--thermal",
            "--start",
            "43200",
            "--stop",
            "43800",
            "--set",
            "thermal.cool.enabled=true",
            "--set",
            "thermal.cool.T_set=30.2",
        ]
    )
    out = capsys.readouterr().out
    for row in (
        "culture peak temperature T_peak (A / B / dual)",
        "time at or above T_max = 42 °C",
        "mean temperature factor f_T",
        "cooling electricity E_cool",
        "system net E_net - E_cool",
    ):
        assert row in out, row
    for c in ("A", "B", "dual"):
        r = res[c]
        assert r.E_cool > 0 and r.E_system == r.E_net - r.E_cool
        assert r.traj["thermal.T"][0] == 30.0  # constant 30 °C ambient
        assert f"{r.T_peak:.2f}" in out
    assert (tmp_path / "fig_thermal.png").stat().st_size > 0
    header = (tmp_path / "trajectories.csv").read_text().splitlines()[0].split(",")
    assert {"A.thermal.T", "dual.thermal.f_T"} <= set(header)


def test_run_thermal_without_cooling_has_no_cooling_rows(
    run_into, capsys, plant_fmu, controller_fmu
):
    run_into(["--thermal", "--start", "43200", "--stop", "43260"])
    out = capsys.readouterr().out
    assert "mean temperature factor f_T" in out and "cooling electricity" not in out


def test_run_thermal_with_weather_on_the_design_days_date(run_into, plant_fmu, controller_fmu):
    from pathlib import Path

    import pvlib

    tmy3 = Path(pvlib.__file__).parent / "data" / "723170TYA.CSV"
    res = run_into(["--thermal", "--weather", str(tmy3), "--start", "43200", "--stop", "43800"])
    day = interface.default("plant", "site.day_of_year")
    t = res["dual"].traj["time"]
    assert t[0] == (day - 1) * 86400.0 + 43200.0 and t[-1] == (day - 1) * 86400.0 + 43800.0
    assert res["dual"].traj["weather.dni"].max() > 0
    assert res["A"].traj["thermal.T"][0] == res["A"].traj["weather.t_amb"][0]


def test_reference_backend_refuses_weather_and_thermal_overrides():
    # The NumPy reference has no weather or thermal model: such overrides must not be dropped.
    from experiments.engine.master import Options
    from experiments.engine.sweep import ReferenceSimulator

    opt = Options(start=43200.0, stop=43210.0, comm_step=1.0, record=False)
    with pytest.raises(ValueError, match=r"reference backend has no thermal model.*cool\.enabled"):
        ReferenceSimulator().run("dual", {"thermal": {"cool.enabled": "true"}}, opt)
    with pytest.raises(ValueError, match="no weather"):
        ReferenceSimulator().run("A", {"weather": {"file": "x.csv"}}, opt)
