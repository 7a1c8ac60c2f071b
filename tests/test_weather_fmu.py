"""BpvWeather through FMPy against pvlib (MODEL.md section 11): pvlib's bundled TMY3 file
723170TYA.CSV read by the FMU equals `pvlib.iotools.read_tmy3` at every hour midpoint,
the annual irradiation sums agree to 0.1 %, the header's site comes out as the
calculated parameters, a relative `file` is found in the FMU's resources folder, and a
missing file is fmi2Error naming it."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pvlib
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from ctypes import byref
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                       fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE)
from fmpy.fmi2 import calloc, free
from fmpy.logging import addLoggerProxy
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[1]
WEATHER_FMU = ROOT / "target" / "fmu" / "BpvWeather.fmu"
TMY3 = Path(pvlib.__file__).parent / "data" / "723170TYA.CSV"
HOURS = 8760
OUTPUTS = ["dni", "dhi", "ghi", "t_amb", "wind_speed", "wind_dir"]
PVLIB_COLUMNS = ["dni", "dhi", "ghi", "temp_air", "wind_speed", "wind_direction"]
SITE = ["site.latitude", "site.longitude", "site.utc_offset", "site.elevation"]


@pytest.fixture(scope="module")
def weather_fmu() -> Path:
    if not WEATHER_FMU.is_file():
        pytest.fail(f"{WEATHER_FMU} is missing: run `cargo run --release -p build-fmu`",
                    pytrace=False)
    return WEATHER_FMU


@pytest.fixture(scope="module")
def pvlib_tmy3():
    data, meta = pvlib.iotools.read_tmy3(str(TMY3), map_variables=True)
    assert len(data) == HOURS
    return data[PVLIB_COLUMNS].to_numpy(dtype=float), meta


class Weather:
    """One instance on an extracted copy of the FMU."""

    def __init__(self, fmu: Path, unzipdir: Path, name: str):
        self.md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.dir = extract(str(fmu), unzipdir=str(unzipdir))
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier,
                               instanceName=name)
        # Own callbacks through FMPy's C logger proxy (which formats the variadic call):
        # the messages are collected here, whatever another test did to the default ones.
        self.messages: list[str] = []

        def logger(env, instance, status, category, message):
            self.messages.append(message.decode(errors="replace"))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(cb))
        self._keep = (cb, logger)
        self.slave.instantiate(callbacks=cb, loggingOn=True)

    def init(self, file: str, fmt: int = 0, start: float = 0.0):
        self.slave.setupExperiment(startTime=start)
        self.slave.enterInitializationMode()
        self.slave.setString([self.vr["file"]], [file])
        self.slave.setInteger([self.vr["format"]], [fmt])
        self.slave.exitInitializationMode()

    def get(self, names: list[str]) -> list[float]:
        return self.slave.getReal([self.vr[n] for n in names])

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()


def test_fmpy_validation_is_clean(weather_fmu):
    assert validate_fmu(str(weather_fmu)) == []
    md = read_model_description(str(weather_fmu))
    kinds = {v.name: (v.type, v.causality) for v in md.modelVariables}
    assert kinds["file"] == ("String", "parameter")
    assert kinds["format"] == ("Integer", "parameter")
    assert all(kinds[s] == ("Real", "calculatedParameter") for s in SITE)
    assert all(kinds[o] == ("Real", "output") for o in OUTPUTS)
    de = md.defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, 31536000.0, 60.0)


def test_every_midpoint_equals_pvlib_and_annual_sums_agree(weather_fmu, pvlib_tmy3, tmp_path):
    expected, meta = pvlib_tmy3
    w = Weather(weather_fmu, tmp_path / "fmu", "midpoints")
    w.init(str(TMY3), fmt=1)
    assert w.get(SITE) == pytest.approx(
        [meta["latitude"], meta["longitude"], meta["TZ"], meta["altitude"]], abs=1e-9)
    got = np.empty((HOURS, len(OUTPUTS)))
    t = 0.0
    for k in range(HOURS):
        mid = (k + 0.5) * 3600.0
        w.slave.doStep(currentCommunicationPoint=t, communicationStepSize=mid - t)
        t = mid
        got[k] = w.get(OUTPUTS)
    w.close()
    # Equal to the file's printed precision (at most one decimal).
    worst = np.abs(got - expected).max(axis=0)
    assert np.all(worst <= 1e-9 * np.maximum(np.abs(expected).max(axis=0), 1.0)), \
        dict(zip(OUTPUTS, worst))
    for i, name in enumerate(["dni", "dhi", "ghi"]):
        ours, theirs = got[:, i].sum(), expected[:, i].sum()
        assert abs(ours - theirs) <= 1e-3 * theirs, (name, ours, theirs)


def test_relative_file_is_read_from_the_resources_folder(weather_fmu, pvlib_tmy3, tmp_path):
    expected, _ = pvlib_tmy3
    w = Weather(weather_fmu, tmp_path / "fmu", "resources")
    resources = Path(w.dir) / "resources"
    resources.mkdir(exist_ok=True)
    shutil.copy(TMY3, resources / "tmy3.csv")
    w.init("tmy3.csv")      # format 0: detected from the content
    w.slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=1800.0)
    assert w.get(OUTPUTS) == pytest.approx(list(expected[0]), abs=1e-9)
    w.close()


def test_missing_file_is_an_error_naming_it(weather_fmu, tmp_path):
    w = Weather(weather_fmu, tmp_path / "fmu", "missing")
    missing = tmp_path / "nowhere" / "x.epw"
    with pytest.raises(FMICallException) as e:
        w.init(str(missing))
    assert "fmi2ExitInitializationMode" in str(e.value)
    log = "\n".join(w.messages)
    assert str(missing) in log and "no such file" in log, log
    w.slave.freeInstance()
