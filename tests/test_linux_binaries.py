"""The Linux binaries of every packaged FMU (FMI.md item 37): linux64 needs no GLIBC
symbol version newer than 2.17 (manylinux2014), and aarch64-linux (FMI 2.0.4's folder)
exports exactly the FMI functions, imports only system libraries, and, run under
qemu-user by the same C master as the Windows test (tests/windows/fmi2_master.c, built
with Debian's aarch64 cross gcc), agrees with linux64 within 1e-6 on each FMU alone and
on the coupled design day.

That the glibc-2.17 binaries compute exactly what the packager's own, host-linked build
computes is test_out_of_the_box.py's reference comparison (bit for bit, every output of
every FMU over its DefaultExperiment).

Where build-fmu could not build aarch64-linux (no zig, no aarch64 std for this rustc) it
recorded why in target/fmu/aarch64-skipped.txt; the aarch64 tests then skip with that
reason, as the win64 ones do.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest
import test_windows as win
from fmi2_functions import FMI2_FUNCTIONS

ROOT = Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"
GLIBC_SKIP = FMU_DIR / "linux64-host-glibc.txt"  # build_fmu::GLIBC_SKIP_FILE
ARM_SKIP = FMU_DIR / "aarch64-skipped.txt"  # build_fmu::AARCH64_SKIP_FILE
ARM = "aarch64-linux"
ARM_GCC = "aarch64-linux-gnu-gcc"
ARM_OBJDUMP = "aarch64-linux-gnu-objdump"
ARM_SYSROOT = Path("/usr/aarch64-linux-gnu")  # Debian's libc6-arm64-cross
QEMU = "qemu-aarch64"
BUILD = ROOT / "target" / "aarch64"
OLDEST_GLIBC = (2, 17)
SYSTEM_LIBS = {
    "libc.so.6",
    "libm.so.6",
    "libpthread.so.0",
    "libdl.so.2",
    "libgcc_s.so.1",
    "ld-linux-x86-64.so.2",
    "ld-linux-aarch64.so.1",
}


def glibc_versions(dump: str) -> dict[tuple[int, ...], set[str]]:
    """`objdump -T` output → {GLIBC version: symbols that need it}."""
    out: dict[tuple[int, ...], set[str]] = {}
    for line in dump.splitlines():
        m = re.search(r"\bGLIBC_(\d+(?:\.\d+)+)\)?\s+(\S+)\s*$", line)
        if m:
            out.setdefault(tuple(int(x) for x in m.group(1).split(".")), set()).add(m.group(2))
    return out


def too_new(dump: str) -> dict[str, set[str]]:
    return {".".join(map(str, v)): s for v, s in glibc_versions(dump).items() if v > OLDEST_GLIBC}


def test_the_version_reader_sees_a_new_symbol():
    """What today's host-linked binaries looked like (Debian 12, glibc 2.36)."""
    dump = (
        "0000000000000000      DF *UND*\t0000000000000000 (GLIBC_2.29) exp\n"
        "0000000000000000      DF *UND*\t0000000000000000 (GLIBC_2.33) fstat64\n"
        "0000000000000000  w   DF *UND*\t0000000000000000 (GLIBC_2.28) statx\n"
        "0000000000000000      DF *UND*\t0000000000000000  GLIBC_2.2.5 memcpy\n"
        "0000000000012340 g    DF .text\t0000000000000010  Base        fmi2DoStep\n"
    )
    assert glibc_versions(dump)[(2, 2, 5)] == {"memcpy"}
    assert too_new(dump) == {"2.29": {"exp"}, "2.33": {"fstat64"}, "2.28": {"statx"}}


def _binaries(platform: str, tmp: Path) -> list[tuple[str, Path]]:
    out = []
    for fmu in sorted(FMU_DIR.glob("*.fmu")):
        with zipfile.ZipFile(fmu) as z:
            name = f"binaries/{platform}/{fmu.stem}.so"
            if name in z.namelist():
                out.append((fmu.stem, Path(z.extract(name, tmp / fmu.stem))))
    return out


def test_linux64_needs_no_glibc_newer_than_2_17(tmp_path):
    binaries = _binaries("linux64", tmp_path)
    assert len(binaries) == 4, "build the FMUs first (`cargo run --release -p build-fmu`)"
    why = GLIBC_SKIP.read_text().strip() if GLIBC_SKIP.is_file() else None
    for name, so in binaries:
        dump = subprocess.run(
            ["objdump", "-T", str(so)], check=True, capture_output=True, text=True
        ).stdout
        assert glibc_versions(dump), f"{name}: no GLIBC versions read"
        assert too_new(dump) == {}, f"{name} needs newer glibc symbols: {too_new(dump)}" + (
            f" (build-fmu: {why})" if why else ""
        )


# --- aarch64-linux -----------------------------------------------------------------------


def arm_skip_reason() -> str | None:
    return ARM_SKIP.read_text().strip() if ARM_SKIP.is_file() else None


@pytest.fixture(
    scope="module", params=[p.stem for p in sorted(FMU_DIR.glob("*.fmu"))] or ["(none built)"]
)
def fmu(request, tmp_path_factory) -> win.Packaged:
    path = FMU_DIR / f"{request.param}.fmu"
    if not path.is_file():
        pytest.fail("no FMU in target/fmu: build them first (`cargo run --release -p build-fmu`)")
    with zipfile.ZipFile(path) as z:
        has = f"binaries/{ARM}/{request.param}.so" in z.namelist()
    if not has:
        reason = arm_skip_reason()
        if reason is None:
            pytest.fail(
                f"{path.name} has no binaries/{ARM} and build-fmu recorded no reason "
                f"in {ARM_SKIP.name}: rebuild the FMUs"
            )
        pytest.skip(f"no {ARM} binaries: {reason}")
    return win.parse(path, tmp_path_factory.mktemp(request.param))


def _arm_objdump(so: Path, flag: str) -> str:
    if shutil.which(ARM_OBJDUMP) is None:
        pytest.fail(
            f"{ARM_OBJDUMP} is missing though the FMUs have {ARM} binaries "
            "(Debian binutils-aarch64-linux-gnu, with gcc-aarch64-linux-gnu: `make deps`)"
        )
    return subprocess.run(
        [ARM_OBJDUMP, flag, str(so)], check=True, capture_output=True, text=True
    ).stdout


def test_aarch64_exports_exactly_the_fmi_functions(fmu):
    dump = _arm_objdump(fmu.binary(ARM), "-T")
    exported = {
        line.split()[-1] for line in dump.splitlines() if " DF .text" in line and " g " in line
    }
    assert exported == FMI2_FUNCTIONS, (exported - FMI2_FUNCTIONS, FMI2_FUNCTIONS - exported)
    assert too_new(dump) == {}, too_new(dump)


def test_aarch64_imports_only_system_libraries(fmu):
    dump = _arm_objdump(fmu.binary(ARM), "-p")
    assert "architecture: aarch64" in dump or "elf64-littleaarch64" in dump
    needed = {line.split()[1] for line in dump.splitlines() if line.strip().startswith("NEEDED")}
    assert "libc.so.6" in needed, needed
    assert needed <= SYSTEM_LIBS, needed - SYSTEM_LIBS


@pytest.fixture(scope="module")
def masters() -> win.Masters:
    """The C master natively (gcc) and for aarch64 (the cross gcc), run by qemu-user
    with Debian's aarch64 libc as its sysroot."""
    if arm_skip_reason() is not None:
        pytest.skip(f"no {ARM} binaries: {arm_skip_reason()}")
    for tool, package in ((ARM_GCC, "gcc-aarch64-linux-gnu"), (QEMU, "qemu-user")):
        if shutil.which(tool) is None:
            pytest.skip(
                f"{tool} is not installed (Debian package {package}; `make deps` installs it)"
            )
    if not (ARM_SYSROOT / "lib" / "ld-linux-aarch64.so.1").exists():
        pytest.skip(
            f"{ARM_SYSROOT}/lib has no aarch64 libc (Debian libc6-arm64-cross; `make deps`)"
        )
    BUILD.mkdir(parents=True, exist_ok=True)
    flags = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", f"-I{win.fmi_headers(2)}"]
    linux, arm = BUILD / "fmi2_master", BUILD / "fmi2_master.aarch64"
    subprocess.run(["gcc", *flags, str(win.MASTER_C), "-ldl", "-o", str(linux)], check=True)
    subprocess.run([ARM_GCC, *flags, str(win.MASTER_C), "-ldl", "-o", str(arm)], check=True)
    return win.Masters(linux, arm, {})


def run_master(masters: win.Masters, platform: str, args: list) -> dict[str, str]:
    cmd = (
        [QEMU, "-L", str(ARM_SYSROOT), str(masters.windows)]
        if platform == ARM
        else [str(masters.linux)]
    ) + [str(a) for a in args]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if out.returncode != 0:
        pytest.fail(
            f"{platform} master {args[0]} exited with {out.returncode}\n"
            f"stdout:\n{out.stdout}\nstderr:\n{out.stderr}"
        )
    return dict(
        line.split("=", 1)
        for line in out.stdout.splitlines()
        if "=" in line and not line.startswith("log: ")
    )


def assert_agree(fmu: win.Packaged, results: dict, kinds: dict[str, str]) -> float:
    native, arm = results["linux64"], results[ARM]
    assert native.keys() == arm.keys() == kinds.keys()
    worst = 0.0
    for name, kind in kinds.items():
        if kind == "Real":
            a, b = float(native[name]), float(arm[name])
            diff = abs(a - b) / max(abs(a), abs(b)) if a != b else 0.0
            worst = max(worst, diff)
            assert diff <= win.RTOL, f"{fmu.id}.{name}: linux64 {a!r}, {ARM} {b!r}"
        else:
            assert int(native[name]) == int(arm[name]), f"{fmu.id}.{name}"
    print(f"{fmu.id}: largest relative difference {ARM} vs linux64 {worst:.1e}")
    return worst


def test_each_fmu_alone_under_qemu_agrees_with_linux64(fmu, masters):
    outputs = fmu.outputs()
    assert outputs
    for label, values in win.alone_runs(fmu).items():
        sets = []
        for name, value in values.items():
            v = fmu.variables[name]
            sets += [
                {"Real": "set-real", "String": "set-string"}.get(v.kind, "set-int"),
                v.vr,
                value,
            ]
        gets = []
        for v in outputs:
            gets += ["get-real" if v.kind == "Real" else "get-int", v.name, v.vr]
        results = {
            p: run_master(
                masters,
                p,
                ["alone", fmu.binary(p), fmu.guid, fmu.start, fmu.stop, fmu.step, *sets, *gets],
            )
            for p in ("linux64", ARM)
        }
        print(
            label, {k: results[ARM][k] for k in ("E_net", "switches", "dni") if k in results[ARM]}
        )
        assert_agree(
            fmu, results, {v.name: "Real" if v.kind == "Real" else "Integer" for v in outputs}
        )


def test_coupled_design_day_under_qemu_agrees_with_linux64(masters, tmp_path_factory):
    fmus = {}
    for name in ("BpvPlant", "BpvController"):
        path = FMU_DIR / f"{name}.fmu"
        with zipfile.ZipFile(path) as z:
            if f"binaries/{ARM}/{name}.so" not in z.namelist():
                pytest.skip(f"no {ARM} binaries: {arm_skip_reason() or 'rebuild the FMUs'}")
        fmus[name] = win.parse(path, tmp_path_factory.mktemp(f"coupled-{name}"))
    plant, controller = fmus["BpvPlant"], fmus["BpvController"]
    keys = win.coupled_keys(lambda n: plant.variables[n].vr, lambda n: controller.variables[n].vr)
    results = {
        p: run_master(
            masters,
            p,
            [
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
        for p in ("linux64", ARM)
    }
    print("coupled design day:", {p: (r["E_net"], r["switches"]) for p, r in results.items()})
    assert_agree(plant, results, {"E_net": "Real", "switches": "Integer"})
    assert int(results[ARM]["switches"]) == 2
    assert float(results[ARM]["E_net"]) > 1.4e6
