"""The SSP 1.0 system description of the coupled pair (FMI.md items 27 and 33): schema,
connections, step sizes for FMPy and for libcosim (OSP annotation), the controller's
ParameterBindings, and FMPy's own SSP master."""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

import fmpy.ssp
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

from experiments.master import Options, run

ROOT = Path(__file__).resolve().parents[1]
SSP = ROOT / "target" / "fmu" / "BpvSystem.ssp"
# The SSP 1.0 schemas that FMPy ships (and validates with).
SCHEMAS = Path(fmpy.ssp.__file__).parent / "schema"
SCHEMA = SCHEMAS / "SystemStructureDescription.xsd"
NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
      "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations"}


@pytest.fixture(scope="module")
def ssd_tree():
    assert SSP.is_file(), f"{SSP} is missing: run `cargo run --release -p build-fmu`"
    with zipfile.ZipFile(SSP) as z:
        assert {"SystemStructure.ssd", "resources/BpvPlant.fmu",
                "resources/BpvController.fmu"} <= set(z.namelist())
        return etree.fromstring(z.read("SystemStructure.ssd"))


def test_valid_against_the_ssp_schema(ssd_tree):
    schema = etree.XMLSchema(etree.parse(str(SCHEMA)))
    assert schema.validate(ssd_tree), schema.error_log
    read_ssd(str(SSP), validate=True)  # FMPy's own reader and validation


def test_inline_parameter_set_valid_against_the_ssv_schema(ssd_tree):
    # The SSD schema takes ParameterValues' content laxly (XML Schema 1.0 cannot name
    # ssv:ParameterSet there), so the set is validated against its own schema.
    schema = etree.XMLSchema(etree.parse(str(SCHEMAS / "SystemStructureParameterValues.xsd")))
    sets = ssd_tree.findall(".//ssd:ParameterBinding/ssd:ParameterValues/ssv:ParameterSet", NS)
    assert len(sets) == 1
    assert schema.validate(etree.ElementTree(sets[0])), schema.error_log


def test_osp_step_size_for_libcosim(ssd_tree):
    """libcosim's SSP loader reads the step only from this annotation (type and
    element names as it parses them); without it, it crashes."""
    algorithms = ssd_tree.findall(
        "ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation[@type='com.opensimulationplatform']"
        "/osp:Algorithm/*", NS)
    assert [a.tag for a in algorithms] == [f"{{{NS['osp']}}}FixedStepAlgorithm"]
    assert float(algorithms[0].get("baseStepSize")) == 1.0
    # libcosim's parser iterates the children of osp:Algorithm and would take an
    # attribute there (e.g. a namespace declaration) for an unknown algorithm.
    assert not algorithms[0].getparent().attrib
    experiment = ssd_tree.find("ssd:DefaultExperiment", NS)
    assert (float(experiment.get("startTime")), float(experiment.get("stopTime"))) == (28800, 64800)


def test_controller_limits_bound_to_the_plants_linkage(ssd_tree, fmu_files):
    """README: copy the plant's calculated linkage.beta_min/beta_max into the controller.
    The SSD's binding holds exactly what the plant FMU computes at its defaults."""
    bindings = {c.get("name"): c.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS)
                for c in ssd_tree.iterfind(".//ssd:Component", NS)}
    assert len(bindings["plant"]) == 0 and len(bindings["controller"]) == 1
    pset = bindings["controller"][0].find("ssd:ParameterValues/ssv:ParameterSet", NS)
    assert pset.get("name") == "linkage_limits"      # the name Ecos's init() is given
    values = {p.get("name"): (float(p.find("ssv:Real", NS).get("value")),
                              p.find("ssv:Real", NS).get("unit"))
              for p in pset.iterfind("ssv:Parameters/ssv:Parameter", NS)}
    plant = fmu_files.plant
    fmu = plant.instantiate("limits")
    try:
        fmu.setupExperiment(startTime=28800.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        lo, hi = fmu.getReal([plant.vr("linkage.beta_min"), plant.vr("linkage.beta_max")])
    finally:
        fmu.terminate()
        fmu.freeInstance()
    assert values == {"beta_min": (lo, "deg"), "beta_max": (hi, "deg")}
    assert hi == pytest.approx(55.636, abs=1e-3)
    # The names exist in the controller, as parameters that may be set.
    controller = fmu_files.controller.vars
    for name in values:
        assert controller[name].causality == "parameter" and controller[name].unit == "deg"


def test_the_four_connections_and_step_hints(ssd_tree):
    connections = {(c.get("startElement"), c.get("startConnector"), c.get("endElement"),
                    c.get("endConnector")) for c in ssd_tree.iterfind(".//ssd:Connection", NS)}
    assert connections == {("plant", "I_av", "controller", "I_av"),
                           ("plant", "beta", "controller", "beta"),
                           ("plant", "sun_zenith", "controller", "sun_zenith"),
                           ("controller", "u_cmd", "plant", "u_cmd")}
    steps = {c.get("name"): float(c.get("stepSize"))
             for c in ssd_tree.iterfind(".//{urn:bpv-fmu:step-sizes}Component")}
    assert steps == {"plant": 0.1, "controller": 1.0}
    sources = {c.get("name"): c.get("source") for c in ssd_tree.iterfind(".//ssd:Component", NS)}
    assert sources == {"plant": "resources/BpvPlant.fmu",
                       "controller": "resources/BpvController.fmu"}


def test_fmpy_ssp_starts_at_0_unless_told():
    """fmpy.ssp ignores the SSD's DefaultExperiment: without start_time it simulates
    from midnight (the sun below the horizon), hence the README's explicit window."""
    r = simulate_ssp(str(SSP), stop_time=2.0, step_size=1.0)
    assert r["time"][0] == 0.0
    assert r["plant.sun_altitude"][-1] < 0


def test_fmpy_ssp_design_day_with_the_documented_call(fmu_files):
    """The README's call gives the design day: within 0.05 % of the Gauss-Seidel
    master in E_net (fmpy.ssp is a Jacobi master), exactly 2 switches."""
    r = simulate_ssp(str(SSP), start_time=28800, stop_time=64800, step_size=1.0)
    assert r["time"][0] == 28800.0 and len(r) == 36000
    gs = run(fmu_files, "dual", None, Options(record=False))
    # The row at t holds the outputs after the step from t: the last is the day's end.
    assert r["plant.E_net"][-1] == pytest.approx(gs.E_net, rel=5e-4)
    assert r["controller.switches"][-1] == 2


def test_simulated_by_fmpy_ssp_close_to_the_gauss_seidel_master(fmu_files):
    """fmpy.ssp steps the components Jacobi-style, with connectors starting at 0: the
    controller sees the plant one step late and a zero first sample, so agreement is
    close but not exact (0.64 % in E_net over this 10-minute noon window)."""
    start, stop = 43200.0, 43800.0
    r = simulate_ssp(str(SSP), start_time=start, stop_time=stop, step_size=1.0)
    assert len(r) == 600
    for name in r.dtype.names:
        assert np.all(np.isfinite(r[name].astype(float))), name
    assert np.all(np.abs(r["controller.u_cmd"]) <= 1.4 + 1e-12)
    gs = run(fmu_files, "dual", None, Options(start=start, stop=stop, record=True))
    assert r["plant.E_net"][-1] == pytest.approx(gs.E_net, rel=0.02)
    # Unconnected inputs keep their start values (bio_scale = 1): the energy is that
    # of a working array, not of one with bio_scale forced to 0.
    assert r["plant.E_bio"][-1] == pytest.approx(gs.E_bio, rel=0.02)
