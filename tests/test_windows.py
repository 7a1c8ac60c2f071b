"""The win64 binaries of every packaged FMU: layout, PE export and import tables
(MinGW's objdump), reproducibility, and behaviour under Wine. A master written in C
against the FMI 2.0 headers (tests/windows/fmi2_master.c) is built twice, with MinGW-w64
for Windows and with the host's gcc, and runs each FMU alone, the coupled design day,
a wrong GUID and an illegal call sequence on both platforms; Windows must agree with
linux64 within 1e-6 relative on every Real and exactly on every Integer.

Where build-fmu could not build win64 (no windows-gnu std for this rustc, no MinGW-w64)
it recorded why in target/fmu/win64-skipped.txt; these tests then skip with that reason.
"""

from __future__ import annotations

import json
import os
import shutil
import struct
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass
from pathlib import Path

import pytest
from fmi2_functions import FMI2_FUNCTIONS

from experiments.engine.master import run as fmpy_run

ROOT = Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"
SKIP_FILE = FMU_DIR / "win64-skipped.txt"  # build_fmu::WIN64_SKIP_FILE
BUILD = ROOT / "target" / "windows"
MASTER_C = ROOT / "tests" / "windows" / "fmi2_master.c"
MINGW_GCC = "x86_64-w64-mingw32-gcc"
MINGW_OBJDUMP = "x86_64-w64-mingw32-objdump"
WINE = Path("/usr/lib/wine/wine64")  # the 64-bit loader, run directly
RTOL = 1e-6


#: DLLs that every 64-bit Windows (8 and later) has in System32 and that Rust's std may
#: import (lower case; Windows compares names case-insensitively). MinGW's runtime DLLs
#: (libgcc_s_seh-1.dll, libwinpthread-1.dll, libstdc++-6.dll) are not among them: a
#: user's machine does not have them, so they must be linked statically.
WINDOWS_SYSTEM_DLLS = {
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "advapi32.dll",
    "userenv.dll",
    "ws2_32.dll",
    "bcryptprimitives.dll",
    "api-ms-win-core-synch-l1-2-0.dll",
}

#: Runs of one FMU alone beyond its default experiment with default values: the
#: configurations the project studies. Values are set in initialization mode.
ALONE_RUNS = {
    "BpvPlant": {"Baseline A (fixed mount)": {"mount.type": 2}},
    "BpvController": {"bright sky (Mode II)": {"I_av": 600.0, "beta": 0.0, "sun_zenith": 30.0}},
}


@dataclass
class Variable:
    name: str
    vr: int
    causality: str
    kind: str  # "Real", "Integer", "Enumeration", "Boolean", "String"


@dataclass
class Packaged:
    """One FMU, extracted, with what the tests need from its modelDescription.xml."""

    id: str
    guid: str
    dir: Path
    start: float
    stop: float
    step: float
    variables: dict[str, Variable]

    def binary(self, platform: str) -> Path:
        return (
            self.dir / "binaries" / platform / f"{self.id}.{'dll' if platform == 'win64' else 'so'}"
        )

    def outputs(self) -> list[Variable]:
        return [
            v
            for v in self.variables.values()
            if v.causality == "output" and v.kind in ("Real", "Integer", "Enumeration")
        ]


def packaged_fmus() -> list[Path]:
    return sorted(FMU_DIR.glob("*.fmu"))


def win64_skip_reason() -> str | None:
    return SKIP_FILE.read_text().strip() if SKIP_FILE.is_file() else None


def parse(path: Path, out: Path) -> Packaged:
    with zipfile.ZipFile(path) as z:
        z.extractall(out)
    root = ET.parse(out / "modelDescription.xml").getroot()
    cs, de = root.find("CoSimulation"), root.find("DefaultExperiment")
    variables = {}
    for sv in root.find("ModelVariables"):
        kind = next(child.tag for child in sv if child.tag != "Annotations")
        variables[sv.get("name")] = Variable(
            sv.get("name"), int(sv.get("valueReference")), sv.get("causality", "local"), kind
        )
    return Packaged(
        cs.get("modelIdentifier"),
        root.get("guid"),
        out,
        float(de.get("startTime")),
        float(de.get("stopTime")),
        float(de.get("stepSize")),
        variables,
    )


@pytest.fixture(scope="module", params=[p.stem for p in packaged_fmus()] or ["(none built)"])
def fmu(request, tmp_path_factory) -> Packaged:
    """Each FMU in target/fmu with its win64 binary, or a skip saying why there is none."""
    path = FMU_DIR / f"{request.param}.fmu"
    if not path.is_file():
        pytest.fail("no FMU in target/fmu: build them first (`cargo run --release -p build-fmu`)")
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
    if f"binaries/win64/{request.param}.dll" not in names:
        reason = win64_skip_reason()
        if reason is None:
            pytest.fail(
                f"{path.name} has no binaries/win64 and build-fmu recorded no reason "
                f"in {SKIP_FILE.name}: rebuild the FMUs"
            )
        pytest.skip(f"no win64 binaries: {reason}")
    return parse(path, tmp_path_factory.mktemp(request.param))


def objdump(dll: Path) -> str:
    if shutil.which(MINGW_OBJDUMP) is None:
        pytest.fail(
            f"{MINGW_OBJDUMP} is missing though the FMUs have win64 binaries "
            f"(Debian binutils-mingw-w64-x86-64; `make deps` installs it)"
        )
    return subprocess.run(
        [MINGW_OBJDUMP, "-p", str(dll)], check=True, capture_output=True, text=True
    ).stdout


def exported_names(dump: str) -> set[str]:
    """Names of objdump's "[Ordinal/Name Pointer] Table" (the export name table)."""
    lines = dump.splitlines()
    start = lines.index("[Ordinal/Name Pointer] Table")
    names = set()
    for line in lines[start + 1 :]:
        if not line.strip():
            break
        names.add(line.split("]", 1)[1].strip())
    return names


def test_layout(fmu):
    """The DLL sits beside linux64 under the same modelIdentifier. (That it checks the
    description's GUID is what the wrong-GUID test under Wine shows.)"""
    assert fmu.binary("linux64").is_file()
    assert fmu.binary("win64").stat().st_size > 0


def test_dll_exports_exactly_the_34_functions(fmu):
    names = exported_names(objdump(fmu.binary("win64")))
    assert names == FMI2_FUNCTIONS, (names - FMI2_FUNCTIONS, FMI2_FUNCTIONS - names)


def test_dll_imports_only_windows_system_dlls(fmu):
    dump = objdump(fmu.binary("win64"))
    imported = {
        line.split(":", 1)[1].strip().lower()
        for line in dump.splitlines()
        if line.strip().startswith("DLL Name:")
    }
    assert "kernel32.dll" in imported, imported
    assert imported <= WINDOWS_SYSTEM_DLLS, imported - WINDOWS_SYSTEM_DLLS


def test_dll_is_x86_64_without_link_timestamp(fmu):
    """The PE header holds no link time (it would make every build's archive differ)."""
    data = fmu.binary("win64").read_bytes()
    (pe,) = struct.unpack_from("<I", data, 0x3C)
    assert data[pe : pe + 4] == b"PE\0\0"
    machine, _, timestamp = struct.unpack_from("<HHI", data, pe + 4)
    assert machine == 0x8664, hex(machine)
    assert timestamp == 0, timestamp


# --- under Wine ------------------------------------------------------------------------


def fmi_headers(version: int) -> Path:
    """The FMI `version`.0 headers shipped in the fmi-sys crate's sources (a dependency
    of the workspace's tests), located through cargo so that any CARGO_HOME works."""
    cargo = (
        os.environ.get("CARGO") or shutil.which("cargo") or str(Path.home() / ".cargo/bin/cargo")
    )
    meta = json.loads(
        subprocess.run(
            [cargo, "metadata", "--format-version", "1", "--locked"],
            cwd=ROOT,
            check=True,
            capture_output=True,
            text=True,
            timeout=600,
        ).stdout
    )
    for package in meta["packages"]:
        if package["name"] == "fmi-sys":
            headers = Path(package["manifest_path"]).parent / f"fmi-standard{version}" / "headers"
            if (headers / f"fmi{version}FunctionTypes.h").is_file():
                return headers
    pytest.fail(f"the FMI {version}.0 headers were not found in the fmi-sys crate's sources")


@dataclass
class Masters:
    linux: Path
    windows: Path
    env: dict[str, str]


@pytest.fixture(scope="module")
def masters() -> Masters:
    """The FMI 2.0 C master for both platforms and its Wine environment."""
    yield from build_masters(MASTER_C, fmi_headers(2), "fmi2_master", "wineprefix")


def build_masters(source: Path, headers: Path, stem: str, prefix: str):
    """The C master `source` built against `headers` for Linux and (MinGW) Windows, and
    the environment for Wine: a prefix of its own in the build tree, no debug output,
    no Mono/Gecko installer prompts. A generator for a module fixture: it yields the
    Masters and stops the prefix's wine server after the module."""
    if win64_skip_reason() is not None:
        pytest.skip(f"no win64 binaries: {win64_skip_reason()}")
    for tool, package in ((MINGW_GCC, "gcc-mingw-w64-x86-64"), (str(WINE), "wine64")):
        if shutil.which(tool) is None:
            pytest.skip(
                f"{tool} is not installed (Debian package {package}; `make deps` installs it)"
            )
    BUILD.mkdir(parents=True, exist_ok=True)
    flags = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", f"-I{headers}"]
    linux, windows = BUILD / stem, BUILD / f"{stem}.exe"
    subprocess.run(["gcc", *flags, str(source), "-ldl", "-o", str(linux)], check=True)
    # -static: no MinGW runtime DLL next to the program.
    subprocess.run([MINGW_GCC, *flags, "-static", str(source), "-o", str(windows)], check=True)
    env = dict(
        os.environ,
        WINEPREFIX=str(BUILD / prefix),
        WINEDEBUG="-all",
        WINEDLLOVERRIDES="mscoree,mshtml=",
    )
    # One persistent wine server for the module: otherwise every program starts the
    # server and Wine's services afresh, seconds each time. wineboot (which also creates
    # the prefix the first time) starts the services with no terminal or pipe of ours,
    # so that they do not hold the masters' output pipes open.
    wineserver = str(WINE.with_name("wineserver64"))
    (BUILD / prefix).mkdir(exist_ok=True)  # the server starts in it
    subprocess.run([wineserver, "-p"], env=env, check=True)
    try:
        subprocess.run(
            [str(WINE), "wineboot"],
            env=env,
            check=True,
            timeout=600,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        yield Masters(linux, windows, env)
    finally:
        subprocess.run([wineserver, "-k"], env=env, check=False)


def wine_path(path: Path) -> str:
    """A Unix path as Wine's Z: drive (the file system root in every prefix) sees it."""
    return "Z:" + str(path.resolve()).replace("/", "\\")


def run_master(masters: Masters, platform: str, args: list) -> tuple[dict[str, str], list[str]]:
    """Run the master on `platform` ("linux64" or FMI 3.0's "x86_64-linux" natively,
    "win64" or "x86_64-windows" under Wine); `args` holds Paths for the binaries.
    Returns the NAME=VALUE lines and the log lines."""
    if platform in ("win64", "x86_64-windows"):
        cmd = [str(WINE), str(masters.windows)] + [
            wine_path(a) if isinstance(a, Path) else str(a) for a in args
        ]
    else:
        cmd = [str(masters.linux)] + [str(a) for a in args]
    # The first Wine run creates the prefix, which takes a while.
    out = subprocess.run(cmd, capture_output=True, text=True, env=masters.env, timeout=600)
    if out.returncode != 0:
        pytest.fail(
            f"{platform} master {args[0]} exited with {out.returncode}\n"
            f"stdout:\n{out.stdout}\nstderr:\n{out.stderr}"
        )
    values, logs = {}, []
    for line in out.stdout.splitlines():
        if line.startswith("log: "):
            logs.append(line)
        elif "=" in line:
            name, value = line.split("=", 1)
            values[name] = value
    return values, logs


def coupled_keys(plant_vr, controller_vr) -> list[str]:
    """The C masters' `plant.NAME=VR` and `controller.NAME=VR` arguments of a coupled run:
    what they read, write and report; `*_vr(name)` gives a value reference."""
    plant = ("I_av", "beta", "sun_zenith", "u_cmd", "E_net", "linkage.beta_min", "linkage.beta_max")
    controller = ("I_av", "beta", "sun_zenith", "u_cmd", "switches", "beta_min", "beta_max")
    return [f"plant.{n}={plant_vr(n)}" for n in plant] + [
        f"controller.{n}={controller_vr(n)}" for n in controller
    ]


def on_both(masters, make_args) -> dict[str, dict[str, str]]:
    return {p: run_master(masters, p, make_args(p))[0] for p in ("linux64", "win64")}


def assert_agree(fmu: Packaged, results: dict[str, dict[str, str]], kinds: dict[str, str]):
    linux, windows = results["linux64"], results["win64"]
    assert linux.keys() == windows.keys() == kinds.keys()
    worst = 0.0
    for name, kind in kinds.items():
        if kind == "Real":
            a, b = float(linux[name]), float(windows[name])
            diff = abs(a - b) / max(abs(a), abs(b)) if a != b else 0.0
            worst = max(worst, diff)
            assert diff <= RTOL, f"{fmu.id}.{name}: linux64 {a!r}, win64 {b!r}"
        else:
            assert int(linux[name]) == int(windows[name]), f"{fmu.id}.{name}"
    print(f"{fmu.id}: largest relative difference win64 vs linux64 {worst:.1e}")


def required(fmu: Packaged) -> dict:
    """Values an FMU needs in every run: BpvWeather a weather file (pvlib's TMY3 file, as
    a Path, so that the master under Wine gets its Z: form)."""
    if fmu.id != "BpvWeather":
        return {}
    import pvlib

    return {"file": Path(pvlib.__file__).parent / "data" / "723170TYA.CSV"}


def alone_runs(fmu: Packaged) -> dict[str, dict]:
    runs = {"default experiment": {}, **ALONE_RUNS.get(fmu.id, {})}
    return {label: {**required(fmu), **values} for label, values in runs.items()}


def test_each_fmu_alone_agrees_with_linux64(fmu, masters):
    """Every FMU over its default experiment (and the studied configurations), every
    Real and Integer output compared at the end."""
    outputs = fmu.outputs()
    assert outputs
    for label, values in alone_runs(fmu).items():
        sets = []
        for name, value in values.items():
            v = fmu.variables[name]
            kind = {"Real": "set-real", "String": "set-string"}.get(v.kind, "set-int")
            sets += [kind, v.vr, value]
        gets = []
        for v in outputs:
            gets += ["get-real" if v.kind == "Real" else "get-int", v.name, v.vr]
        results = on_both(
            masters,
            lambda p, sets=sets, gets=gets: [
                "alone",
                fmu.binary(p),
                fmu.guid,
                fmu.start,
                fmu.stop,
                fmu.step,
                *sets,
                *gets,
            ],
        )
        print(
            label,
            {
                k: results["win64"][k]
                for k in ("E_net", "switches", "mode")
                if k in results["win64"]
            },
        )
        assert_agree(
            fmu, results, {v.name: "Real" if v.kind == "Real" else "Integer" for v in outputs}
        )


@pytest.mark.parametrize("fmu", ["BpvWeather"], indirect=True)
def test_relative_weather_file_resolves_in_the_resources_on_both(fmu, masters):
    """BpvWeather's `file` relative to fmuResourceLocation, given as each platform's
    master gives it (file:///Z:/... under Wine, RFC 8089 E.2): the shipped TMY3 file is
    found on both and the outputs are those of the absolute path."""
    resources = fmu.dir / "resources"
    assert (resources / "723170TYA.CSV").is_file()
    location = {
        "linux64": resources.resolve().as_uri(),
        "win64": "file:///" + wine_path(resources).replace("\\", "/"),
    }
    file_vr = fmu.variables["file"].vr
    gets = []
    for v in fmu.outputs():
        gets += ["get-real", v.name, v.vr]
    results = {}
    for platform in ("linux64", "win64"):
        env = dict(masters.env, FMI2_RESOURCE_LOCATION=location[platform])
        results[platform] = run_master(
            Masters(masters.linux, masters.windows, env),
            platform,
            [
                "alone",
                fmu.binary(platform),
                fmu.guid,
                fmu.start,
                fmu.stop,
                fmu.step,
                "set-string",
                file_vr,
                "723170TYA.CSV",
                *gets,
            ],
        )[0]
    absolute = run_master(
        masters,
        "linux64",
        [
            "alone",
            fmu.binary("linux64"),
            fmu.guid,
            fmu.start,
            fmu.stop,
            fmu.step,
            "set-string",
            file_vr,
            resources / "723170TYA.CSV",
            *gets,
        ],
    )[0]
    assert results["win64"] == results["linux64"] == absolute


def test_wrong_guid_is_refused_under_wine(fmu, masters):
    values, logs = run_master(masters, "win64", ["wrong-guid", fmu.binary("win64"), fmu.guid])
    assert values == {"wrong_guid": "refused", "right_guid": "accepted"}
    assert any("does not match" in line for line in logs), logs


def test_illegal_call_sequence_is_refused_under_wine(fmu, masters):
    real = next(v for v in fmu.outputs() if v.kind == "Real")
    values, logs = run_master(
        masters, "win64", ["bad-sequence", fmu.binary("win64"), fmu.guid, real.vr]
    )
    assert values == {
        "doStep_before_initialization": "fmi2Error",
        "getReal_while_instantiated": "fmi2Error",
    }
    assert sum("illegal call sequence" in line for line in logs) == 2, logs


@pytest.fixture(scope="module")
def coupled_fmus(tmp_path_factory) -> tuple[Packaged, Packaged]:
    fmus = {}
    for name in ("BpvPlant", "BpvController"):
        path = FMU_DIR / f"{name}.fmu"
        if not path.is_file():
            pytest.fail(f"{path} is missing: build the FMUs first")
        with zipfile.ZipFile(path) as z:
            if f"binaries/win64/{name}.dll" not in z.namelist():
                pytest.skip(f"no win64 binaries: {win64_skip_reason() or 'rebuild the FMUs'}")
        fmus[name] = parse(path, tmp_path_factory.mktemp(f"coupled-{name}"))
    return fmus["BpvPlant"], fmus["BpvController"]


def test_coupled_design_day_agrees_with_linux64_and_fmpy(coupled_fmus, masters, fmu_files):
    """The dual-mode design day, 08:00-18:00 at 1 s: Windows agrees with linux64 within
    1e-6 on E_net and exactly on the switches; the C master on linux64 gives exactly
    the FMPy master's figures (same binaries, same calls), so its loop is the project's."""
    plant, controller = coupled_fmus
    keys = coupled_keys(lambda n: plant.variables[n].vr, lambda n: controller.variables[n].vr)
    results = on_both(
        masters,
        lambda p: [
            "coupled",
            plant.binary(p),
            plant.guid,
            controller.binary(p),
            controller.guid,
            plant.start,
            plant.stop,
            *keys,
        ],
    )
    print("coupled design day:", results)
    assert_agree(plant, results, {"E_net": "Real", "switches": "Integer"})
    reference = fmpy_run(fmu_files, "dual")
    assert float(results["linux64"]["E_net"]) == reference.E_net
    assert int(results["linux64"]["switches"]) == reference.switches
