"""The SSP 1.0 system description of the coupled pair (FMI.md item 27, issue 5)."""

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
SCHEMA = Path(fmpy.ssp.__file__).parent / "schema" / "SystemStructureDescription.xsd"
NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}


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
