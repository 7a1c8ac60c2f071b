"""Each FMU alone through FMPy's own tools: validate_fmu and simulate_fmu."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu


@pytest.fixture(scope="module", params=["plant", "controller"])
def fmu(request, plant_fmu, controller_fmu):
    return {"plant": plant_fmu, "controller": controller_fmu}[request.param]


def outputs_of(path) -> list[str]:
    md = read_model_description(str(path))
    return [v.name for v in md.modelVariables if v.causality == "output"]


def assert_finite(result, names):
    for n in names:
        values = np.asarray(result[n], dtype=float)
        assert np.isfinite(values).all(), f"{n} has non-finite values"


def test_validate_fmu(fmu):
    assert validate_fmu(str(fmu)) == []


def test_default_experiment(fmu):
    md = read_model_description(str(fmu))
    exp = md.defaultExperiment
    assert (float(exp.startTime), float(exp.stopTime)) == (28800.0, 64800.0)
    assert float(exp.stepSize) == (0.1 if md.coSimulation.modelIdentifier == "BpvPlant" else 1.0)


def test_simulate_with_default_settings(fmu):
    names = outputs_of(fmu)
    result = simulate_fmu(str(fmu), output=names)
    assert result["time"][0] == 28800.0 and result["time"][-1] == pytest.approx(64800.0)
    assert_finite(result, names)


def test_plant_odd_output_interval(plant_fmu):
    """0.37 s does not divide the substep 0.1 s nor the hour: substeps split at the
    communication points and the last step is shorter; the energies must not care."""
    names = outputs_of(plant_fmu)
    start, stop = 41400.0, 45000.0
    odd = simulate_fmu(str(plant_fmu), start_time=start, stop_time=stop, output_interval=0.37, output=names)
    even = simulate_fmu(str(plant_fmu), start_time=start, stop_time=stop, output_interval=1.0, output=names)
    assert_finite(odd, names)
    assert odd["time"][-1] == pytest.approx(stop)
    assert np.all(np.diff(odd["time"]) > 0)
    for n in ("E_bio", "E_standby", "E_net"):
        assert odd[n][-1] == pytest.approx(even[n][-1], rel=1e-6), n
    assert odd["t_over"][-1] == pytest.approx(even["t_over"][-1], abs=0.5)


def test_controller_odd_output_interval(controller_fmu):
    names = outputs_of(controller_fmu)
    result = simulate_fmu(str(controller_fmu), output_interval=2.5, output=names)
    assert_finite(result, names)
    assert result["time"][-1] == pytest.approx(64800.0)
    # Inputs at their defaults (all 0): the controller tracks a zenith of 0 from a tilt
    # of 0, so it stays in Mode I and commands nothing.
    assert (result["mode"] == 1).all() and (result["switches"] == 0).all()
    assert np.abs(result["u_cmd"]).max() == 0.0
