"""BpvWeather through FMPy against pvlib (MODEL.md section 11): both TMY3 files pvlib
ships read by the FMU equal `pvlib.iotools.read_tmy3` at every hour midpoint, are linear
between midpoints and periodic over the year, and their annual irradiation sums agree
to 0.1 %; the header's site comes out as the calculated parameters; an EPW file written
from the same data (checked with `pvlib.iotools.read_epw`) gives the same outputs; the
plain CSV interpolates its rows and echoes the user's site; a relative `file` is found
in the FMU's resources folder (which ships 723170TYA.CSV); missing-value markers are
filled with one warning per column; and every bad input is fmi2Error with a message
naming the file, the line and the field."""

from __future__ import annotations

import shutil
from ctypes import byref
from pathlib import Path

import numpy as np
import pvlib
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    calloc,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    free,
)
from fmpy.logging import addLoggerProxy
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[1]
WEATHER_FMU = ROOT / "target" / "fmu" / "BpvWeather.fmu"
TMY3 = Path(pvlib.__file__).parent / "data" / "723170TYA.CSV"
TMY3_FILES = [TMY3, Path(pvlib.__file__).parent / "data" / "703165TY.csv"]
HOURS = 8760
OUTPUTS = ["dni", "dhi", "ghi", "t_amb", "wind_speed", "wind_dir"]
PVLIB_COLUMNS = ["dni", "dhi", "ghi", "temp_air", "wind_speed", "wind_direction"]
SITE = ["site.latitude", "site.longitude", "site.utc_offset", "site.elevation"]


@pytest.fixture(scope="module")
def weather_fmu() -> Path:
    if not WEATHER_FMU.is_file():
        pytest.fail(
            f"{WEATHER_FMU} is missing: run `cargo run --release -p build-fmu`", pytrace=False
        )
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
        self.slave = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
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
        [meta["latitude"], meta["longitude"], meta["TZ"], meta["altitude"]], abs=1e-9
    )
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
    assert np.all(worst <= 1e-9 * np.maximum(np.abs(expected).max(axis=0), 1.0)), dict(
        zip(OUTPUTS, worst, strict=False)
    )
    for i, name in enumerate(["dni", "dhi", "ghi"]):
        ours, theirs = got[:, i].sum(), expected[:, i].sum()
        assert abs(ours - theirs) <= 1e-3 * theirs, (name, ours, theirs)


def test_relative_file_is_read_from_the_resources_folder(weather_fmu, pvlib_tmy3, tmp_path):
    expected, _ = pvlib_tmy3
    w = Weather(weather_fmu, tmp_path / "fmu", "resources")
    resources = Path(w.dir) / "resources"
    resources.mkdir(exist_ok=True)
    shutil.copy(TMY3, resources / "tmy3.csv")
    w.init("tmy3.csv")  # format 0: detected from the content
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


# --------------------------------------------------------------------------- sampling


def sample(w: Weather, times) -> np.ndarray:
    """The outputs at increasing times (the first may be the start time itself)."""
    out = np.empty((len(times), len(OUTPUTS)))
    t = 0.0
    for i, ti in enumerate(times):
        if ti > t:
            w.slave.doStep(currentCommunicationPoint=t, communicationStepSize=ti - t)
            t = ti
        out[i] = w.get(OUTPUTS)
    return out


def midpoints(w: Weather) -> np.ndarray:
    return sample(w, [(k + 0.5) * 3600.0 for k in range(HOURS)])


#: The columns interpolated linearly (wind_dir takes the shorter way round the circle).
LINEAR = [OUTPUTS.index(n) for n in ("dni", "dhi", "ghi", "t_amb", "wind_speed")]


@pytest.mark.parametrize("path", TMY3_FILES, ids=lambda p: p.name)
def test_both_pvlib_tmy3_files_midpoints_linear_periodic_and_sums(weather_fmu, path, tmp_path):
    data, meta = pvlib.iotools.read_tmy3(str(path), map_variables=True)
    expected = data[PVLIB_COLUMNS].to_numpy(dtype=float)
    assert len(expected) == HOURS
    w = Weather(weather_fmu, tmp_path / "fmu", path.stem)
    w.init(str(path))
    assert w.get(SITE) == pytest.approx(
        [meta["latitude"], meta["longitude"], meta["TZ"], meta["altitude"]], abs=1e-9
    )
    year = HOURS * 3600.0
    # t = 0 lies halfway between the last row's midpoint (a year earlier) and the first's;
    # then every midpoint and every point a quarter hour after it; then the next year.
    times = [0.0] + [x for k in range(HOURS) for x in ((k + 0.5) * 3600.0, (k + 0.75) * 3600.0)]
    times += [year, year + 1800.0, year + 1800.0 + 3600.0 * 100]
    got = sample(w, times)
    w.close()
    mids, quarters = got[1:-3:2], got[2:-3:2]
    scale = np.maximum(np.abs(expected).max(axis=0), 1.0)
    assert np.all(np.abs(mids - expected).max(axis=0) <= 1e-9 * scale)
    # Linear between midpoints (a quarter of the way to the next, wrapping at the end).
    nxt = np.roll(expected, -1, axis=0)
    lin = 0.75 * expected + 0.25 * nxt
    assert np.abs(quarters[:, LINEAR] - lin[:, LINEAR]).max() <= 1e-9 * scale[LINEAR].max()
    wrap = 0.5 * (expected[-1] + expected[0])
    assert got[0][LINEAR] == pytest.approx(wrap[LINEAR], abs=1e-9)
    assert got[-3][LINEAR] == pytest.approx(wrap[LINEAR], abs=1e-9)  # t = one year
    assert got[-2] == pytest.approx(expected[0], abs=1e-9)  # the year repeats
    assert got[-1] == pytest.approx(expected[100], abs=1e-9)
    for i, name in enumerate(["dni", "dhi", "ghi"]):
        ours, theirs = mids[:, i].sum(), expected[:, i].sum()
        assert theirs > 0 and abs(ours - theirs) <= 1e-3 * theirs, (name, ours, theirs)


# --------------------------------------------------------------------------- EPW


def write_epw(path: Path, data, meta) -> None:
    """An EPW file of the TMY3 rows (hour-ending, as TMY3): the fields pvlib's read_epw
    and the FMU read, the rest filled with plausible values."""
    lines = [
        f"LOCATION,{meta['Name']},{meta['State']},USA,TMY3,{meta['USAF']},"
        f"{meta['latitude']},{meta['longitude']},{meta['TZ']},{meta['altitude']}",
        "DESIGN CONDITIONS,0",
        "TYPICAL/EXTREME PERIODS,0",
        "GROUND TEMPERATURES,0",
        "HOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0",
        "COMMENTS 1,written by tests/test_weather_fmu.py",
        "COMMENTS 2,",
        "DATA PERIODS,1,1,Data,Sunday, 1/ 1,12/31",
    ]
    days = np.cumsum([0, 31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31])
    for k, (dni, dhi, ghi, t, ws, wd) in enumerate(data[PVLIB_COLUMNS].to_numpy(dtype=float)):
        day = k // 24
        month = int(np.searchsorted(days, day, side="right"))
        dom = day - days[month - 1] + 1
        # 1 year, month, day, hour, minute, flags, 7 dry bulb, 8 dew point, 9 RH,
        # 10 pressure, 11-13 ETR, ETRN, IR, 14 GHI, 15 DNI, 16 DHI, 17-20 illuminances,
        # 21 wind direction, 22 wind speed, 23-35 the rest.
        lines.append(
            f"1999,{month},{dom},{k % 24 + 1},60,?9?9?9?9E0?9?9?9,{t:g},5.0,80,101300,"
            f"0,0,300,{ghi:g},{dni:g},{dhi:g},0,0,0,0,{wd:g},{ws:g},"
            "5,3,20.0,77777,9,999999999,1.5,0.1,0,88,0.2,0.0,1.0"
        )
    path.write_text("\n".join(lines) + "\n")


def test_epw_of_the_tmy3_data_gives_the_same_outputs(weather_fmu, pvlib_tmy3, tmp_path):
    data, meta = pvlib.iotools.read_tmy3(str(TMY3), map_variables=True)
    epw = tmp_path / "greensboro.epw"
    write_epw(epw, data, meta)
    back, epw_meta = pvlib.iotools.read_epw(str(epw))
    columns = ["dni", "dhi", "ghi", "temp_air", "wind_speed", "wind_direction"]
    expected, _ = pvlib_tmy3
    assert np.array_equal(back[columns].to_numpy(dtype=float), expected)  # the fixture is right
    assert (epw_meta["latitude"], epw_meta["longitude"], epw_meta["TZ"]) == (
        meta["latitude"],
        meta["longitude"],
        meta["TZ"],
    )
    outs = {}
    for name, path, fmt in (("tmy3", TMY3, 1), ("epw", epw, 0)):
        w = Weather(weather_fmu, tmp_path / name, name)
        w.init(str(path), fmt)
        site = w.get(SITE)
        outs[name] = (site, midpoints(w))
        w.close()
    assert outs["epw"][0] == pytest.approx(outs["tmy3"][0], abs=1e-9)
    assert np.array_equal(outs["epw"][1], outs["tmy3"][1])


# --------------------------------------------------------------------------- plain CSV


def test_plain_csv_is_linear_between_rows(weather_fmu, tmp_path):
    """A CSV has no header site: site.* (calculated parameters) echo the csv.* parameters,
    by default the plant's default site."""
    csv = tmp_path / "w.csv"
    csv.write_text(
        "time,dni,dhi,ghi,t_amb,wind_speed\n0,100,10,50,20,1\n3600,300,30,150,24,3\n"
        "10800,0,0,0,18,5\n"
    )
    w = Weather(weather_fmu, tmp_path / "fmu", "csv")
    w.init(str(csv))
    assert w.get(SITE) == pytest.approx([23.5, 120.0, 8.0, 0.0])
    got = sample(w, [0.0, 900.0, 3600.0, 7200.0, 10800.0])
    w.close()
    want = {
        "dni": [100, 150, 300, 150, 0],
        "t_amb": [20, 21, 24, 21, 18],
        "wind_speed": [1, 1.5, 3, 4, 5],
    }
    for name, values in want.items():
        assert got[:, OUTPUTS.index(name)] == pytest.approx(values, abs=1e-12), name


def test_plain_csv_site_echoes_the_csv_parameters(weather_fmu, tmp_path):
    csv = tmp_path / "w.csv"
    csv.write_text("time,dni,dhi,ghi,t_amb,wind_speed\n0,100,10,50,20,1\n3600,300,30,150,24,3\n")
    w = Weather(weather_fmu, tmp_path / "fmu", "csv_site")
    w.slave.setupExperiment(startTime=0.0)
    w.slave.enterInitializationMode()
    w.slave.setString([w.vr["file"]], [str(csv)])
    csv_site = ["csv.latitude", "csv.longitude", "csv.utc_offset", "csv.elevation"]
    w.slave.setReal([w.vr[n] for n in csv_site], [40.0, -105.25, -7.0, 1655.0])
    w.slave.exitInitializationMode()
    assert w.get(SITE) == pytest.approx([40.0, -105.25, -7.0, 1655.0])
    w.close()
    # A TMY3 file's header wins over csv.* (which only a plain CSV needs).
    w = Weather(weather_fmu, tmp_path / "fmu2", "tmy3_site")
    w.slave.setupExperiment(startTime=0.0)
    w.slave.enterInitializationMode()
    w.slave.setString([w.vr["file"]], [str(TMY3)])
    w.slave.setReal([w.vr["csv.latitude"]], [40.0])
    w.slave.exitInitializationMode()
    assert w.get(SITE)[:3] == pytest.approx([36.1, -79.95, -5.0])
    w.close()


def test_run_outside_the_csv_range_is_an_error_naming_file_and_range(weather_fmu, tmp_path):
    csv = tmp_path / "short.csv"
    csv.write_text("time,dni,dhi,ghi,t_amb,wind_speed\n0,1,2,3,4,5\n3600,2,3,4,5,6\n")
    w = Weather(weather_fmu, tmp_path / "fmu", "range")
    w.init(str(csv))
    w.slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=1800.0)
    with pytest.raises(FMICallException, match="fmi2DoStep"):
        w.slave.doStep(currentCommunicationPoint=1800.0, communicationStepSize=3600.0)
    log = "\n".join(w.messages)
    assert str(csv) in log and "5400 s" in log and "[0, 3600] s" in log, log
    w.slave.freeInstance()


# --------------------------------------------------------------------------- bad input


def _tmy3_lines() -> list[str]:
    return TMY3.read_text().splitlines(keepends=True)


def _with_field(lines: list[str], line: int, field: int, value: str) -> str:
    """The file with field ``field`` (0-based) of line ``line`` (1-based) replaced."""
    f = lines[line - 1].split(",")
    f[field] = value
    return "".join(lines[: line - 1] + [",".join(f)] + lines[line:])


def _read_with_gaps(weather_fmu, tmp_path: Path, lines: list[str], edits, name: str, *init):
    """Write ``lines`` with each (line, field, value) of ``edits`` replaced to ``name``,
    read it through the FMU (``init`` after the path, e.g. the format), and return the
    midpoints, the missing-value warnings and every message."""
    text = "".join(lines)
    for line, field, value in edits:
        text = _with_field(text.splitlines(keepends=True), line, field, value)
    path = tmp_path / name
    path.write_text(text)
    w = Weather(weather_fmu, tmp_path / "fmu", name)
    w.init(str(path), *init)
    got = midpoints(w)
    w.close()
    return got, [m for m in w.messages if "missing value" in m], w.messages


def _epw_lines(tmp_path: Path) -> list[str]:
    data, meta = pvlib.iotools.read_tmy3(str(TMY3), map_variables=True)
    epw = tmp_path / "base.epw"
    write_epw(epw, data, meta)
    return epw.read_text().splitlines(keepends=True)


BAD = {
    # name: (file content from (tmy3 lines, epw lines), format, what the message says)
    "wrong field count": (
        lambda t, e: "".join(t[:5] + [t[5].replace(",", ";", 3)] + t[6:]),
        1,
        ["line 6", "68 fields, expected 71"],
    ),
    "not a number": (
        lambda t, e: _with_field(t, 8, 7, "abc"),
        1,
        ["line 8", "field 'DNI (W/m^2)'", "'abc' is not a finite number"],
    ),
    "TMY3 row count": (lambda t, e: "".join(t[:-1]), 1, ["line 8761", "8759 data rows", "8760"]),
    "EPW row count": (lambda t, e: "".join(e + e[-24:]), 2, ["8784 data rows", "8760"]),
    "EPW not a number": (lambda t, e: _with_field(e, 20, 14, "1.2.3"), 2, ["line 20", "1.2.3"]),
    "CSV time not increasing": (
        lambda t, e: (
            "time,dni,dhi,ghi,t_amb,wind_speed\n0,1,2,3,4,5\n3600,2,3,4,5,6\n1800,1,1,1,1,1\n"
        ),
        3,
        ["line 4", "field 'time'", "times must increase"],
    ),
    "CSV wrong field count": (
        lambda t, e: "time,dni,dhi,ghi,t_amb,wind_speed\n0,1,2,3,4\n",
        3,
        ["line 2"],
    ),
}


def _error_log(weather_fmu, tmp_path, name, file: str, fmt: int = 0) -> str:
    w = Weather(weather_fmu, tmp_path / "fmu", name)
    with pytest.raises(FMICallException) as e:
        w.init(file, fmt)
    assert "fmi2ExitInitializationMode" in str(e.value)
    w.slave.freeInstance()
    return "\n".join(w.messages)


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_bad_file_is_an_error_naming_file_line_and_field(weather_fmu, tmp_path, case):
    make, fmt, needles = BAD[case]
    path = tmp_path / "bad.txt"
    path.write_text(make(_tmy3_lines(), _epw_lines(tmp_path)))
    log = _error_log(weather_fmu, tmp_path, case.replace(" ", "_"), str(path), fmt)
    for needle in [f"'{path}'", *needles]:
        assert needle in log, (needle, log)


def test_unreadable_file_is_an_error_naming_it(weather_fmu, tmp_path):
    # A directory: as root a file without read permission would still be read.
    folder = tmp_path / "a_folder.csv"
    folder.mkdir()
    log = _error_log(weather_fmu, tmp_path, "unreadable", str(folder))
    assert f"'{folder}'" in log and "is a directory" in log, log


def test_empty_file_parameter_is_an_error_naming_it(weather_fmu, tmp_path):
    log = _error_log(weather_fmu, tmp_path, "empty", "")
    assert 'invalid parameter file = ""' in log, log


def test_missing_values_are_filled_with_one_warning_per_column(weather_fmu, pvlib_tmy3, tmp_path):
    expected, _ = pvlib_tmy3
    # DNI missing on data rows 6 and 8 (lines 8 and 10), dry bulb on row 101 (line 103).
    got, warnings, messages = _read_with_gaps(
        weather_fmu,
        tmp_path,
        _tmy3_lines(),
        [(8, 7, "-9900"), (10, 7, "-9900"), (103, 31, "-9900")],
        "gaps.csv",
        1,
    )
    assert len(warnings) == 2, messages
    assert any("'DNI (W/m^2)'" in m and "2 missing values" in m for m in warnings), warnings
    assert any("'Dry-bulb (C)'" in m and "1 missing value " in m for m in warnings), warnings
    dni, t_amb = OUTPUTS.index("dni"), OUTPUTS.index("t_amb")
    # Row 6 between valid rows 5 and 7; row 8 between 7 and 9; row 101 between 100 and 102.
    assert got[5, dni] == pytest.approx(0.5 * (expected[4, dni] + expected[6, dni]))
    assert got[7, dni] == pytest.approx(0.5 * (expected[6, dni] + expected[8, dni]))
    assert got[100, t_amb] == pytest.approx(0.5 * (expected[99, t_amb] + expected[101, t_amb]))
    untouched = np.ones(HOURS, bool)
    untouched[[5, 7, 100]] = False
    assert np.array_equal(got[untouched], expected[untouched])


def test_the_fmu_ships_a_weather_file_in_its_resources(weather_fmu, pvlib_tmy3, tmp_path):
    """`file` relative to resources/: the TMY3 file the SSP systems bind."""
    expected, _ = pvlib_tmy3
    w = Weather(weather_fmu, tmp_path / "fmu", "shipped")
    w.init("723170TYA.CSV")
    assert np.array_equal(midpoints(w), expected)
    w.close()


def test_epw_missing_markers_are_filled_with_one_warning_per_column(
    weather_fmu, pvlib_tmy3, tmp_path
):
    expected, _ = pvlib_tmy3
    # Data row k is on line 9 + k: DNI 9999 on row 12, dry bulb 99.9 on rows 40 and 41.
    got, warnings, messages = _read_with_gaps(
        weather_fmu,
        tmp_path,
        _epw_lines(tmp_path),
        [(21, 14, "9999"), (49, 6, "99.9"), (50, 6, "99.9")],
        "gaps.epw",
    )
    assert len(warnings) == 2, messages
    assert any("1 missing value " in m and "9999" in m for m in warnings), warnings
    assert any("2 missing values" in m and "99.9" in m for m in warnings), warnings
    dni, t_amb = OUTPUTS.index("dni"), OUTPUTS.index("t_amb")
    assert got[12, dni] == pytest.approx(0.5 * (expected[11, dni] + expected[13, dni]))
    a, b = expected[39, t_amb], expected[42, t_amb]
    assert got[40:42, t_amb] == pytest.approx([a + (b - a) / 3, a + 2 * (b - a) / 3])
