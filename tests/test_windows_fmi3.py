"""The x86_64-windows binaries of the FMI 3.0 archives (target/fmu/fmi3/), as
test_windows.py checks the FMI 2.0 ones: the DLL exports exactly the functions of
fmi3FunctionTypes.h and imports only Windows system DLLs, and a C master written against
the FMI 3.0 headers (tests/windows/fmi3_master.c), built with MinGW-w64 and with the
host's gcc, runs the coupled design day under Wine and natively: Windows agrees with
x86_64-linux within 1e-6 relative on E_net and exactly on the switches, and the native
run gives the FMPy master's FMI 2.0 figures exactly. Skipped with build-fmu's reason
where there are no Windows binaries."""

from __future__ import annotations

import re
import zipfile
from pathlib import Path

import pytest
from test_windows import (
    RTOL,
    WINDOWS_SYSTEM_DLLS,
    build_masters,
    coupled_keys,
    exported_names,
    fmi_headers,
    objdump,
    run_master,
    win64_skip_reason,
)

from experiments.engine.fmi3 import FMI3_DIR
from experiments.engine.master import run as fmpy_run

ROOT = Path(__file__).resolve().parents[1]
MASTER_C = ROOT / "tests" / "windows" / "fmi3_master.c"
PLATFORMS = {"x86_64-linux": "so", "x86_64-windows": "dll"}


class Unpacked:
    def __init__(self, model: str, out: Path):
        path = FMI3_DIR / f"{model}.fmu"
        if not path.is_file():
            pytest.fail(
                f"{path} is missing: build the FMUs first (`cargo run --release -p build-fmu`)"
            )
        with zipfile.ZipFile(path) as z:
            if f"binaries/x86_64-windows/{model}.dll" not in z.namelist():
                pytest.skip(f"no Windows binaries: {win64_skip_reason() or 'rebuild the FMUs'}")
            z.extractall(out)
        from fmpy import read_model_description

        md = read_model_description(str(out / "modelDescription.xml"))
        self.id, self.dir, self.token = model, out, md.instantiationToken
        self.start, self.stop = md.defaultExperiment.startTime, md.defaultExperiment.stopTime
        self.vr = {v.name: v.valueReference for v in md.modelVariables}

    def binary(self, platform: str) -> Path:
        return self.dir / "binaries" / platform / f"{self.id}.{PLATFORMS[platform]}"


@pytest.fixture(scope="module")
def pair(tmp_path_factory) -> tuple[Unpacked, Unpacked]:
    if win64_skip_reason() is not None:
        pytest.skip(f"no Windows binaries: {win64_skip_reason()}")
    return tuple(
        Unpacked(m, tmp_path_factory.mktemp(f"fmi3-{m}")) for m in ("BpvPlant", "BpvController")
    )


@pytest.mark.parametrize("model", ["BpvPlant", "BpvController", "BpvThermal", "BpvWeather"])
def test_dll_exports_exactly_the_fmi3_functions(model, tmp_path):
    if win64_skip_reason() is not None:
        pytest.skip(f"no Windows binaries: {win64_skip_reason()}")
    fmu = Unpacked(model, tmp_path)
    expected = set(
        re.findall(r"\b(fmi3\w+)TYPE\b", (fmi_headers(3) / "fmi3FunctionTypes.h").read_text())
    )
    assert len(expected) == 75
    dump = objdump(fmu.binary("x86_64-windows"))
    names = exported_names(dump)
    assert names == expected, (names - expected, expected - names)
    imported = {
        line.split(":", 1)[1].strip().lower()
        for line in dump.splitlines()
        if line.strip().startswith("DLL Name:")
    }
    assert imported <= WINDOWS_SYSTEM_DLLS, imported - WINDOWS_SYSTEM_DLLS


@pytest.fixture(scope="module")
def masters3():
    """The FMI 3.0 C master for both platforms and a Wine environment of its own."""
    yield from build_masters(MASTER_C, fmi_headers(3), "fmi3_master", "wineprefix3")


def test_coupled_design_day_agrees_with_x86_64_linux_and_fmi2(pair, masters3, fmu_files):
    plant, controller = pair
    keys = coupled_keys(plant.vr.__getitem__, controller.vr.__getitem__)
    results = {
        p: run_master(
            masters3,
            p,
            [
                "coupled",
                plant.binary(p),
                plant.token,
                controller.binary(p),
                controller.token,
                plant.start,
                plant.stop,
                *keys,
            ],
        )[0]
        for p in PLATFORMS
    }
    print("FMI 3.0 coupled design day:", results)
    linux, windows = results["x86_64-linux"], results["x86_64-windows"]
    a, b = float(linux["E_net"]), float(windows["E_net"])
    assert abs(a - b) <= RTOL * max(abs(a), abs(b)), (a, b)
    assert int(linux["switches"]) == int(windows["switches"])
    reference = fmpy_run(fmu_files, "dual")  # the FMI 2.0 FMUs through FMPy
    assert a == reference.E_net
    assert int(linux["switches"]) == reference.switches > 0


def test_wrong_token_and_illegal_sequence_are_refused_under_wine(pair, masters3):
    plant, _ = pair
    dll = plant.binary("x86_64-windows")
    values, logs = run_master(masters3, "x86_64-windows", ["wrong-token", dll, plant.token])
    assert values == {"wrong_token": "refused", "right_token": "accepted"}
    assert any("instantiationToken" in line and "does not match" in line for line in logs), logs
    values, logs = run_master(masters3, "x86_64-windows", ["bad-sequence", dll, plant.token])
    assert values == {"doStep_before_initialization": "fmi3Error"}
    assert any("fmi3DoStep: illegal call sequence" in line for line in logs), logs
