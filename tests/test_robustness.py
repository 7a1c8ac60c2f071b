"""Robustness and FMI conformance under abuse, through the packaged shared libraries from
Python (ctypes, with FMPy's logger proxy formatting the variadic messages, and FMPy's
FMU2Slave): call sequences, values, FMU state (also restored in a fresh process), reset,
threads and logging (FMI.md items 13-24; issue 6).

The same properties are checked from Rust in tests/importer/tests/ (c_abi.rs, inprocess.rs,
fuzz_models.rs, endurance.rs, churn.rs, valgrind.rs).
"""

from __future__ import annotations

import ctypes
import json
import math
import struct
import subprocess
import sys
import threading
from ctypes import (POINTER, byref, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p,
                    create_string_buffer)
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2StepFinishedTYPE)
from fmpy.logging import addLoggerProxy

ROOT = Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"
OK, WARNING, DISCARD, ERROR, FATAL = range(5)
T0, T1 = 28800.0, 64800.0
STATES = ("Instantiated", "InitializationMode", "StepComplete", "Terminated", "Error")

# --------------------------------------------------------------------------- raw access

_SIGNATURES = {
    "fmi2GetTypesPlatform": ([], c_char_p),
    "fmi2GetVersion": ([], c_char_p),
    "fmi2SetDebugLogging": ([c_void_p, c_int, c_size_t, POINTER(c_char_p)], c_int),
    "fmi2Instantiate": ([c_char_p, c_int, c_char_p, c_char_p, POINTER(fmi2CallbackFunctions),
                         c_int, c_int], c_void_p),
    "fmi2FreeInstance": ([c_void_p], None),
    "fmi2SetupExperiment": ([c_void_p, c_int, c_double, c_double, c_int, c_double], c_int),
    "fmi2EnterInitializationMode": ([c_void_p], c_int),
    "fmi2ExitInitializationMode": ([c_void_p], c_int),
    "fmi2Terminate": ([c_void_p], c_int),
    "fmi2Reset": ([c_void_p], c_int),
    "fmi2GetReal": ([c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)], c_int),
    "fmi2GetInteger": ([c_void_p, POINTER(c_uint), c_size_t, POINTER(c_int)], c_int),
    "fmi2GetBoolean": ([c_void_p, POINTER(c_uint), c_size_t, POINTER(c_int)], c_int),
    "fmi2GetString": ([c_void_p, POINTER(c_uint), c_size_t, POINTER(c_char_p)], c_int),
    "fmi2SetReal": ([c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)], c_int),
    "fmi2SetInteger": ([c_void_p, POINTER(c_uint), c_size_t, POINTER(c_int)], c_int),
    "fmi2SetBoolean": ([c_void_p, POINTER(c_uint), c_size_t, POINTER(c_int)], c_int),
    "fmi2SetString": ([c_void_p, POINTER(c_uint), c_size_t, POINTER(c_char_p)], c_int),
    "fmi2GetFMUstate": ([c_void_p, POINTER(c_void_p)], c_int),
    "fmi2SetFMUstate": ([c_void_p, c_void_p], c_int),
    "fmi2FreeFMUstate": ([c_void_p, POINTER(c_void_p)], c_int),
    "fmi2SerializedFMUstateSize": ([c_void_p, c_void_p, POINTER(c_size_t)], c_int),
    "fmi2SerializeFMUstate": ([c_void_p, c_void_p, c_char_p, c_size_t], c_int),
    "fmi2DeSerializeFMUstate": ([c_void_p, c_char_p, c_size_t, POINTER(c_void_p)], c_int),
    "fmi2GetDirectionalDerivative": ([c_void_p, POINTER(c_uint), c_size_t, POINTER(c_uint),
                                      c_size_t, POINTER(c_double), POINTER(c_double)], c_int),
    "fmi2SetRealInputDerivatives": ([c_void_p, POINTER(c_uint), c_size_t, POINTER(c_int),
                                     POINTER(c_double)], c_int),
    "fmi2GetRealOutputDerivatives": ([c_void_p, POINTER(c_uint), c_size_t, POINTER(c_int),
                                      POINTER(c_double)], c_int),
    "fmi2DoStep": ([c_void_p, c_double, c_double, c_int], c_int),
    "fmi2CancelStep": ([c_void_p], c_int),
    "fmi2GetStatus": ([c_void_p, c_int, POINTER(c_int)], c_int),
    "fmi2GetRealStatus": ([c_void_p, c_int, POINTER(c_double)], c_int),
    "fmi2GetIntegerStatus": ([c_void_p, c_int, POINTER(c_int)], c_int),
    "fmi2GetBooleanStatus": ([c_void_p, c_int, POINTER(c_int)], c_int),
    "fmi2GetStringStatus": ([c_void_p, c_int, POINTER(c_char_p)], c_int),
}
assert len(_SIGNATURES) == 34


def _u(*xs):
    return (c_uint * len(xs))(*xs)


def _d(*xs):
    return (c_double * len(xs))(*xs)


def _i(*xs):
    return (c_int * len(xs))(*xs)


#: Every message any instance of these tests logged: (instance, status, category, text).
#: One list for both FMUs, because FMPy's C logger proxy (which formats the variadic
#: message, as FMPy does for its own instances) forwards to a single Python logger per
#: process; instance names are unique across the tests.
_LOG: list[tuple[str, int, str, str]] = []
_CB: list = []


def _callbacks() -> fmi2CallbackFunctions:
    if not _CB:
        def logger(env, instance, status, category, message):
            _LOG.append((instance.decode() if instance is not None else "(NULL)", status,
                         category.decode() if category is not None else "(NULL)",
                         message.decode(errors="replace")))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(0)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(0)
        cb.stepFinished = fmi2StepFinishedTYPE(0)
        _CB.extend([cb, cb.logger, logger])      # kept alive for the process
        addLoggerProxy(byref(cb))
    return _CB[0]


class Lib:
    """One FMU's shared library through ctypes; its instances log into `_LOG`."""

    def __init__(self, name: str, tmp: Path):
        self.name = name
        self.path = FMU_DIR / f"{name}.fmu"
        assert self.path.is_file(), f"{self.path} missing: run `cargo run --release -p build-fmu`"
        self.md = read_model_description(str(self.path))
        self.guid = self.md.guid
        self.dir = Path(extract(str(self.path), unzipdir=str(tmp / name)))
        self.dll = ctypes.CDLL(str(self.dir / "binaries" / "linux64" / f"{name}.so"))
        for fn, (args, res) in _SIGNATURES.items():
            f = getattr(self.dll, fn)
            f.argtypes, f.restype = args, res
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.log = _LOG
        self.cb = _callbacks()

    def __getattr__(self, fn):
        return getattr(self.dll, fn)

    def vr(self, name: str) -> int:
        return self.vars[name].valueReference

    def instantiate(self, name: str, logging: bool = True):
        """An instance named `<model>:<name>` (unique in the shared log)."""
        return self.fmi2Instantiate(f"{self.name}:{name}".encode(), 1, self.guid.encode(), None,
                                    byref(self.cb), 0, int(logging))

    def messages(self, instance: str, status: int | None = None, raw: bool = False) -> list[str]:
        """What instance `name` of `instantiate` (or, raw, any instance name) logged."""
        full = instance if raw else f"{self.name}:{instance}"
        return [m for (i, s, _, m) in self.log if i == full and (status is None or s == status)]

    def init(self, c, start=T0, stop=T1):
        assert self.fmi2SetupExperiment(c, 0, 0.0, start, int(stop is not None), stop or 0.0) == OK
        assert self.fmi2EnterInitializationMode(c) == OK
        assert self.fmi2ExitInitializationMode(c) == OK

    def get_real(self, c, names):
        vrs = _u(*[self.vr(n) for n in names])
        out = (c_double * len(names))()
        status = self.fmi2GetReal(c, vrs, len(names), out)
        return status, list(out)

    def set_real(self, c, values: dict):
        vrs = _u(*[self.vr(n) for n in values])
        return self.fmi2SetReal(c, vrs, len(values), _d(*values.values()))

    def set_integer(self, c, values: dict):
        vrs = _u(*[self.vr(n) for n in values])
        return self.fmi2SetInteger(c, vrs, len(values), _i(*values.values()))

    def real_outputs(self):
        return [v.name for v in self.md.modelVariables
                if v.causality == "output" and v.type == "Real"]

    def get_state(self, c):
        s = c_void_p()
        assert self.fmi2GetFMUstate(c, byref(s)) == OK
        return s

    def serialize(self, c, s) -> bytes:
        n = c_size_t()
        assert self.fmi2SerializedFMUstateSize(c, s, byref(n)) == OK
        buf = create_string_buffer(n.value)
        assert self.fmi2SerializeFMUstate(c, s, buf, n.value) == OK
        return buf.raw

    def deserialize(self, c, blob: bytes):
        s = c_void_p()
        status = self.fmi2DeSerializeFMUstate(c, blob, len(blob), byref(s))
        return status, s


@pytest.fixture(scope="module")
def libs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("robustness")
    return {"plant": Lib("BpvPlant", tmp), "controller": Lib("BpvController", tmp)}


@pytest.fixture(params=["plant", "controller"])
def lib(request, libs):
    return libs[request.param]


#: An output, an input, an Integer and Boolean variables to use in the calls.
USE = {
    "BpvPlant": ("beta", "u_cmd", "site.day_of_year", ("at_limit", "mech.start_aligned")),
    "BpvController": ("u_cmd", "I_av", "mode", ()),
}

# --------------------------------------------------------------------------- call sequences

#: Every function whose legality depends on the state -> the states it is legal in (the
#: FMI 2.0 co-simulation table, standard section 4.2.4, as this project implements it).
GETS = {"InitializationMode", "StepComplete", "Terminated", "Error"}
SETS = {"Instantiated", "InitializationMode", "StepComplete"}
STATE_FNS = {"Instantiated", "InitializationMode", "StepComplete", "Terminated"}
STATUS = {"StepComplete", "Terminated"}
TABLE = {
    "fmi2SetDebugLogging": set(STATES),
    "fmi2SetupExperiment": {"Instantiated"},
    "fmi2EnterInitializationMode": {"Instantiated"},
    "fmi2ExitInitializationMode": {"InitializationMode"},
    "fmi2Terminate": {"StepComplete"},
    "fmi2GetReal": GETS, "fmi2GetInteger": GETS, "fmi2GetBoolean": GETS, "fmi2GetString": GETS,
    "fmi2SetReal": SETS, "fmi2SetInteger": SETS, "fmi2SetBoolean": SETS, "fmi2SetString": SETS,
    "fmi2GetFMUstate": STATE_FNS, "fmi2SetFMUstate": STATE_FNS | {"Error"},
    "fmi2FreeFMUstate": set(STATES),
    "fmi2SerializedFMUstateSize": STATE_FNS, "fmi2SerializeFMUstate": STATE_FNS,
    "fmi2DeSerializeFMUstate": STATE_FNS,
    "fmi2GetDirectionalDerivative": {"InitializationMode", "StepComplete", "Terminated"},
    "fmi2SetRealInputDerivatives": SETS,
    "fmi2GetRealOutputDerivatives": STATUS,
    "fmi2DoStep": {"StepComplete"},
    "fmi2CancelStep": set(),
    "fmi2GetStatus": STATUS, "fmi2GetRealStatus": STATUS, "fmi2GetIntegerStatus": STATUS,
    "fmi2GetBooleanStatus": STATUS, "fmi2GetStringStatus": STATUS,
}
#: Legal but refused: capabilities declared false.
NOT_PROVIDED = {"fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives",
                "fmi2GetRealOutputDerivatives", "fmi2CancelStep"}
#: Legal, but of status kinds that synchronous steps lack: fmi2Discard, instance usable.
UNANSWERABLE = {"fmi2GetIntegerStatus", "fmi2GetStringStatus"}
assert len(TABLE) == 29 and set(TABLE) | {"fmi2GetTypesPlatform", "fmi2GetVersion",
                                          "fmi2Instantiate", "fmi2FreeInstance",
                                          "fmi2Reset"} == set(_SIGNATURES)


def call(lib: Lib, fn: str, c, aux, own=None):
    """Call `fn` on `c` with valid arguments. A state passed to `c` is `own`, one `c`
    handed out (states belong to their instance); blobs come from `aux`, an instance
    of the same FMU in StepComplete. What `c` creates is freed through `c` or with it."""
    out, inp, integer, booleans = USE[lib.name]
    vo, vi, vn = _u(lib.vr(out)), _u(lib.vr(inp)), _u(lib.vr(integer))
    vb = _u(*[lib.vr(b) for b in booleans])
    f = getattr(lib, fn)
    if fn == "fmi2SetDebugLogging":
        return f(c, 1, 0, None)
    if fn == "fmi2SetupExperiment":
        return f(c, 0, 0.0, T0, 1, T1)
    if fn in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate",
              "fmi2CancelStep"):
        return f(c)
    if fn == "fmi2GetReal":
        return f(c, vo, 1, (c_double * 1)())
    if fn == "fmi2GetInteger":
        return f(c, vn, 1, (c_int * 1)())
    if fn == "fmi2GetBoolean":
        return f(c, vb, len(booleans), (c_int * max(1, len(booleans)))())
    if fn in ("fmi2GetString", "fmi2SetString", "fmi2SetInteger", "fmi2SetBoolean"):
        return f(c, None, 0, None)
    if fn == "fmi2SetReal":
        return f(c, vi, 1, _d(0.0))
    if fn == "fmi2GetFMUstate":
        s = c_void_p()
        status = f(c, byref(s))
        if s.value:
            assert lib.fmi2FreeFMUstate(c, byref(s)) == OK
        return status
    if fn in ("fmi2SetFMUstate", "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize",
              "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate"):
        aux_state = lib.get_state(aux)
        blob = lib.serialize(aux, aux_state)
        assert lib.fmi2FreeFMUstate(aux, byref(aux_state)) == OK
        s = c_void_p(own.value if own is not None else None)
        if fn == "fmi2SetFMUstate":
            status = f(c, s)
        elif fn == "fmi2FreeFMUstate":
            status = f(c, byref(s))
            assert own is None or (status == OK) == (not s.value), "freed iff OK"
        elif fn == "fmi2SerializedFMUstateSize":
            n = c_size_t()
            status = f(c, s, byref(n))
            assert status != OK or n.value > 0
        elif fn == "fmi2SerializeFMUstate":
            n = c_size_t()
            lib.fmi2SerializedFMUstateSize(c, s, byref(n))
            buf = create_string_buffer(max(n.value, 1))
            status = f(c, s, buf, max(n.value, 1))
        else:
            d = c_void_p()
            status = f(c, blob, len(blob), byref(d))
            assert (status == OK) == bool(d.value)
            if d.value:
                assert lib.fmi2FreeFMUstate(c, byref(d)) == OK
        return status
    if fn == "fmi2GetDirectionalDerivative":
        return f(c, vo, 1, vi, 1, _d(1.0), (c_double * 1)())
    if fn == "fmi2SetRealInputDerivatives":
        return f(c, vi, 1, _i(1), _d(0.0))
    if fn == "fmi2GetRealOutputDerivatives":
        return f(c, vo, 1, _i(1), (c_double * 1)())
    if fn == "fmi2DoStep":
        return f(c, T0, 1.0, 1)
    if fn in ("fmi2GetStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus"):
        kind = 3 if fn == "fmi2GetBooleanStatus" else 0
        return f(c, kind, byref(c_int()))
    if fn == "fmi2GetRealStatus":
        return f(c, 2, byref(c_double()))
    if fn == "fmi2GetStringStatus":
        return f(c, 1, byref(c_char_p()))
    raise AssertionError(fn)


def drive(lib: Lib, c, state: str):
    if state in ("InitializationMode", "StepComplete", "Terminated"):
        assert lib.fmi2SetupExperiment(c, 0, 0.0, T0, 1, T1) == OK
        assert lib.fmi2EnterInitializationMode(c) == OK
    if state in ("StepComplete", "Terminated"):
        assert lib.fmi2ExitInitializationMode(c) == OK
    if state == "Terminated":
        assert lib.fmi2DoStep(c, T0, 1.0, 1) == OK
        assert lib.fmi2Terminate(c) == OK
    if state == "Error":
        assert lib.fmi2DoStep(c, T0, 1.0, 1) == ERROR


def test_every_function_in_every_state(lib):
    """Illegal: fmi2Error and a log line naming the function and the state; legal:
    fmi2OK (or a refusal with a reason for what is not provided). After an error the
    instance is unusable but answers fmi2Reset and runs again; a bystander instance
    steps on, equal bit for bit to a twin that saw no abuse."""
    aux, bystander, twin = (lib.instantiate(n) for n in ("aux", "bystander", "twin"))
    for c in (aux, bystander, twin):
        lib.init(c)
    outs = lib.real_outputs()
    t = T0
    refused = 0
    for state in STATES:
        for fn, legal_in in TABLE.items():
            name = f"{state}-{fn}"
            c = lib.instantiate(name)
            assert c, name
            own = lib.get_state(c)     # taken before `c` is driven anywhere
            drive(lib, c, state)
            n0 = len(lib.messages(name))
            status = call(lib, fn, c, aux, own)
            new = [(s, m) for (i, s, _, m) in lib.log if i == f"{lib.name}:{name}"][n0:]
            errors = [m for (s, m) in new if s == ERROR]
            if state not in legal_in:
                assert status == ERROR, name
                assert any(fn in m and f"illegal call sequence: not allowed in state {state}" in m
                           for m in errors), (name, errors)
                refused += 1
            elif fn in NOT_PROVIDED:
                assert status == ERROR, name
                assert any(fn in m and "illegal" not in m for m in errors), (name, errors)
            elif fn in UNANSWERABLE:
                assert status == DISCARD and not errors, (name, errors)
                t_last = c_double()
                assert lib.fmi2GetRealStatus(c, 2, byref(t_last)) == OK, f"{name}: usable after a discard"
            else:
                assert status == OK and not errors, (name, errors)
            if status == ERROR:
                assert lib.fmi2DoStep(c, T0, 1.0, 1) == ERROR, f"{name}: usable after an error"
            assert lib.fmi2Reset(c) == OK, name
            lib.init(c)
            assert lib.fmi2DoStep(c, T0, 1.0, 1) == OK, name
            lib.fmi2FreeInstance(c)
            assert lib.fmi2DoStep(bystander, t, 1.0, 1) == OK
            assert lib.fmi2DoStep(twin, t, 1.0, 1) == OK
            t += 1.0
            assert lib.get_real(bystander, outs) == lib.get_real(twin, outs)
    assert refused == 63, refused      # 5 states x 29 functions: 63 illegal combinations
    assert not lib.messages("bystander", ERROR)
    for c in (aux, bystander, twin):
        lib.fmi2FreeInstance(c)


def test_null_and_foreign_pointers(libs):
    plant, ctrl = libs["plant"], libs["controller"]
    aux = plant.instantiate("fp-aux")
    plant.init(aux)
    victim = ctrl.instantiate("fp-victim")
    ctrl.init(victim)
    twin = ctrl.instantiate("fp-twin")
    ctrl.init(twin)
    for fn in TABLE:
        assert call(plant, fn, None, aux) == ERROR, fn
        # The controller's instance handed to the plant's library.
        assert call(plant, fn, victim, aux) == ERROR, fn
    plant.fmi2FreeInstance(None)
    plant.fmi2FreeInstance(victim)                 # refused: not a plant instance
    assert plant.fmi2Reset(victim) == ERROR
    assert not ctrl.messages("fp-victim", ERROR)
    for k in range(5):
        assert ctrl.fmi2DoStep(victim, T0 + k, 1.0, 1) == OK
        assert ctrl.fmi2DoStep(twin, T0 + k, 1.0, 1) == OK
    outs = ctrl.real_outputs()
    assert ctrl.get_real(victim, outs) == ctrl.get_real(twin, outs)
    # A controller state handed to the plant.
    s = ctrl.get_state(victim)
    assert plant.fmi2SetFMUstate(aux, s) == ERROR
    assert any("not a state of this instance" in m for m in plant.messages("fp-aux", ERROR))
    assert ctrl.fmi2FreeFMUstate(victim, byref(s)) == OK and not s.value
    for c, lib in ((aux, plant), (victim, ctrl), (twin, ctrl)):
        lib.fmi2FreeInstance(c)


def test_instantiate_refusals_are_logged(lib):
    cases = [("wrong-guid", 1, "{00000000-0000-0000-0000-000000000000}", "does not match"),
             ("model-exchange", 0, None, "co-simulation"),
             ("", 1, None, "instanceName is NULL or empty")]
    for name, kind, guid, needle in cases:
        name = f"{lib.name}:{name}" if name else ""
        n0 = len(lib.log)
        c = lib.fmi2Instantiate(name.encode(), kind, (guid or lib.guid).encode(), None,
                                byref(lib.cb), 0, 1)
        assert c is None, needle
        assert any(i == name and s == ERROR and needle in m
                   for (i, s, _, m) in lib.log[n0:]), (needle, lib.log[n0:])
    assert lib.fmi2Instantiate(None, 1, lib.guid.encode(), None, byref(lib.cb), 0, 1) is None
    assert lib.fmi2Instantiate(b"x", 1, None, None, byref(lib.cb), 0, 1) is None
    assert lib.fmi2Instantiate(b"x", 1, lib.guid.encode(), None, None, 0, 1) is None
    c = lib.fmi2Instantiate(b"uri", 1, lib.guid.encode(), b"file:///tmp/a%20b/resources",
                            byref(lib.cb), 0, 1)
    assert c
    lib.fmi2FreeInstance(c)
    assert lib.fmi2GetVersion() == b"2.0" and lib.fmi2GetTypesPlatform() == b"default"


# --------------------------------------------------------------------------- values

def _bad_reals(v):
    bad = [math.nan, math.inf, -math.inf]
    if v.min is not None and math.isfinite(float(v.min)):
        bad.append(float(v.min) - 1.0)
    if v.max is not None and math.isfinite(float(v.max)):
        bad.append(float(v.max) + 1.0)
    return bad


def _fmt(x: float) -> str:
    """How the FMU writes a value in its messages (Rust's Display for f64)."""
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return repr(x).removesuffix(".0")


def test_bad_values_are_refused_and_nothing_is_half_applied(lib):
    """NaN, ±inf and values outside the declared min/max, for every settable Real, in
    every state that may set it; items outside an enumeration; each refused with a
    message naming the instance, the variable and the value, and the valid input set in
    the same call is not applied."""
    _, witness, _, _ = USE[lib.name]
    w = lib.vars[witness]
    w0 = float(w.start)
    refused = 0
    for v in lib.md.modelVariables:
        if v.causality not in ("parameter", "input") or v.name == witness:
            continue
        states = ["Instantiated", "InitializationMode"]
        if v.causality == "input" or v.variability == "tunable":
            states.append("StepComplete")
        for state in states:
            if v.type == "Real":
                attempts = [("fmi2SetReal", x) for x in _bad_reals(v)]
            elif v.type == "Enumeration":
                items = len(v.declaredType.items)
                attempts = [("fmi2SetInteger", x) for x in (0, items + 1, -2**31)]
            elif v.type == "Integer" and v.max is not None:
                attempts = [("fmi2SetInteger", int(v.max) + 1)]
            else:
                attempts = []
            for fn, x in attempts:
                name = f"bad-{v.name}-{state}-{x}"
                c = lib.instantiate(name)
                drive(lib, c, state)
                if fn == "fmi2SetReal":
                    status = lib.fmi2SetReal(c, _u(w.valueReference, v.valueReference), 2,
                                             _d(w0 + 0.5, x))
                else:
                    assert lib.set_real(c, {witness: w0 + 0.5}) == OK
                    assert lib.fmi2Reset(c) == OK
                    drive(lib, c, state)
                    status = lib.fmi2SetInteger(c, _u(v.valueReference), 1, _i(x))
                assert status == ERROR, name
                msgs = lib.messages(name, ERROR)
                assert any(fn in m and v.name in m and _fmt(x) in m for m in msgs), (name, msgs)
                # fmi2GetReal is allowed in the error state: the witness kept its value.
                assert lib.get_real(c, [witness]) == (OK, [w0]), name
                lib.fmi2FreeInstance(c)
                refused += 1
    assert refused > (150 if lib.name == "BpvPlant" else 40), refused


def test_wrong_types_unknown_references_and_read_only_variables(lib):
    c = lib.instantiate("types")
    out, inp, integer, _ = USE[lib.name]

    def refused(status, *needles):
        assert status == ERROR
        last = lib.messages("types", ERROR)[-1]
        assert all(n in last for n in needles), (needles, last)
        assert lib.fmi2Reset(c) == OK
        drive(lib, c, "InitializationMode")

    drive(lib, c, "InitializationMode")
    vr_in, vr_out, vr_int = lib.vr(inp), lib.vr(out), lib.vr(integer)
    refused(lib.fmi2SetInteger(c, _u(vr_in), 1, _i(1)), inp, "not an Integer")
    refused(lib.fmi2SetBoolean(c, _u(vr_in), 1, _i(1)), inp, "not a Boolean")
    refused(lib.fmi2SetReal(c, _u(vr_int), 1, _d(1.0)), integer)
    refused(lib.fmi2GetInteger(c, _u(vr_out), 1, (c_int * 1)()), out, "is not a Integer")
    refused(lib.fmi2GetReal(c, _u(vr_int), 1, (c_double * 1)()), integer, "is not a Real")
    refused(lib.fmi2GetString(c, _u(vr_out), 1, (c_char_p * 1)()), "not a String")
    refused(lib.fmi2SetString(c, _u(vr_in), 1, (c_char_p * 1)(b"x")), "not a String")
    for vr in (0, 9999, 2**32 - 1):
        refused(lib.fmi2SetReal(c, _u(vr), 1, _d(1.0)), f"unknown value reference {vr}")
        refused(lib.fmi2GetReal(c, _u(vr), 1, (c_double * 1)()), f"unknown value reference {vr}")
    refused(lib.fmi2SetReal(c, _u(vr_out), 1, _d(1.0)), out, "cannot be set")
    # Fixed parameters after initialization; tunable ones are accepted.
    assert lib.fmi2ExitInitializationMode(c) == OK
    for v in lib.md.modelVariables:
        if v.causality == "parameter" and v.type == "Real":
            status = lib.set_real(c, {v.name: float(v.start)})
            if v.variability == "tunable":
                assert status == OK, v.name
            else:
                assert status == ERROR, v.name
                assert "fixed parameter" in lib.messages("types", ERROR)[-1]
                assert lib.fmi2Reset(c) == OK
                lib.init(c)
    lib.fmi2FreeInstance(c)


def test_absurd_plant_inputs(libs):
    plant = libs["plant"]
    c = plant.instantiate("absurd")
    plant.init(c)
    for name, x in (("u_cmd", 1e9), ("tau_ext", 1e12), ("bio_scale", -1.0)):
        assert plant.set_real(c, {name: x}) == ERROR, name
        assert any(name in m and _fmt(x) in m for m in plant.messages("absurd", ERROR))
        assert plant.fmi2Reset(c) == OK
        plant.init(c)
    # External DNI of -5 W/m2 reads as none at all.
    assert plant.fmi2Reset(c) == OK
    assert plant.set_integer(c, {"sky.source": 2}) == OK
    plant.init(c, start=43200.0)
    assert plant.set_real(c, {"dni_in": -5.0}) == OK
    outs = plant.real_outputs()
    for k in range(20):
        assert plant.fmi2DoStep(c, 43200.0 + k, 1.0, 1) == OK
        status, y = plant.get_real(c, outs)
        assert status == OK and all(map(math.isfinite, y))
        assert dict(zip(outs, y))["dni"] == 0.0 and dict(zip(outs, y))["I_av"] == 0.0
    plant.fmi2FreeInstance(c)


@pytest.mark.parametrize("fmu, values, names", [
    ("plant", {"array.P": 40.0, "linkage.stroke": 700.0, "mech.tau_s": 10.0, "mech.h": 50.0,
               "sensor.noise_stop": 0.0}, ["array.P", "linkage.stroke", "mech.tau_s", "mech.h",
                                            "sensor.noise_stop"]),
    ("controller", {"Ts": 0.0, "omega_max": 0.0, "beta_min": 10.0, "beta_max": -10.0},
     ["Ts", "omega_max", "beta_min"]),
])
def test_inconsistent_parameters_are_all_reported(libs, fmu, values, names):
    lib = libs[fmu]
    c = lib.instantiate(f"inconsistent-{fmu}")
    assert lib.fmi2SetupExperiment(c, 0, 0.0, T0, 0, 0.0) == OK
    assert lib.set_real(c, values) == OK          # each within its declared bounds
    assert lib.fmi2EnterInitializationMode(c) == OK
    status, y = lib.get_real(c, lib.real_outputs())
    assert status == OK and all(map(math.isfinite, y)), "outputs during initialization"
    assert lib.fmi2ExitInitializationMode(c) == ERROR
    msgs = lib.messages(f"inconsistent-{fmu}", ERROR)
    for n in names:
        assert any(f"invalid parameter {n} = " in m for m in msgs), (n, msgs)
    assert any(f"{len(names)} invalid parameter value(s)" in m for m in msgs), msgs
    lib.fmi2FreeInstance(c)


# --------------------------------------------------------------------------- logging

def test_logging_honours_logging_on_and_categories(libs):
    lib = libs["controller"]
    quiet = lib.instantiate("quiet", logging=False)
    lib.init(quiet)
    assert lib.fmi2DoStep(quiet, T0, 1.0, 1) == OK
    assert lib.messages("quiet") == [], "loggingOn = false: only errors"
    assert lib.fmi2DoStep(quiet, T0, 1.0, 1) == ERROR
    assert len(lib.messages("quiet", ERROR)) == 1, "errors are always reported"

    c = lib.instantiate("cats", logging=False)
    cats = (c_char_p * 1)(b"logEvents")
    assert lib.fmi2SetDebugLogging(c, 1, 1, cats) == OK
    lib.init(c)
    assert any("initialization complete" in m for m in lib.messages("cats", OK))
    n = len(lib.messages("cats"))
    assert lib.fmi2DoStep(c, T0, 1.0, 1) == OK
    assert len(lib.messages("cats")) == n, "logEvents alone does not trace steps"
    assert lib.fmi2SetDebugLogging(c, 1, 1, (c_char_p * 1)(b"logAll")) == OK
    assert lib.fmi2DoStep(c, T0 + 1, 1.0, 1) == OK
    assert any(cat == "logAll" and "fmi2DoStep(t = 28801" in m
               for (i, _, cat, m) in lib.log if i == f"{lib.name}:cats")
    # An unknown category is a warning; its name, full of printf directives, arrives
    # verbatim (the message is never used as a format string).
    assert lib.fmi2SetDebugLogging(c, 1, 1, (c_char_p * 1)(b"%s%n%x%p")) == WARNING
    assert 'unknown log category "%s%n%x%p"' in lib.messages("cats", WARNING)[-1]
    assert lib.fmi2SetDebugLogging(c, 1, 1, (c_char_p * 1)(None)) == ERROR
    assert all(cat not in ("", "(NULL)") for (_, _, cat, _) in lib.log)
    assert all(i != "(NULL)" for (i, _, _, _) in lib.log)
    for x in (quiet, c):
        lib.fmi2FreeInstance(x)


# --------------------------------------------------------------------------- FMU state

def _slave(file: Path, name: str, tmp: Path) -> FMU2Slave:
    md = read_model_description(str(file))
    d = extract(str(file), unzipdir=str(tmp))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName=name)
    fmu.instantiate(loggingOn=False)
    fmu.md = md
    return fmu


def _vrs(fmu, names):
    by = {v.name: v.valueReference for v in fmu.md.modelVariables}
    return [by[n] for n in names]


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


@pytest.mark.parametrize("name", ["BpvPlant", "BpvController"])
def test_fmu_state_round_trip_and_restore_in_a_fresh_process(name, tmp_path):
    fmu = _slave(FMU_DIR / f"{name}.fmu", "original", tmp_path / "x")
    fmu.setupExperiment(startTime=T0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    h = 0.5 if name == "BpvPlant" else 1.0
    _continue(fmu, T0, 200, h)
    t = T0 + 200 * h
    state = fmu.getFMUstate()
    blob = fmu.serializeFMUstate(state)
    reference = _continue(fmu, t, 300, h)
    fmu.setFMUstate(state)
    assert _continue(fmu, t, 300, h) == reference, "set state, continue"
    assert fmu.serializeFMUstate(state) == blob, "a state serializes to the same bytes"
    # In this process, through the bytes, into another instance.
    other = _slave(FMU_DIR / f"{name}.fmu", "other", tmp_path / "y")
    restored = other.deSerializeFMUstate(blob)
    other.setFMUstate(restored)
    other.freeFMUstate(restored)
    assert _continue(other, t, 300, h) == reference, "deserialized, continue"
    # In a fresh process.
    (tmp_path / "state.bin").write_bytes(blob)
    out = subprocess.run([sys.executable, __file__, "restore", str(FMU_DIR / f"{name}.fmu"),
                          str(tmp_path / "state.bin"), repr(t), "300", repr(h)],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout) == reference, "restored in another process, continue"
    fmu.freeFMUstate(state)
    for x in (fmu, other):
        x.terminate()
        x.freeInstance()


def test_corrupted_truncated_and_foreign_blobs_are_refused(libs):
    plant, ctrl = libs["plant"], libs["controller"]
    p = plant.instantiate("blobs")
    plant.init(p)
    k = ctrl.instantiate("blobs-ctrl")
    ctrl.init(k)
    s = plant.get_state(p)
    blob = plant.serialize(p, s)
    ks = ctrl.get_state(k)
    foreign = ctrl.serialize(k, ks)
    # The frame: magic, format version, GUID, payload, checksum (fmu-export codec.rs).
    assert blob[:8] == b"BPVFMUS\0"
    (version, n) = struct.unpack_from("<II", blob, 8)
    assert version >= 1 and blob[16:16 + n].decode() == plant.guid
    cases = [("belongs to another FMU", foreign),
             ("truncated", blob[:-1]), ("truncated", blob[:9]), ("truncated", b""),
             ("trailing", blob + b"\0"),
             ("bad magic", b"XXXXXXXX" + blob[8:]),
             ("format version", blob[:8] + struct.pack("<I", version + 1) + blob[12:])]
    for i in (len(blob) // 3, len(blob) // 2, len(blob) - 9):
        damaged = bytearray(blob)
        damaged[i] ^= 0x01
        cases.append(("checksum", bytes(damaged)))
    for needle, bad in cases:
        status, st = plant.deserialize(p, bad)
        assert (status, st.value) == (ERROR, None), needle
        last = plant.messages("blobs", ERROR)[-1]
        assert "fmi2DeSerializeFMUstate" in last and needle in last, (needle, last)
        assert plant.fmi2Reset(p) == OK
        plant.init(p)
    status, st = plant.deserialize(p, blob)
    assert status == OK and st.value
    for lib, c, x in ((plant, p, st), (plant, p, s), (ctrl, k, ks)):
        assert lib.fmi2FreeFMUstate(c, byref(x)) == OK
    plant.fmi2FreeInstance(p)
    ctrl.fmi2FreeInstance(k)


# --------------------------------------------------------------------------- reset, threads

def _coupled(plant: Lib, ctrl: Lib, p, c, start: float, n: int, tweak: bool) -> np.ndarray:
    """Gauss-Seidel at 1 s through ctypes; every plant and controller Real output after
    every step."""
    for lib, x in ((plant, p), (ctrl, c)):
        assert lib.fmi2SetupExperiment(x, 0, 0.0, start, 1, start + n) == OK
    if tweak:
        assert plant.set_real(p, {"array.P": 75.0, "sensor.noise_sigma": 20.0}) == OK
        assert ctrl.set_real(c, {"K_p": 2.0, "I_sat": 350.0}) == OK
    for lib, x in ((plant, p), (ctrl, c)):
        assert lib.fmi2EnterInitializationMode(x) == OK
        assert lib.fmi2ExitInitializationMode(x) == OK
    pv = _u(*[plant.vr(k) for k in ("I_av", "beta", "sun_zenith")])
    cv = _u(*[ctrl.vr(k) for k in ("I_av", "beta", "sun_zenith")])
    pu, cu = _u(plant.vr("u_cmd")), _u(ctrl.vr("u_cmd"))
    po, co = plant.real_outputs(), ctrl.real_outputs()
    po_vr, co_vr = _u(*[plant.vr(k) for k in po]), _u(*[ctrl.vr(k) for k in co])
    y, u = (c_double * 3)(), (c_double * 1)()
    ybuf, cbuf = (c_double * len(po))(), (c_double * len(co))()
    rows = np.empty((n, len(po) + len(co)))
    for i in range(n):
        t = start + i
        s = (plant.fmi2GetReal(p, pv, 3, y) | ctrl.fmi2SetReal(c, cv, 3, y)
             | ctrl.fmi2DoStep(c, t, 1.0, 1) | ctrl.fmi2GetReal(c, cu, 1, u)
             | plant.fmi2SetReal(p, pu, 1, u) | plant.fmi2DoStep(p, t, 1.0, 1)
             | plant.fmi2GetReal(p, po_vr, len(po), ybuf) | ctrl.fmi2GetReal(c, co_vr, len(co), cbuf))
        assert s == OK, t
        rows[i, :len(po)] = ybuf
        rows[i, len(po):] = cbuf
    return rows


def test_reset_then_a_second_run_reproduces_the_first(libs):
    plant, ctrl = libs["plant"], libs["controller"]
    start, n = 41400.0, 3600     # an hour before noon: the controller switches on the way
    fresh_p, fresh_c = plant.instantiate("fresh-p"), ctrl.instantiate("fresh-c")
    fresh = _coupled(plant, ctrl, fresh_p, fresh_c, start, n, tweak=False)
    p, c = plant.instantiate("reset-p"), ctrl.instantiate("reset-c")
    first = _coupled(plant, ctrl, p, c, start, n, tweak=True)
    assert not np.array_equal(first, fresh)
    assert plant.fmi2Reset(p) == OK and ctrl.fmi2Reset(c) == OK
    # Every start value restored: the defaults run equals a fresh instance's, bit for bit.
    second = _coupled(plant, ctrl, p, c, start, n, tweak=False)
    assert second.tobytes() == fresh.tobytes()
    assert plant.fmi2Reset(p) == OK and ctrl.fmi2Reset(c) == OK
    third = _coupled(plant, ctrl, p, c, start, n, tweak=True)
    assert third.tobytes() == first.tobytes()
    for lib, x in ((plant, fresh_p), (ctrl, fresh_c), (plant, p), (ctrl, c)):
        lib.fmi2FreeInstance(x)


def test_many_instances_stepped_from_several_threads_equal_one_alone(libs):
    plant, ctrl = libs["plant"], libs["controller"]
    start, n = 41400.0, 1800
    p, c = plant.instantiate("alone-p", logging=False), ctrl.instantiate("alone-c", logging=False)
    alone = _coupled(plant, ctrl, p, c, start, n, tweak=True).tobytes()
    results: dict[int, bytes] = {}
    errors: list[BaseException] = []

    def work(i: int):
        try:
            # ctypes releases the GIL in foreign calls: the FMUs run truly in parallel.
            pi = plant.instantiate(f"thread{i}-p", logging=False)
            ci = ctrl.instantiate(f"thread{i}-c", logging=False)
            results[i] = _coupled(plant, ctrl, pi, ci, start, n, tweak=True).tobytes()
            plant.fmi2FreeInstance(pi)
            ctrl.fmi2FreeInstance(ci)
        except BaseException as e:   # noqa: BLE001 - re-raised in the main thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(6)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors, errors
    assert len(results) == 6 and all(r == alone for r in results.values())
    plant.fmi2FreeInstance(p)
    ctrl.fmi2FreeInstance(c)


if __name__ == "__main__":
    # Worker for the fresh-process restore: restore FMU BLOB T N H
    if len(sys.argv) == 7 and sys.argv[1] == "restore":
        _worker(sys.argv[2], sys.argv[3], float(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6]))
    else:
        sys.exit("usage: test_robustness.py restore FMU BLOB T N H")
