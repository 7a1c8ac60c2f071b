"""The packaged archives as a user receives them (FMI.md items 1-12, 27)."""

from __future__ import annotations

import re
import subprocess
import zipfile
from pathlib import Path

import pytest
from fmi2_functions import FMI2_FUNCTIONS
from fmpy import read_model_description
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[1]
FMUS = {
    "BpvPlant": "fmu-plant",
    "BpvController": "fmu-controller",
    "BpvThermal": "fmu-thermal",
    "BpvWeather": "fmu-weather",
}


#: Libraries the shared objects may need: the C runtime, and libgcc_s, GCC's
#: unwinder, which catch_unwind at the boundary requires (FMI.md item 20); every
#: GNU/Linux system has it and Rust cannot link it statically into a cdylib.
ALLOWED_LIBS = {
    "libc.so.6",
    "libm.so.6",
    "libpthread.so.0",
    "libdl.so.2",
    "libgcc_s.so.1",
    "ld-linux-x86-64.so.2",
    "linux-vdso.so.1",
}


@pytest.fixture(scope="module", params=sorted(FMUS))
def fmu(request, tmp_path_factory):
    name = request.param
    path = ROOT / "target" / "fmu" / f"{name}.fmu"
    assert path.is_file(), f"{path} is missing: run `cargo run --release -p build-fmu`"
    out = tmp_path_factory.mktemp(name)
    with zipfile.ZipFile(path) as z:
        z.extractall(out)
    return name, path, out


def test_archive_layout(fmu):
    name, path, _ = fmu
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        assert all(not n.startswith(("./", "/")) and "\\" not in n for n in names), names
        assert {
            "modelDescription.xml",
            f"binaries/linux64/{name}.so",
            "documentation/index.html",
        } <= names
        assert z.testzip() is None


def test_fmpy_validation_is_clean(fmu):
    _, path, _ = fmu
    assert validate_fmu(str(path)) == []


def test_exports_exactly_the_34_functions(fmu):
    name, _, out = fmu
    so = out / "binaries" / "linux64" / f"{name}.so"
    nm = subprocess.run(
        ["nm", "-D", "--defined-only", str(so)], check=True, capture_output=True, text=True
    ).stdout
    symbols = {line.split()[-1] for line in nm.splitlines() if line.strip()}
    assert symbols == FMI2_FUNCTIONS, (symbols - FMI2_FUNCTIONS, FMI2_FUNCTIONS - symbols)


def test_links_only_the_c_runtime(fmu):
    name, _, out = fmu
    so = out / "binaries" / "linux64" / f"{name}.so"
    ldd = subprocess.run(["ldd", str(so)], check=True, capture_output=True, text=True).stdout
    libs = {Path(line.split()[0]).name for line in ldd.splitlines() if line.strip()}
    assert libs <= ALLOWED_LIBS, libs - ALLOWED_LIBS


def test_description_declares_what_fmi_md_asks(fmu):
    name, path, _ = fmu
    md = read_model_description(str(path))
    assert md.fmiVersion == "2.0" and md.variableNamingConvention == "structured"
    cs = md.coSimulation
    assert cs.modelIdentifier == name
    # FMI.md item 12.
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    assert cs.canNotUseMemoryManagementFunctions
    assert not cs.needsExecutionTool
    assert not cs.providesDirectionalDerivative
    # Item 10.
    assert {"logEvents", "logStatusWarning", "logStatusError", "logStatusFatal", "logAll"} <= {
        c.name for c in md.logCategories
    }
    # Item 9.
    de = md.defaultExperiment
    if name == "BpvWeather":  # a year (MODEL.md section 11)
        assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0, 31536000, 60)
    else:
        assert (float(de.startTime), float(de.stopTime)) == (28800, 64800)
        assert float(de.stepSize) == (0.1 if name == "BpvPlant" else 1.0)
    # Item 7: every unit used is declared, also display units.
    units = {u.name: {d.name for d in u.displayUnits} for u in md.unitDefinitions}
    for v in md.modelVariables:
        if v.unit is not None:
            assert v.unit in units, v.name
        if v.displayUnit is not None:
            assert v.displayUnit in units[v.unit], v.name
    # Item 8: one Unknown per output.
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    assert [u.variable for u in md.outputs] == outputs


def test_guid_is_the_golden_one(fmu):
    """The GUID is derived from the content: the archive's equals the golden file's (two
    builds from the same sources agree).  That the binary refuses any other GUID is
    checked from Rust (tests/importer/tests/c_abi.rs)."""
    name, path, _ = fmu
    golden = (ROOT / FMUS[name] / "modelDescription.xml").read_text()
    md = read_model_description(str(path))
    assert re.search(r'guid="(\{[0-9a-f-]{36}\})"', golden).group(1) == md.guid


def test_documentation_lists_every_variable(fmu):
    name, path, out = fmu
    html = (out / "documentation" / "index.html").read_text()
    md = read_model_description(str(path))
    for v in md.modelVariables:
        assert f"<code>{v.name}</code>" in html, v.name
    assert "Coupling" in html
