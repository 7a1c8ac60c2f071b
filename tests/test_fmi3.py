"""The FMI 3.0 twins (target/fmu/fmi3/): each description validates against the FMI 3.0
schema and FMPy's checks, declares the FMI 2.0 twin's variables, and the coupled design
day (A, B, dual) and a weather-driven day with the thermal FMU give through FMPy's
FMI 3.0 slave, in the project's own Gauss–Seidel master, the FMI 2.0 FMUs' results bit
for bit; FMU states, serialization and reset behave as in FMI 2.0."""

from __future__ import annotations

import io
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu
from lxml import etree

from experiments.common import CONTROLLER_FMU, FMU_DIR, PLANT_FMU, THERMAL_FMU, WEATHER_FMU
from experiments.engine.fmi3 import FMI3_DIR, fmi3_files
from experiments.engine.master import FmuFiles, Options, run

ROOT = Path(__file__).resolve().parents[1]
FMI3_SCHEMA = ROOT.parent / "shared" / "schemas" / "fmi3" / "fmi3ModelDescription.xsd"
FMUS = {
    "BpvPlant": PLANT_FMU,
    "BpvController": CONTROLLER_FMU,
    "BpvWeather": WEATHER_FMU,
    "BpvThermal": THERMAL_FMU,
}
JUNE21 = 171 * 86400.0  # 21 June 00:00 in a weather file's time (t = 0 is 1 January)
TIME_VR = 0


def _fmu3(model: str) -> Path:
    path = FMI3_DIR / f"{model}.fmu"
    assert path.is_file(), f"{path} is missing: run `cargo run --release -p build-fmu`"
    return path


@pytest.mark.parametrize("model", sorted(FMUS))
def test_description_valid_against_the_fmi_3_0_schema(model):
    if not FMI3_SCHEMA.is_file():
        pytest.skip(
            f"{FMI3_SCHEMA} is absent (the standards' schemas live in ../shared/schemas, "
            "outside this repository)"
        )
    schema = etree.XMLSchema(etree.parse(str(FMI3_SCHEMA)))
    with zipfile.ZipFile(_fmu3(model)) as z:
        tree = etree.ElementTree(etree.fromstring(z.read("modelDescription.xml")))
    assert schema.validate(tree), schema.error_log
    # The schema is not a formality: it refuses an FMI 2.0 element here.
    tree.getroot().find("ModelVariables").append(etree.Element("ScalarVariable"))
    assert not schema.validate(tree)


@pytest.mark.parametrize("model", sorted(FMUS))
def test_fmpy_validate_fmu_finds_no_problem(model):
    assert validate_fmu(str(_fmu3(model))) == []


@pytest.mark.parametrize("model", sorted(FMUS))
def test_simulate_fmu_on_the_defaults_gives_the_shipped_reference(model):
    """`simulate_fmu(path)` alone on the FMI 3.0 archive: the run spans the
    DefaultExperiment and gives the archive's documentation/<Model>_ref.csv (the
    FMI 2.0 twin's reference, which the packager copies) bit for bit."""
    path = _fmu3(model)
    md = read_model_description(str(path))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    with zipfile.ZipFile(path) as z:
        text = z.read(f"documentation/{model}_ref.csv").decode()
    ref = np.genfromtxt(io.StringIO(text), delimiter=",", names=True, deletechars="")
    assert list(ref.dtype.names) == ["time", *outputs]
    result = simulate_fmu(str(path), output=outputs)
    assert result["time"][-1] == float(md.defaultExperiment.stopTime)
    np.testing.assert_array_equal(result["time"], ref["time"])
    for name in outputs:
        np.testing.assert_array_equal(result[name].astype(float), ref[name], err_msg=name)


@pytest.mark.parametrize("model", sorted(FMUS))
def test_the_variables_are_the_fmi_2_twins_plus_time(model):
    md2 = read_model_description(str(FMUS[model]))
    md3 = read_model_description(str(_fmu3(model)))
    assert (md2.fmiVersion, md3.fmiVersion) == ("2.0", "3.0")
    types = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String"}
    v2 = {v.valueReference: v for v in md2.modelVariables}
    v3 = {v.valueReference: v for v in md3.modelVariables}
    time = v3.pop(TIME_VR)
    assert (time.name, time.causality, time.type, time.unit) == (
        "time",
        "independent",
        "Float64",
        "s",
    )
    assert TIME_VR not in v2 and sorted(v2) == sorted(v3)
    for vr, a in v2.items():
        b = v3[vr]
        assert types[a.type] == b.type, a.name
        for attr in (
            "name",
            "description",
            "causality",
            "variability",
            "initial",
            "unit",
            "displayUnit",
            "min",
            "max",
            "start",
        ):
            assert getattr(a, attr) == getattr(b, attr), (a.name, attr)

    def outputs(md):
        return [
            (u.variable.valueReference, [d.valueReference for d in u.dependencies])
            for u in md.outputs
        ]

    def initial(md):
        return [
            (u.variable.valueReference, sorted(d.valueReference for d in u.dependencies))
            for u in md.initialUnknowns
        ]

    assert outputs(md2) == outputs(md3)
    assert initial(md2) == initial(md3)
    cs2, cs3 = md2.coSimulation, md3.coSimulation
    assert cs2.modelIdentifier == cs3.modelIdentifier == model
    # FMPy reads canGetAndSetFMUState into its FMI 2.0 spelling.
    assert cs3.canHandleVariableCommunicationStepSize and cs3.canGetAndSetFMUstate
    assert cs3.canSerializeFMUstate
    assert not cs3.providesIntermediateUpdate and not cs3.hasEventMode
    assert md3.instantiationToken and md3.instantiationToken != md2.guid


@pytest.mark.parametrize("model", sorted(FMUS))
def test_archive_has_the_fmi_3_platforms_and_says_its_standard(model):
    with zipfile.ZipFile(_fmu3(model)) as z:
        names = set(z.namelist())
        page = z.read("documentation/index.html").decode()
    assert f"binaries/x86_64-linux/{model}.so" in names
    skipped = FMU_DIR / "win64-skipped.txt"
    if not skipped.is_file():
        assert f"binaries/x86_64-windows/{model}.dll" in names
    assert not any(n.startswith(("binaries/linux64/", "binaries/win64/")) for n in names)
    assert f"documentation/{model}_ref.csv" in names
    assert "<p>FMI 3.0 co-simulation (this archive" in page
    with zipfile.ZipFile(FMUS[model]) as z:
        assert (
            "<p>FMI 2.0 co-simulation, model identifier"
            in z.read("documentation/index.html").decode()
        )


@pytest.mark.parametrize("model", sorted(FMUS))
def test_x86_64_linux_exports_the_fmi3_functions_and_needs_no_glibc_newer_than_2_17(
    model, tmp_path
):
    """As test_linux_binaries.py checks linux64: the same glibc 2.17 link, and the FMI 3.0
    symbols instead of FMI 2.0's."""
    from test_linux_binaries import GLIBC_SKIP, glibc_versions, too_new

    with zipfile.ZipFile(_fmu3(model)) as z:
        so = Path(z.extract(f"binaries/x86_64-linux/{model}.so", tmp_path))
    dump = subprocess.run(
        ["objdump", "-T", str(so)], check=True, capture_output=True, text=True
    ).stdout
    why = GLIBC_SKIP.read_text().strip() if GLIBC_SKIP.is_file() else None
    assert glibc_versions(dump), f"{model}: no GLIBC versions read"
    assert too_new(dump) == {}, f"{model}: {too_new(dump)}" + (
        f" (build-fmu: {why})" if why else ""
    )
    exported = {
        line.split()[-1]
        for line in dump.splitlines()
        if " .text" in line and line.split()[-1].startswith(("fmi2", "fmi3"))
    }
    assert len(exported) == 75 and all(n.startswith("fmi3") for n in exported), sorted(exported)


def _assert_same(r2, r3):
    assert r3.E_net == r2.E_net and r3.E_bio == r2.E_bio and r3.E_drive == r2.E_drive
    assert r3.switches == r2.switches
    assert sorted(r3.traj) == sorted(r2.traj)
    for k, v in r2.traj.items():
        assert np.array_equal(r3.traj[k], v), k


@pytest.fixture(scope="module")
def files3(fmu_files, tmp_path_factory):
    for model in ("BpvPlant", "BpvController"):
        _fmu3(model)
    files = fmi3_files(fmu_files, root=tmp_path_factory.mktemp("fmus3"))
    yield files
    files.plant.cleanup()
    files.controller.cleanup()


@pytest.mark.parametrize("config", ["A", "B", "dual"])
def test_design_day_through_fmi_3_is_bit_identical(fmu_day, files3, config):
    r2 = fmu_day[config]
    r3 = run(files3, config, None, Options(record=True))
    _assert_same(r2, r3)
    if config == "dual":
        assert r3.switches > 0  # the comparison covers mode switches


@pytest.fixture(scope="module")
def weather_files(plant_fmu, controller_fmu, tmp_path_factory):
    root = tmp_path_factory.mktemp("fmus_w3")
    files = FmuFiles(
        plant_fmu, controller_fmu, weather=WEATHER_FMU, thermal=THERMAL_FMU, root=root / "fmi2"
    )
    for model in FMUS:
        _fmu3(model)
    yield files, fmi3_files(files, root=root / "fmi3")
    files.cleanup()


@pytest.mark.parametrize("config", ["B", "dual"])
def test_weather_and_thermal_day_through_fmi_3_is_bit_identical(weather_files, config):
    """21 June at Greensboro from the shipped TMY3 file: weather -> plant and thermal,
    f_T -> bio_scale, plant <-> controller, every FMU of both standards."""
    files, files3 = weather_files
    opt = Options(start=JUNE21 + 28800.0, stop=JUNE21 + 64800.0)
    r2, r3 = run(files, config, None, opt), run(files3, config, None, opt)
    _assert_same(r2, r3)
    assert (r3.T_peak, r3.E_cool, r3.f_T_mean) == (r2.T_peak, r2.E_cool, r2.f_T_mean)
    assert any(k.startswith("weather.") for k in r3.traj)
    assert any(k.startswith("thermal.") for k in r3.traj)
    assert r2.E_bio > 0


# ---- the C face through FMPy's own FMI 3.0 calls ------------------------------------------


@pytest.fixture
def controller3(files3):
    f = files3.controller
    slave = FMU3Slave(
        guid=f.md.instantiationToken,
        unzipDirectory=str(f.dir),
        modelIdentifier=f.identifier,
        instanceName="c3",
    )
    slave.instantiate()
    yield slave, f
    slave.freeInstance()


def _step_n(slave, f, t, n, inputs):
    vr = [f.vr(k) for k in inputs]
    for i in range(n):
        slave.setFloat64(vr, [v + 0.01 * (t + i) for v in inputs.values()])
        assert slave.doStep(t + i, 1.0)[:3] == (False, False, False)
    return t + n


def test_state_round_trip_serialization_and_reset(controller3):
    slave, f = controller3
    inputs = {"I_av": 900.0, "beta": 20.0, "sun_zenith": 30.0}
    out = [f.vr(n) for n in f.iface.outputs("Real")]
    slave.enterInitializationMode(startTime=0.0, stopTime=100.0)
    slave.exitInitializationMode()
    t = _step_n(slave, f, 0.0, 5, inputs)
    assert slave.getFloat64([TIME_VR]) == [t]
    state = slave.getFMUState()
    blob = slave.serializeFMUState(state)
    t_end = _step_n(slave, f, t, 10, inputs)
    after = slave.getFloat64(out)
    slave.setFMUState(state)
    assert slave.getFloat64([TIME_VR]) == [t]
    assert _step_n(slave, f, t, 10, inputs) == t_end
    assert slave.getFloat64(out) == after
    restored = slave.deserializeFMUState(blob)
    slave.setFMUState(restored)
    _step_n(slave, f, t, 10, inputs)
    assert slave.getFloat64(out) == after
    slave.freeFMUState(restored)
    corrupted = bytearray(blob)
    corrupted[len(corrupted) // 2] ^= 0x40
    with pytest.raises(FMICallException):
        slave.deserializeFMUState(bytes(corrupted))
    # After the refusal (fmi3Error) the stored state is the way back, as in FMI 2.0.
    slave.setFMUState(state)
    slave.freeFMUState(state)
    slave.reset()
    slave.enterInitializationMode(startTime=0.0, stopTime=100.0)
    slave.exitInitializationMode()
    first = _step_n(slave, f, 0.0, 15, inputs)
    assert first == t_end and slave.getFloat64(out) == after


def test_a_wrong_instantiation_token_or_fmi_2_guid_is_refused(files3):
    f = files3.controller
    for token in ("{00000000-0000-0000-0000-000000000000}", files3.controller.twin.md.guid):
        slave = FMU3Slave(
            guid=token, unzipDirectory=str(f.dir), modelIdentifier=f.identifier, instanceName="bad"
        )
        with pytest.raises(Exception, match="instantiate"):
            slave.instantiate()


def test_time_is_readable_and_refuses_to_be_set(controller3):
    slave, f = controller3
    slave.enterInitializationMode(startTime=5.0, stopTime=100.0)
    assert slave.getFloat64([TIME_VR, f.vr("I_av")])[0] == 5.0
    slave.exitInitializationMode()
    slave.doStep(5.0, 1.0)
    assert slave.getFloat64([TIME_VR]) == [6.0]
    with pytest.raises(FMICallException):
        slave.setFloat64([TIME_VR], [0.0])
