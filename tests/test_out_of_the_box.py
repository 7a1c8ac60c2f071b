"""Out of the box in every importer (FMI.md items 34, 35, 38, 39): each FMU runs
on its own defaults over its DefaultExperiment and reproduces the reference results it
ships, every modelDescription.xml and SSD validates against the standards' own schemas
in ../shared/schemas/, the SSDs carry OMSimulator's annotation (which changes nothing
for FMPy, libcosim and Ecos), and the weather systems run in fmpy.ssp as shipped."""

from __future__ import annotations

import io
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.ssp.simulation import simulate_ssp
from lxml import etree

from experiments.common import CONTROLLER_FMU, FMU_DIR, PLANT_FMU, THERMAL_FMU, WEATHER_FMU

ROOT = Path(__file__).resolve().parents[1]
SHARED_SCHEMAS = ROOT.parent / "shared" / "schemas"
FMI2_SCHEMA = SHARED_SCHEMAS / "fmi2" / "fmi2ModelDescription.xsd"
SSP1 = SHARED_SCHEMAS / "ssp1"
FMUS = {
    "BpvPlant": PLANT_FMU,
    "BpvController": CONTROLLER_FMU,
    "BpvWeather": WEATHER_FMU,
    "BpvThermal": THERMAL_FMU,
}
SSPS = [FMU_DIR / f"{n}.ssp" for n in ("BpvSystem", "BpvSystemWeather", "BpvSystemThermal")]
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
    "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd",
}
JUNE21 = 171 * 86400.0


def _file(path: Path) -> Path:
    assert path.is_file(), f"{path} is missing: run `cargo run --release -p build-fmu`"
    return path


def _schema(path: Path) -> etree.XMLSchema:
    if not path.is_file():
        pytest.skip(
            f"{path} is absent (the standards' schemas live in ../shared/schemas, "
            "outside this repository)"
        )
    return etree.XMLSchema(etree.parse(str(path)))


def _ssd(path: Path) -> etree._Element:
    with zipfile.ZipFile(_file(path)) as z:
        return etree.fromstring(z.read("SystemStructure.ssd"))


def _reference(fmu: Path, model: str) -> np.ndarray:
    with zipfile.ZipFile(fmu) as z:
        text = z.read(f"documentation/{model}_ref.csv").decode()
        # The documentation page points to it.
        assert f'href="{model}_ref.csv"' in z.read("documentation/index.html").decode()
    return np.genfromtxt(io.StringIO(text), delimiter=",", names=True, deletechars="")


# ---- item 34 / 38: defaults, DefaultExperiment, shipped reference results ----------------


@pytest.mark.parametrize("model", list(FMUS))
def test_runs_on_its_defaults_and_reproduces_its_reference(model):
    """`simulate_fmu(path)` and nothing else (what the Compliance Checker and `fmpy
    simulate` do): no parameter, no input; the run spans the DefaultExperiment and gives
    the shipped documentation/<Model>_ref.csv, which the packager wrote by driving the
    same C functions on FMPy's default grid."""
    fmu = _file(FMUS[model])
    md = read_model_description(str(fmu))
    ref = _reference(fmu, model)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert list(ref.dtype.names) == ["time", *outputs]
    result = simulate_fmu(str(fmu), output=outputs)
    de = md.defaultExperiment
    assert result["time"][0] == float(de.startTime)
    assert result["time"][-1] == float(de.stopTime)
    assert len(result) == len(ref)
    np.testing.assert_array_equal(result["time"], ref["time"])
    for name in outputs:
        got = result[name].astype(float)
        assert np.isfinite(got).all(), name
        # Bit for bit: the reference comes from the packager's own (host-linked) build
        # of the model, the FMU's binary is linked for old glibc (README "Platforms"),
        # and both must compute the same numbers.
        np.testing.assert_array_equal(got, ref[name], err_msg=name)
    # Not a run in which nothing happens: the sun moves over the default day or year.
    # (The controller alone sees constant default inputs and stays in Mode I.)
    moving = [n for n in outputs if np.ptp(result[n].astype(float)) > 0]
    assert moving if model != "BpvController" else moving == [], moving


def test_the_default_weather_year_is_the_shipped_tmy3_file():
    """The weather FMU's default run reads the Greensboro TMY3 file from its resources:
    the reference equals pvlib's reading of that file, interpolated linearly and
    periodically between the hourly midpoints (MODEL.md section 11)."""
    import pvlib

    data, _ = pvlib.iotools.read_tmy3(
        str(Path(pvlib.__file__).parent / "data" / "723170TYA.CSV"), map_variables=True
    )
    ref = _reference(_file(WEATHER_FMU), "BpvWeather")
    mid = (np.arange(len(data)) + 0.5) * 3600.0
    for ours, theirs in (("dni", "dni"), ("ghi", "ghi"), ("t_amb", "temp_air")):
        expected = np.interp(
            ref["time"], mid, data[theirs].to_numpy(float), period=len(data) * 3600.0
        )
        np.testing.assert_allclose(ref[ours], expected, rtol=1e-9, atol=1e-9, err_msg=ours)
    assert ref["dni"].max() > 500  # sunlit points among the 515, not a dark year


def test_the_weather_fmu_defaults_to_the_file_it_ships():
    md = read_model_description(str(_file(WEATHER_FMU)))
    file = next(v for v in md.modelVariables if v.name == "file")
    with zipfile.ZipFile(WEATHER_FMU) as z:
        assert f"resources/{file.start}" in z.namelist()
    assert file.start == "723170TYA.CSV"


# ---- item 39: the standards' schemas ------------------------------------------------------


@pytest.mark.parametrize("model", list(FMUS))
def test_model_description_valid_against_the_fmi_2_0_5_schema(model):
    schema = _schema(FMI2_SCHEMA)
    with zipfile.ZipFile(_file(FMUS[model])) as z:
        tree = etree.parse(io.BytesIO(z.read("modelDescription.xml")))
    assert schema.validate(tree), schema.error_log
    # The golden copy in the repository is the same document.
    crate = {
        "BpvPlant": "fmu-plant",
        "BpvController": "fmu-controller",
        "BpvWeather": "fmu-weather",
        "BpvThermal": "fmu-thermal",
    }[model]
    golden = ROOT / crate / "modelDescription.xml"
    assert golden.read_bytes() == zipfile.ZipFile(FMUS[model]).read("modelDescription.xml")


def test_the_fmi_schema_rejects_a_broken_description():
    """The validation can fail: a ScalarVariable without its type element is refused."""
    schema = _schema(FMI2_SCHEMA)
    with zipfile.ZipFile(_file(PLANT_FMU)) as z:
        tree = etree.parse(io.BytesIO(z.read("modelDescription.xml")))
    var = tree.find(".//ScalarVariable")
    for child in list(var):
        var.remove(child)
    assert not schema.validate(tree)


@pytest.mark.parametrize("path", SSPS, ids=lambda p: p.stem)
def test_ssd_valid_against_the_ssp_1_0_schemas(path):
    ssd = _ssd(path)
    schema = _schema(SSP1 / "SystemStructureDescription.xsd")
    assert schema.validate(ssd.getroottree()), schema.error_log
    pschema = _schema(SSP1 / "SystemStructureParameterValues.xsd")
    sets = ssd.findall(".//ssd:ParameterValues/ssv:ParameterSet", NS)
    assert sets
    for pset in sets:
        assert pschema.validate(etree.ElementTree(pset)), pschema.error_log


# ---- item 35: OMSimulator's annotation ----------------------------------------------------


@pytest.mark.parametrize("path", SSPS, ids=lambda p: p.stem)
def test_ssd_carries_omsimulators_annotation_with_the_osp_step(path):
    """OMSimulator reads the system type and step only from `org.openmodelica` on the
    root system: a fixed-step master at the step the OSP annotation gives libcosim."""
    ssd = _ssd(path)
    masters = ssd.findall(
        "ssd:System/ssd:Annotations/ssc:Annotation[@type='org.openmodelica']"
        "/oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster",
        NS,
    )
    assert len(masters) == 1
    assert masters[0].get("description") == "oms-ma"
    osp = ssd.find(
        "ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation"
        "[@type='com.opensimulationplatform']/osp:Algorithm/osp:FixedStepAlgorithm",
        NS,
    )
    assert float(masters[0].get("stepSize")) == float(osp.get("baseStepSize")) == 1.0


def _without_oms(path: Path, out: Path) -> Path:
    """A copy of the SSP whose SSD has no OMSimulator annotation: the SSD as it was."""
    ssd = _ssd(path)
    for a in ssd.findall("ssd:System/ssd:Annotations", NS):
        a.getparent().remove(a)
    with zipfile.ZipFile(path) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for name in src.namelist():
            data = src.read(name)
            if name == "SystemStructure.ssd":
                data = etree.tostring(ssd, xml_declaration=True, encoding="UTF-8")
            dst.writestr(name, data)
    assert b"org.openmodelica" not in zipfile.ZipFile(out).read("SystemStructure.ssd")
    return out


TOTALS = ("E_net", "E_bio", "E_standby", "E_drive", "beta")


def test_oms_annotation_changes_nothing_in_fmpy_libcosim_and_ecos(tmp_path):
    """The shipped BpvSystem.ssp and the same SSD without the annotation give the same
    numbers, bit for bit, in fmpy.ssp, libcosim and Ecos (each over its own window)."""
    shipped = _file(FMU_DIR / "BpvSystem.ssp")
    plain = _without_oms(shipped, tmp_path / "plain.ssp")
    results = {}

    def fmpy_run(p):
        r = simulate_ssp(str(p), start_time=43200.0, stop_time=43800.0, step_size=1.0)
        return tuple(float(r[f"plant.{k}"][-1]) for k in TOTALS)

    results["fmpy.ssp"] = [fmpy_run(p) for p in (shipped, plain)]

    try:
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimObserver import CosimObserver

        log_output_level(CosimLogLevel.ERROR)

        def cosim_run(p):
            ex = CosimExecution.from_ssp_file(str(p))
            obs = CosimObserver.create_last_value()
            ex.add_observer(obs)
            index = {i.name.decode(): i.index for i in ex.slave_infos()}
            vrs = {v.name.decode(): v.reference for v in ex.slave_variables(index["plant"])}
            assert ex.simulate_until(int(round(32400.0 * 1e9)))
            return tuple(obs.last_real_values(index["plant"], [vrs[k] for k in TOTALS]))

        results["libcosim"] = [cosim_run(p) for p in (shipped, plain)]
    except (ImportError, OSError) as e:
        print(f"libcosim not compared: {e}")

    try:
        from ecospy import EcosLib, EcosSimulation

        EcosLib.set_log_level("err")

        def ecos_run(p):
            with EcosSimulation(ssp_path=str(p), step_size=1.0) as sim:
                assert sim.init(parameter_set="linkage_limits")
                sim.step(32400)  # Ecos runs from 0 only: to 09:00
                return tuple(sim.get_real(f"plant::{k}") for k in TOTALS)

        results["Ecos"] = [ecos_run(p) for p in (shipped, plain)]
    except (ImportError, OSError) as e:
        print(f"Ecos not compared: {e}")

    assert "fmpy.ssp" in results
    for master, (a, b) in results.items():
        assert a == b, master
        assert all(np.isfinite(a)), master
    # Each master ran into the day (the plant collects energy), so equality is not 0 = 0.
    assert results["fmpy.ssp"][0][1] > 0
    for master in ("libcosim", "Ecos"):
        if master in results:
            assert results[master][0][1] > 0, master


# ---- item 34 / 35: the weather systems in fmpy.ssp, no String workaround ------------------


@pytest.mark.parametrize("path", SSPS[1:], ids=lambda p: p.stem)
def test_weather_systems_run_in_plain_fmpy_ssp(path):
    """fmpy.ssp as it is: it applies no ssv:String binding (nor, without a parameter_set
    argument, any binding), so the weather FMU starts on its default file, which is the
    one the SSD binds; the system runs and the file's sunlight reaches the plant."""
    ssd = _ssd(path)
    bound = ssd.find(
        ".//ssd:Component[@name='weather']//ssv:Parameter[@name='file']/ssv:String", NS
    ).get("value")
    md = read_model_description(str(WEATHER_FMU))
    assert bound == next(v.start for v in md.modelVariables if v.name == "file")
    start = JUNE21 + 12 * 3600.0
    r = simulate_ssp(str(path), start_time=start, stop_time=start + 600.0, step_size=1.0)
    assert len(r) == 600
    for name in r.dtype.names:
        assert np.all(np.isfinite(r[name].astype(float))), name
    assert r["weather.dni"].min() > 0
    assert r["plant.E_net"][-1] > 0


# ---- item 36: InitialUnknowns dependencies, no algebraic loop at initialisation ----------


def _init_graph(path: Path, honour_dependencies: bool = True) -> dict[tuple, set[tuple]]:
    """The Initialization Mode dependency graph of an SSP: (element, output) -> (element,
    input) for each connection, and (element, input) -> (element, initial unknown) where
    the unknown depends on that input (on every input where `dependencies` is absent, as
    FMI 2.0 says an importer must assume)."""
    ssd = _ssd(path)
    graph: dict[tuple, set[tuple]] = {}
    with zipfile.ZipFile(path) as z:
        for c in ssd.iterfind("ssd:System/ssd:Elements/ssd:Component", NS):
            name = c.get("name")
            with zipfile.ZipFile(io.BytesIO(z.read(c.get("source")))) as fmu:
                md = etree.fromstring(fmu.read("modelDescription.xml"))
            variables = md.findall("ModelVariables/ScalarVariable")
            inputs = {i + 1 for i, v in enumerate(variables) if v.get("causality") == "input"}
            for u in md.iterfind("ModelStructure/InitialUnknowns/Unknown"):
                deps = u.get("dependencies")
                on = (
                    inputs
                    if deps is None or not honour_dependencies
                    else {int(i) for i in deps.split()} & inputs
                )
                for i in on:
                    graph.setdefault((name, variables[i - 1].get("name")), set()).add(
                        (name, variables[int(u.get("index")) - 1].get("name"))
                    )
    for c in ssd.iterfind(".//ssd:Connection", NS):
        graph.setdefault((c.get("startElement"), c.get("startConnector")), set()).add(
            (c.get("endElement"), c.get("endConnector"))
        )
    return graph


def _cycle(graph: dict[tuple, set[tuple]]) -> list[tuple] | None:
    state: dict[tuple, int] = {}
    path: list[tuple] = []

    def visit(n):
        state[n] = 1
        path.append(n)
        for m in graph.get(n, ()):
            if state.get(m) == 1:
                return path[path.index(m) :] + [m]
            if m not in state and (found := visit(m)):
                return found
        state[n] = 2
        path.pop()
        return None

    for n in list(graph):
        if n not in state and (found := visit(n)):
            return found
    return None


@pytest.mark.parametrize("path", SSPS, ids=lambda p: p.stem)
def test_no_algebraic_loop_at_initialisation(path):
    """With the plant's InitialUnknowns dependencies an importer sees no loop between
    plant and controller (nor through the thermal FMU) in Initialization Mode; without
    them (every initial unknown on every input) it must assume one, as OMSimulator did
    (`Alg. loop (size 4/10)`)."""
    assert _cycle(_init_graph(path)) is None, _cycle(_init_graph(path))
    assumed = _init_graph(path, honour_dependencies=False)
    assert _cycle(assumed) is not None
    # The loop OMSimulator reported is there among plant and controller alone.
    pair = {
        n: {m for m in to if m[0] in ("plant", "controller")}
        for n, to in assumed.items()
        if n[0] in ("plant", "controller")
    }
    loop = _cycle(pair)
    assert loop is not None and {e for e, _ in loop} == {"plant", "controller"}, loop
