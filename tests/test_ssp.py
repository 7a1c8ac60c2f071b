"""The SSP 1.0 system description of the coupled pair (FMI.md items 27 and 33): schema,
connections, step sizes for FMPy and for libcosim (OSP annotation), the controller's
ParameterBindings, and FMPy's own SSP master."""

from __future__ import annotations

import zipfile
from pathlib import Path

import fmpy.ssp
import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd
from lxml import etree

from experiments.engine.master import Options, run

ROOT = Path(__file__).resolve().parents[1]
SSP = ROOT / "target" / "fmu" / "BpvSystem.ssp"
# The SSP 1.0 schemas that FMPy ships (and validates with).
SCHEMAS = Path(fmpy.ssp.__file__).parent / "schema"
SCHEMA = SCHEMAS / "SystemStructureDescription.xsd"
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}


@pytest.fixture(scope="module")
def ssd_tree():
    assert SSP.is_file(), f"{SSP} is missing: run `cargo run --release -p build-fmu`"
    with zipfile.ZipFile(SSP) as z:
        assert {
            "SystemStructure.ssd",
            "resources/BpvPlant.fmu",
            "resources/BpvController.fmu",
        } <= set(z.namelist())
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
        "/osp:Algorithm/*",
        NS,
    )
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
    bindings = {
        c.get("name"): c.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS)
        for c in ssd_tree.iterfind(".//ssd:Component", NS)
    }
    assert len(bindings["plant"]) == 0 and len(bindings["controller"]) == 1
    pset = bindings["controller"][0].find("ssd:ParameterValues/ssv:ParameterSet", NS)
    assert pset.get("name") == "linkage_limits"  # the name Ecos's init() is given
    values = {
        p.get("name"): (
            float(p.find("ssv:Real", NS).get("value")),
            p.find("ssv:Real", NS).get("unit"),
        )
        for p in pset.iterfind("ssv:Parameters/ssv:Parameter", NS)
    }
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
    connections = {
        (c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for c in ssd_tree.iterfind(".//ssd:Connection", NS)
    }
    assert connections == {
        ("plant", "I_av", "controller", "I_av"),
        ("plant", "beta", "controller", "beta"),
        ("plant", "sun_zenith", "controller", "sun_zenith"),
        ("controller", "u_cmd", "plant", "u_cmd"),
    }
    steps = {
        c.get("name"): float(c.get("stepSize"))
        for c in ssd_tree.iterfind(".//{urn:bpv-fmu:step-sizes}Component")
    }
    assert steps == {"plant": 0.1, "controller": 1.0}
    sources = {c.get("name"): c.get("source") for c in ssd_tree.iterfind(".//ssd:Component", NS)}
    assert sources == {
        "plant": "resources/BpvPlant.fmu",
        "controller": "resources/BpvController.fmu",
    }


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


# --------------------------------------------------------------------------- systems with weather

WEATHER_SSP = ROOT / "target" / "fmu" / "BpvSystemWeather.ssp"
THERMAL_SSP = ROOT / "target" / "fmu" / "BpvSystemThermal.ssp"
#: 21 June 00:00 local standard time in the weather FMU's year (t = 0: 1 January 00:00).
JUNE21 = 171 * 86400.0
WEEK = 7 * 86400.0


def _ssd(path: Path):
    assert path.is_file(), f"{path} is missing: run `cargo run --release -p build-fmu`"
    with zipfile.ZipFile(path) as z:
        return etree.fromstring(z.read("SystemStructure.ssd")), set(z.namelist())


def bound_parameters(ssd) -> dict[str, object]:
    """The SSD's ParameterBindings as ``{"element.variable": value}``."""
    kinds = {"Real": float, "Integer": int, "String": str, "Boolean": lambda s: s == "true"}
    out = {}
    for c in ssd.iterfind(".//ssd:Component", NS):
        for p in c.iterfind("ssd:ParameterBindings//ssv:Parameter", NS):
            v = p[0]
            out[f"{c.get('name')}.{p.get('name')}"] = kinds[etree.QName(v).localname](
                v.get("value")
            )
    return out


class _ParameterSet:
    """What fmpy.ssp.simulation.set_parameters reads: ``.parameters`` with name, value."""

    def __init__(self, values: dict):
        self.parameters = [type("P", (), {"name": k, "value": v})() for k, v in values.items()]


@pytest.fixture
def fmpy_ssp_with_bindings():
    """simulate_ssp with the SSD's ParameterBindings applied.  fmpy.ssp does not read
    an SSD's bindings (only a ``parameter_set`` argument), so they are passed as that
    argument; everything else is fmpy.ssp's own master (Jacobi, connectors start at 0).
    It cannot set a String either, and need not: the one String binding, the weather
    file, is the weather FMU's default (test_out_of_the_box.py checks), so it is left
    out rather than patched into fmpy.ssp."""
    import fmpy.ssp.simulation as sim

    def simulate(path: Path, extra: dict | None = None, **kw):
        ssd, _ = _ssd(path)
        values = {
            k: v
            for k, v in {**bound_parameters(ssd), **(extra or {})}.items()
            if not isinstance(v, str)
        }
        return sim.simulate_ssp(str(path), parameter_set=_ParameterSet(values), **kw)

    return simulate


@pytest.fixture(scope="module")
def weather_files(plant_fmu, controller_fmu, tmp_path_factory):
    from experiments.common import THERMAL_FMU, WEATHER_FMU
    from experiments.engine.master import FmuFiles

    f = FmuFiles(
        plant_fmu,
        controller_fmu,
        root=tmp_path_factory.mktemp("ssp_sys"),
        weather=WEATHER_FMU,
        thermal=THERMAL_FMU,
    )
    yield f
    f.cleanup()


@pytest.mark.parametrize("path", [WEATHER_SSP, THERMAL_SSP], ids=["weather", "thermal"])
def test_weather_systems_valid_and_complete(path):
    ssd, names = _ssd(path)
    assert {
        "SystemStructure.ssd",
        "resources/BpvWeather.fmu",
        "resources/BpvPlant.fmu",
        "resources/BpvController.fmu",
    } <= names
    assert ("resources/BpvThermal.fmu" in names) == (path == THERMAL_SSP)
    schema = etree.XMLSchema(etree.parse(str(SCHEMA)))
    assert schema.validate(ssd), schema.error_log
    read_ssd(str(path), validate=True)
    pschema = etree.XMLSchema(etree.parse(str(SCHEMAS / "SystemStructureParameterValues.xsd")))
    for pset in ssd.findall(".//ssd:ParameterBinding/ssd:ParameterValues/ssv:ParameterSet", NS):
        assert pschema.validate(etree.ElementTree(pset)), pschema.error_log
    experiment = ssd.find("ssd:DefaultExperiment", NS)
    assert (float(experiment.get("startTime")), float(experiment.get("stopTime"))) == (
        0.0,
        31536000.0,
    )
    algorithms = experiment.findall(
        "ssd:Annotations/ssc:Annotation[@type='com.opensimulationplatform']/osp:Algorithm/*", NS
    )
    assert [(a.tag, float(a.get("baseStepSize"))) for a in algorithms] == [
        (f"{{{NS['osp']}}}FixedStepAlgorithm", 1.0)
    ]
    steps = {
        c.get("name"): float(c.get("stepSize"))
        for c in ssd.iterfind(".//{urn:bpv-fmu:step-sizes}Component")
    }
    expected = {"weather": 60.0, "plant": 0.1, "controller": 1.0}
    if path == THERMAL_SSP:
        expected["thermal"] = 1.0
    assert steps == expected
    connections = {
        (c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for c in ssd.iterfind(".//ssd:Connection", NS)
    }
    want = {
        ("plant", "I_av", "controller", "I_av"),
        ("plant", "beta", "controller", "beta"),
        ("plant", "sun_zenith", "controller", "sun_zenith"),
        ("controller", "u_cmd", "plant", "u_cmd"),
        ("plant", "I_dif_av", "controller", "I_dif"),
        ("weather", "dni", "plant", "dni_in"),
        ("weather", "dhi", "plant", "dhi_in"),
    }
    if path == THERMAL_SSP:
        want |= {
            ("plant", "I_eff", "thermal", "I_eff"),
            ("weather", "t_amb", "thermal", "t_amb"),
            ("weather", "wind_speed", "thermal", "wind_speed"),
            ("thermal", "f_T", "plant", "bio_scale"),
        }
    assert connections == want


@pytest.mark.parametrize("path", [WEATHER_SSP, THERMAL_SSP], ids=["weather", "thermal"])
def test_bindings_are_what_the_weather_fmu_reports(path, weather_files):
    """The plant's site is the header of the weather file bound to `file`, which ships
    in the weather FMU's resources: read back through the FMU itself."""
    from experiments.engine.master import weather_site

    ssd, _ = _ssd(path)
    bound = bound_parameters(ssd)
    file = bound["weather.file"]
    with zipfile.ZipFile(path) as z, zipfile.ZipFile(z.open("resources/BpvWeather.fmu")) as w:
        assert f"resources/{file}" in w.namelist()
    weather = weather_files.weather.instantiate("bindings")
    try:
        weather.setupExperiment(startTime=0.0)
        weather.setString([weather_files.weather.vr("file")], [file])  # relative: resources/
        weather.enterInitializationMode()
        weather.exitInitializationMode()
        site = weather_site(weather_files, weather, "dual")
    finally:
        weather.terminate()
        weather.freeInstance()
    plant = {k.removeprefix("plant."): v for k, v in bound.items() if k.startswith("plant.")}
    assert plant == site
    assert plant["site.day_of_year"] == 1 and plant["sky.source"] == 2
    assert bound["controller.beta_max"] == pytest.approx(55.636, abs=1e-3)


@pytest.mark.parametrize("path", [WEATHER_SSP, THERMAL_SSP], ids=["weather", "thermal"])
def test_weather_systems_run_in_fmpy_ssp(path, fmpy_ssp_with_bindings):
    """The dual-mode system at the SSD's 1 s step through a summer noon hour: the
    weather file's light reaches the plant, and the controller defocuses."""
    start = JUNE21 + 12 * 3600.0
    r = fmpy_ssp_with_bindings(path, start_time=start, stop_time=start + 3600.0, step_size=1.0)
    assert len(r) == 3600
    for name in r.dtype.names:
        assert np.all(np.isfinite(r[name].astype(float))), name
    assert np.array_equal(r["plant.dni"][1:], r["weather.dni"][:-1])
    assert r["weather.dni"].min() > 0 and r["plant.I_dif_av"].max() > 0
    assert r["plant.E_net"][-1] > 0
    if path == THERMAL_SSP:
        assert 0 < r["thermal.f_T"].min() < 1 and r["thermal.T"].max() > r["weather.t_amb"].max()


def _master_week(files, config, path, opt_start, opt_stop, step, thermal=None):
    from experiments.engine.master import Options, run

    overrides = {"weather": {"file": "723170TYA.CSV"}, "thermal": thermal or {}}
    if path == WEATHER_SSP:
        files = type(files)(files.plant.path, files.controller.path, weather=files.weather.path)
    else:
        files = type(files)(
            files.plant.path,
            files.controller.path,
            weather=files.weather.path,
            thermal=files.thermal.path,
        )
    try:
        return run(
            files,
            config,
            overrides,
            Options(start=opt_start, stop=opt_stop, comm_step=step, record=False),
        )
    finally:
        files.cleanup()


@pytest.mark.parametrize("path", [WEATHER_SSP, THERMAL_SSP], ids=["weather", "thermal"])
def test_a_week_in_fmpy_ssp_agrees_with_the_master(path, weather_files, fmpy_ssp_with_bindings):
    """A summer week at the weather file's site, Baseline A (fixed mount, tilt
    |latitude| facing the equator, as the master sets it) at a 60 s step: fmpy.ssp's
    Jacobi stepping and the master's Gauss-Seidel order agree within 0.5 % in E_net.
    (The fixed mount ignores u_cmd, the one signal the Jacobi master delays; its other
    differences are the connectors' zero start (at midnight, in the dark) and, with the
    thermal FMU, the culture's start at the input's default 25 °C instead of t_amb.)"""
    from experiments.engine.master import baseline_a_mount

    ssd, _ = _ssd(path)
    lat = bound_parameters(ssd)["plant.site.latitude"]
    mount = {"plant.mount.type": 2, **{f"plant.{k}": v for k, v in baseline_a_mount(lat).items()}}
    r = fmpy_ssp_with_bindings(
        path, mount, start_time=JUNE21, stop_time=JUNE21 + WEEK, step_size=60.0
    )
    assert len(r) == WEEK / 60
    gs = _master_week(weather_files, "A", path, JUNE21, JUNE21 + WEEK, 60.0)
    assert r["plant.E_net"][-1] == pytest.approx(gs.E_net, rel=5e-3)
    assert gs.E_net > 5e6  # a week of summer sun at 36° N, not a dark one
    if path == THERMAL_SSP:
        assert r["thermal.T_peak"][-1] == pytest.approx(gs.T_peak, abs=0.5)


def test_dual_mode_in_fmpy_ssp_agrees_with_the_master(weather_files, fmpy_ssp_with_bindings):
    """The dual-mode system with the thermal FMU over a summer day (06:00-20:00) at
    the controller's 1 s step: Jacobi (u_cmd one step late, zero first sample) against
    Gauss-Seidel, within 0.5 % in E_net.  The culture starts at T_start in both: fmpy.ssp
    sets no input before initialisation, so start_at_ambient would see the default
    t_amb there and the weather's in the master."""
    start, stop = JUNE21 + 6 * 3600.0, JUNE21 + 20 * 3600.0
    t0 = {"start_at_ambient": False, "T_start": 22.0}
    r = fmpy_ssp_with_bindings(
        THERMAL_SSP,
        {f"thermal.{k}": v for k, v in t0.items()},
        start_time=start,
        stop_time=stop,
        step_size=1.0,
    )
    gs = _master_week(weather_files, "dual", THERMAL_SSP, start, stop, 1.0, t0)
    assert r["plant.E_net"][-1] == pytest.approx(gs.E_net, rel=5e-3)
    assert r["controller.switches"][-1] == gs.switches
