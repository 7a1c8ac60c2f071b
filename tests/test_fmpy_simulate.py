"""Each FMU alone through FMPy's simulate_fmu (validate_fmu: test_fmu_archive.py)."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from experiments.engine import interface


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


def test_simulate_with_default_settings(fmu):
    names = outputs_of(fmu)
    de = read_model_description(str(fmu)).defaultExperiment
    result = simulate_fmu(str(fmu), output=names)
    assert result["time"][0] == float(de.startTime)
    assert result["time"][-1] == pytest.approx(float(de.stopTime))
    assert_finite(result, names)


def test_plant_odd_output_interval(plant_fmu):
    """0.37 s does not divide the substep 0.1 s nor the hour: substeps split at the
    communication points and the last step is shorter; the energies must not care."""
    names = outputs_of(plant_fmu)
    start, stop = 41400.0, 45000.0  # the hour around noon: slew, limit, stick-slip
    odd = simulate_fmu(
        str(plant_fmu), start_time=start, stop_time=stop, output_interval=0.37, output=names
    )
    even = simulate_fmu(
        str(plant_fmu), start_time=start, stop_time=stop, output_interval=1.0, output=names
    )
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
    assert result["time"][-1] == pytest.approx(interface.experiment("controller")[1])
    # Inputs at their defaults: the controller tracks the default zenith from the default
    # tilt below I_sat, so it stays in Mode I and commands nothing.
    i_av, beta, zenith = (
        interface.default("controller", n) for n in ("I_av", "beta", "sun_zenith")
    )
    assert beta == zenith and i_av < interface.default("controller", "I_sat")
    tracking = interface.choice("controller", "mode", "tracking")
    assert (result["mode"] == tracking).all() and (result["switches"] == 0).all()
    assert np.abs(result["u_cmd"]).max() == 0.0
