"""What only FMPy can show about the packaged FMUs' robustness: their messages through
FMPy's C logger proxy (which formats the variadic logger call, as FMPy does for its own
instances), and FMU states through FMPy's state API, also restored in a fresh process.

The call-sequence table, NULL and foreign pointers, fmi2Instantiate refusals, bad and
wrongly typed values, inconsistent parameters, absurd inputs, corrupted state blobs,
reset and threads are checked once, from Rust, through the C ABI
(tests/importer/tests/c_abi.rs, inprocess.rs, endurance.rs; fmu-export/tests/).
"""

from __future__ import annotations

import ctypes
import json
import subprocess
import sys
from ctypes import POINTER, byref, c_char_p, c_double, c_int, c_size_t, c_void_p
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2StepFinishedTYPE,
)
from fmpy.logging import addLoggerProxy

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # `experiments` importable in the fresh-process worker too

from experiments.engine import interface  # noqa: E402

FMU_DIR = ROOT / "target" / "fmu"
OK, WARNING, DISCARD, ERROR, FATAL = range(5)

# --------------------------------------------------------------------------- logging

_SIGNATURES = {
    "fmi2SetDebugLogging": ([c_void_p, c_int, c_size_t, POINTER(c_char_p)], c_int),
    "fmi2Instantiate": (
        [c_char_p, c_int, c_char_p, c_char_p, POINTER(fmi2CallbackFunctions), c_int, c_int],
        c_void_p,
    ),
    "fmi2FreeInstance": ([c_void_p], None),
    "fmi2SetupExperiment": ([c_void_p, c_int, c_double, c_double, c_int, c_double], c_int),
    "fmi2EnterInitializationMode": ([c_void_p], c_int),
    "fmi2ExitInitializationMode": ([c_void_p], c_int),
    "fmi2DoStep": ([c_void_p, c_double, c_double, c_int], c_int),
}

#: Every message logged: (instance, status, category, text).  FMPy's C logger proxy
#: forwards to one Python logger per callbacks struct; instance names are unique.
_LOG: list[tuple[str, int, str, str]] = []
_CB: list = []


def _callbacks() -> fmi2CallbackFunctions:
    if not _CB:

        def logger(env, instance, status, category, message):
            _LOG.append(
                (
                    instance.decode() if instance is not None else "(NULL)",
                    status,
                    category.decode() if category is not None else "(NULL)",
                    message.decode(errors="replace"),
                )
            )

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(0)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(0)
        cb.stepFinished = fmi2StepFinishedTYPE(0)
        _CB.extend([cb, cb.logger, logger])  # kept alive for the process
        addLoggerProxy(byref(cb))
    return _CB[0]


class Lib:
    """One FMU's shared library through ctypes; its instances log into `_LOG`."""

    def __init__(self, name: str, tmp: Path):
        self.name = name
        path = FMU_DIR / f"{name}.fmu"
        self.md = read_model_description(str(path))
        self.dir = Path(extract(str(path), unzipdir=str(tmp / name)))
        self.dll = ctypes.CDLL(str(self.dir / "binaries" / "linux64" / f"{name}.so"))
        for fn, (args, res) in _SIGNATURES.items():
            f = getattr(self.dll, fn)
            f.argtypes, f.restype = args, res
        self.cb = _callbacks()

    def __getattr__(self, fn):
        return getattr(self.dll, fn)

    def instantiate(self, name: str, logging: bool = True):
        """An instance named `<model>:<name>` (unique in the shared log)."""
        return self.fmi2Instantiate(
            f"{self.name}:{name}".encode(),
            1,
            self.md.guid.encode(),
            None,
            byref(self.cb),
            0,
            int(logging),
        )

    def messages(self, instance: str, status: int | None = None) -> list[str]:
        full = f"{self.name}:{instance}"
        return [m for (i, s, _, m) in _LOG if i == full and (status is None or s == status)]

    def init(self, c, start: float):
        assert self.fmi2SetupExperiment(c, 0, 0.0, start, 0, 0.0) == OK
        assert self.fmi2EnterInitializationMode(c) == OK
        assert self.fmi2ExitInitializationMode(c) == OK


def test_logging_through_fmpys_logger_proxy(controller_fmu, tmp_path):
    """loggingOn and fmi2SetDebugLogging categories as the FMU declares them, every
    message with its instance name and category, and text full of printf directives
    arriving verbatim through FMPy's formatting proxy (the FMU never passes a message
    as the format string)."""
    lib = Lib("BpvController", tmp_path)
    t0, _, h = interface.experiment("controller")
    categories = {c.name for c in lib.md.logCategories}
    assert {"logEvents", "logAll"} <= categories
    quiet = lib.instantiate("quiet", logging=False)
    lib.init(quiet, t0)
    assert lib.fmi2DoStep(quiet, t0, h, 1) == OK
    assert lib.messages("quiet") == [], "loggingOn = false: only errors"
    assert lib.fmi2DoStep(quiet, t0, h, 1) == ERROR
    assert len(lib.messages("quiet", ERROR)) == 1, "errors are always reported"

    c = lib.instantiate("cats", logging=False)
    assert lib.fmi2SetDebugLogging(c, 1, 1, (c_char_p * 1)(b"logEvents")) == OK
    lib.init(c, t0)
    assert any("initialization complete" in m for m in lib.messages("cats", OK))
    n = len(lib.messages("cats"))
    assert lib.fmi2DoStep(c, t0, h, 1) == OK
    assert len(lib.messages("cats")) == n, "logEvents alone does not trace steps"
    assert lib.fmi2SetDebugLogging(c, 1, 1, (c_char_p * 1)(b"logAll")) == OK
    assert lib.fmi2DoStep(c, t0 + h, h, 1) == OK
    assert any(
        cat == "logAll" and f"fmi2DoStep(t = {t0 + h:g}" in m
        for (i, _, cat, m) in _LOG
        if i == f"{lib.name}:cats"
    )
    # An undeclared category: fmi2Warning naming it verbatim, the known ones applied.
    assert lib.fmi2SetDebugLogging(c, 1, 1, (c_char_p * 1)(b"%s%n%x%p")) == WARNING
    assert 'unknown log category "%s%n%x%p"' in lib.messages("cats", WARNING)[-1]
    assert lib.fmi2SetDebugLogging(c, 1, 1, (c_char_p * 1)(None)) == ERROR
    assert all(cat in categories for (i, _, cat, _) in _LOG if i.startswith(lib.name))
    assert all(i != "(NULL)" for (i, _, _, _) in _LOG)
    for x in (quiet, c):
        lib.fmi2FreeInstance(x)


# --------------------------------------------------------------------------- FMU state


def _slave(file: Path, name: str, tmp: Path) -> FMU2Slave:
    md = read_model_description(str(file))
    d = extract(str(file), unzipdir=str(tmp))
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=d,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    fmu.instantiate(loggingOn=False)
    fmu.md = md
    return fmu


def _continue(fmu: FMU2Slave, t: float, n: int, h: float) -> list[str]:
    """n steps of h from t with a varying input; every Real output as hex, each step."""
    outs = [v for v in fmu.md.modelVariables if v.causality == "output" and v.type == "Real"]
    inp = next(v for v in fmu.md.modelVariables if v.causality == "input" and v.type == "Real")
    rows = []
    for k in range(n):
        fmu.setReal([inp.valueReference], [float(k % 5) - 2.0])
        fmu.doStep(t + k * h, h)
        rows.append(",".join(float(x).hex() for x in fmu.getReal([v.valueReference for v in outs])))
    return rows


def _worker(fmu_path: str, blob_path: str, t: float, n: int, h: float) -> None:
    """In a fresh process: restore the blob into a new instance and continue."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        fmu = _slave(Path(fmu_path), "restored", Path(tmp))
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        state = fmu.deSerializeFMUstate(Path(blob_path).read_bytes())
        fmu.setFMUstate(state)
        fmu.freeFMUstate(state)
        print(json.dumps(_continue(fmu, t, n, h)))
        fmu.terminate()
        fmu.freeInstance()


@pytest.mark.parametrize("fmu", ["plant", "controller"])
def test_fmu_state_round_trip_and_restore_in_a_fresh_process(
    fmu, plant_fmu, controller_fmu, tmp_path
):
    path = {"plant": plant_fmu, "controller": controller_fmu}[fmu]
    t0, _, natural = interface.experiment(fmu)
    h = 5 * natural  # several plant substeps, or several controller samples, per step
    original = _slave(path, "original", tmp_path / "x")
    original.setupExperiment(startTime=t0)
    original.enterInitializationMode()
    original.exitInitializationMode()
    _continue(original, t0, 200, h)
    t = t0 + 200 * h
    state = original.getFMUstate()
    blob = original.serializeFMUstate(state)
    reference = _continue(original, t, 300, h)
    original.setFMUstate(state)
    assert _continue(original, t, 300, h) == reference, "set state, continue"
    assert original.serializeFMUstate(state) == blob, "a state serializes to the same bytes"
    # In this process, through the bytes, into another instance.
    other = _slave(path, "other", tmp_path / "y")
    restored = other.deSerializeFMUstate(blob)
    other.setFMUstate(restored)
    other.freeFMUstate(restored)
    assert _continue(other, t, 300, h) == reference, "deserialized, continue"
    # In a fresh process.
    (tmp_path / "state.bin").write_bytes(blob)
    out = subprocess.run(
        [
            sys.executable,
            __file__,
            "restore",
            str(path),
            str(tmp_path / "state.bin"),
            repr(t),
            "300",
            repr(h),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout) == reference, "restored in another process, continue"
    original.freeFMUstate(state)
    for x in (original, other):
        x.terminate()
        x.freeInstance()


if __name__ == "__main__":
    # Worker for the fresh-process restore: restore FMU BLOB T N H
    if len(sys.argv) == 7 and sys.argv[1] == "restore":
        _worker(sys.argv[2], sys.argv[3], float(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6]))
    else:
        sys.exit("usage: test_robustness.py restore FMU BLOB T N H")
