"""FMPy-based co-simulation master for BpvPlant and BpvController, optionally with
BpvWeather and BpvThermal.

Gauss-Seidel coupling at a fixed communication step (MODEL.md section 8): at each
communication point t the controller's inputs (I_av, beta, sun_zenith, I_dif) are set
from the plant's outputs, the controller steps [t, t+dt), the plant's u_cmd is set from
the controller's output and the plant steps [t, t+dt) (optionally in several doSteps).

With a weather FMU (MODEL.md section 11) and/or a thermal FMU (section 12) one step
from t is, in this order:

1. weather outputs at t -> plant ``dni_in``, ``dhi_in`` and thermal ``t_amb``,
   ``wind_speed`` (without a weather FMU the thermal inputs keep the values given as
   thermal overrides, by default the design day's 30 °C and 2 m/s);
2. thermal ``f_T`` at t -> plant ``bio_scale`` (held over the step);
3. plant outputs at t -> controller inputs; the controller steps; ``u_cmd`` -> plant;
4. plant ``I_eff`` at t -> thermal; the thermal FMU steps [t, t+dt);
5. the plant steps [t, t+dt); then the weather FMU steps [t, t+dt).

The connections and that order (the stages: controller; then thermal, plant, weather)
are read from the SSP the packager writes (:data:`COUPLING_SSP`, from the coupling table
of the Rust crate ``cosim``), not written here.

The plant's outputs have no direct feedthrough (they are computed at the end of its
steps), so its outputs at t come from the inputs held over the step before.  The
master copies the weather file's site (calculated parameters ``site.*``) into the
plant, with ``site.day_of_year = 1`` and ``sky.source = input``: t = 0 is 1 January
00:00 local standard time for both.

The inner loop calls the FMI functions through FMPy's loaded ctypes function pointers
with pre-built value-reference and value arrays: the plant's output array for
(I_av, beta, sun_zenith, I_dif_av) is passed unchanged as the controller's input array,
so one plant + controller step costs six foreign calls and no Python-level list or dict
building.  Without weather and thermal FMUs the loop is exactly the two-FMU one.

Usage::

    files = FmuFiles()                       # extracts both FMUs once
    res = run(files, "dual", {"plant": {"array.P": 75}})
    files.cleanup()
    files = FmuFiles(weather=WEATHER_FMU, thermal=THERMAL_FMU)
    res = run(files, "dual", {"weather": {"file": "/path/to/723170TYA.CSV"},
                              "thermal": {"cool.enabled": True}},
              Options(start=171 * 86400 + 28800, stop=171 * 86400 + 64800))
"""

from __future__ import annotations

import ctypes
import functools
import math
import shutil
import xml.etree.ElementTree as ET
import zipfile
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.ssp.ssd import read_ssd

from ..common import CONFIGURATIONS, CONTROLLER_FMU, FMU_DIR, PAPER_CONFIGS, PLANT_FMU, Result
from . import interface
from .interface import Interface

# Parameter values and overrides, named here too: the studies and the command line take them
# from the master.
from .parameters import (
    baseline_a_mount as baseline_a_mount,
    check_overrides as check_overrides,
    coerce as coerce,
    load_scenario as load_scenario,
    merge as merge,
    parse_set as parse_set,
    refuse_configured as refuse_configured,
    set_values as set_values,
)

#: The SSP whose coupling the master follows (the packager writes it from the coupling
#: table of the Rust crate ``cosim``): the system with every FMU; a run with fewer uses
#: the connections among the FMUs it has and the stages without the others.
COUPLING_SSP = FMU_DIR / "BpvSystemThermal.ssp"
#: The SSD annotation with the stages, and the namespaces to find it.
STEPPING_ANNOTATION = "org.bpv-fmu.Stepping"
_SSD_NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "st": "urn:bpv-fmu:stepping",
}
#: The weather file's site (calculated parameters) copied into the plant's parameters.
SITE = ("site.latitude", "site.longitude", "site.utc_offset", "site.elevation")
#: Thermal inputs without a weather FMU: the design day's constant ambient.
DESIGN_DAY_AMBIENT = {"t_amb": 30.0, "wind_speed": 2.0}
#: Thermal totals read at the end of a run.
THERMAL_TOTALS = ("T_peak", "t_above_T_max", "E_cool")
#: Plant totals read at the end of a run.
TOTALS = ("E_bio", "E_drive", "E_standby", "E_net", "t_over", "t_moving", "t_over_band", "H_over")


class FmuError(RuntimeError):
    """An FMI call returned an error status."""


# --------------------------------------------------------------------------- FMU files


class FmuFile:
    """One FMU archive, extracted once, with its interface (model description)."""

    def __init__(self, path: Path | str, unzipdir: Path | str | None = None):
        self.path = Path(path)
        if not self.path.is_file():
            raise FileNotFoundError(
                f"FMU not found: {self.path} (build it with the packager first)"
            )
        self.md = read_model_description(str(self.path))
        self.iface = Interface(self.md)
        self.dir = extract(str(self.path), unzipdir=unzipdir)
        self.vars = self.iface.vars
        self.identifier = self.iface.identifier

    def vr(self, name: str) -> int:
        """Value reference of a variable, with a helpful error for a wrong name."""
        return self.iface.vr(name)

    def instantiate(self, name: str, logging: bool = False) -> FMU2Slave:
        """A new, instantiated co-simulation slave (library loaded from the extracted dir);
        ``logging``: the FMU's log messages on (FMPy prints them)."""
        fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=str(self.dir),
            modelIdentifier=self.identifier,
            instanceName=name,
        )
        fmu.instantiate(loggingOn=logging)
        return fmu

    def cleanup(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)


class FmuFiles:
    """The plant and controller FMUs (and optionally a weather and a thermal FMU),
    extracted once and reused for every run of a sweep."""

    def __init__(
        self,
        plant: Path | str = PLANT_FMU,
        controller: Path | str = CONTROLLER_FMU,
        root: Path | str | None = None,
        weather: Path | str | None = None,
        thermal: Path | str | None = None,
        coupling: Path | str = COUPLING_SSP,
    ):
        """Extract into temporary directories, or into ``root/<fmu>``; ``coupling``: the
        SSP whose connections and stages the master follows."""
        self.coupling = str(coupling)
        sub = (lambda n: Path(root) / n) if root is not None else (lambda n: None)
        self.plant = FmuFile(plant, sub("plant"))
        self.controller = FmuFile(controller, sub("controller"))
        self.weather = FmuFile(weather, sub("weather")) if weather is not None else None
        self.thermal = FmuFile(thermal, sub("thermal")) if thermal is not None else None

    def cleanup(self) -> None:
        for f in (self.plant, self.controller, self.weather, self.thermal):
            if f is not None:
                f.cleanup()


# --------------------------------------------------------------------------- one run


@dataclass
class Options:
    """How to run: window (default: the plant's DefaultExperiment), communication step
    (default: the controller's, its sample period), plant doSteps per step, recording."""

    start: float = field(default_factory=lambda: interface.experiment("plant")[0])
    stop: float = field(default_factory=lambda: interface.experiment("plant")[1])
    comm_step: float = field(default_factory=lambda: interface.experiment("controller")[2])
    plant_substeps: int = 1  # plant doSteps inside one communication step (10 -> 0.1 s)
    record: bool = True


def _initialise(
    fmu: FMU2Slave, file: FmuFile, values: dict, opt: Options, inputs: dict | None = None
) -> None:
    """setupExperiment, parameters, initialization mode, optional inputs, exit."""
    fmu.setupExperiment(startTime=opt.start, stopTime=opt.stop)
    set_values(fmu, file, values)
    fmu.enterInitializationMode()
    if inputs:
        set_values(fmu, file, inputs)
    fmu.exitInitializationMode()


def config_values(files: FmuFiles, config: str) -> tuple[dict, dict | None]:
    """The plant and controller choice values of a configuration, looked up by choice
    name in the FMUs' descriptions."""
    plant, ctrl = CONFIGURATIONS[config]

    def resolve(file: FmuFile, names: dict[str, str]) -> dict[str, int]:
        return {k: file.iface.choice(k, item) for k, item in names.items()}

    return resolve(files.plant, plant), None if ctrl is None else resolve(files.controller, ctrl)


def _free(fmu: FMU2Slave | None, terminate: bool = True) -> None:
    """terminate + freeInstance; after a failure freeInstance only (FMI 2.0 allows
    fmi2Terminate only after success: the FMU would log an illegal call sequence)."""
    if fmu is None:
        return
    if terminate:
        try:
            fmu.terminate()
        except Exception:
            pass
    fmu.freeInstance()


@functools.cache
def _coupling(ssp: str) -> tuple[tuple, tuple]:
    """(connections, stages) of an SSP: the connections (from element, output, to
    element, input) as FMPy reads them, the stages (element names in stepping order)
    from the stepping annotation of its DefaultExperiment."""
    connections = tuple(
        (c.startElement, c.startConnector, c.endElement, c.endConnector)
        for c in read_ssd(ssp).system.connections
    )
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    path = f"ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation[@type='{STEPPING_ANNOTATION}']"
    stepping = root.find(f"{path}/st:Stepping", _SSD_NS)
    if stepping is None:
        raise ValueError(f"{ssp}: no {STEPPING_ANNOTATION} annotation (rebuild the FMUs)")
    stages = tuple(
        tuple(e.get("name") for e in stage.findall("st:Element", _SSD_NS))
        for stage in stepping.findall("st:Stage", _SSD_NS)
    )
    return connections, stages


def coupling(ssp: str, present) -> tuple[list, list]:
    """The connections among the elements ``present`` and the stages with only those
    (per communication step the stages run in order; at the start of a stage every
    connected input of its elements is set from the outputs as they are then, then its
    elements step in the listed order)."""
    connections, stages = _coupling(ssp)
    stages = [[e for e in s if e in present] for s in stages]
    return (
        [c for c in connections if c[0] in present and c[2] in present],
        [s for s in stages if s],
    )


def pairs(files: FmuFiles, source: str, target: str) -> tuple[tuple[str, str], ...]:
    """(output, input) of the connections from element ``source`` to ``target``."""
    return tuple(
        (o, i)
        for s, o, t, i in coupling(files.coupling, {source, target})[0]
        if s == source and t == target
    )


def connected(slave, file: FmuFile, connections) -> dict[str, float]:
    """The outputs of ``slave`` that ``connections`` (output, input) carry, by input."""
    values = slave.getReal([file.vr(a) for a, _ in connections])
    return dict(zip([b for _, b in connections], values, strict=True))


def coupled_pairs(files: FmuFiles) -> tuple[tuple[str, str], ...]:
    """(plant output, controller input) pairs the master couples."""
    return pairs(files, "plant", "controller")


def weather_site(files: FmuFiles, weather: FMU2Slave, config: str) -> dict:
    """The plant parameters that follow from an initialised weather FMU: the file's site
    (those site.* the plant has), day_of_year = 1, sky.source = input, and for
    Baseline A the fixed mount of that site (MODEL.md sections 9 and 11)."""
    wf, pf = files.weather, files.plant
    names = [n for n in SITE if n in wf.vars and n in pf.vars]
    values = dict(zip(names, weather.getReal([wf.vr(n) for n in names]), strict=False))
    values["site.day_of_year"] = 1
    values["sky.source"] = pf.iface.choice("sky.source", "input")
    if config == "A":
        values.update(baseline_a_mount(values["site.latitude"]))
    return values


def run(
    files: FmuFiles,
    config: str = "dual",
    overrides: dict | None = None,
    opt: Options | None = None,
    name: str = "",
) -> Result:
    """Co-simulate one configuration ("A", "B", "dual", "diffopt") and return its
    :class:`Result`.

    With a weather and/or thermal FMU in ``files`` they are coupled as the module says;
    plant overrides win over the values copied from the weather file."""
    opt = opt or Options()
    overrides = overrides or {}
    refuse_configured(overrides)
    for g in ("weather", "thermal"):
        if overrides.get(g) and getattr(files, g) is None:
            raise ValueError(
                f"{g} overrides {sorted(overrides[g])} given, but no {g} FMU (FmuFiles({g}=...))"
            )
    if files.weather is not None or files.thermal is not None:
        return _run_coupled(files, config, overrides, opt, name)
    plant_cfg, ctrl_cfg = config_values(files, config)
    plant_values = {**overrides.get("plant", {}), **plant_cfg}
    plant = ctrl = None
    ok = False
    try:
        plant = files.plant.instantiate(f"plant{name}")
        _initialise(plant, files.plant, plant_values, opt)
        ctrl = _controller(files, plant, ctrl_cfg, overrides, opt, name)
        res = _loop(files, plant, ctrl, config, opt)
        res.limits = tuple(
            plant.getReal([files.plant.vr("linkage.beta_min"), files.plant.vr("linkage.beta_max")])
        )
        ok = True
        return res
    finally:
        _free(ctrl, terminate=ok)
        _free(plant, terminate=ok)


def _controller(
    files: FmuFiles,
    plant: FMU2Slave,
    ctrl_cfg: dict | None,
    overrides: dict,
    opt: Options,
    name: str,
) -> FMU2Slave | None:
    """The initialised controller (tilt clamps from the plant's linkage, inputs from the
    plant's outputs at the start), or None for a configuration without one."""
    if ctrl_cfg is None:
        return None
    pf = files.plant
    beta_min, beta_max = plant.getReal([pf.vr("linkage.beta_min"), pf.vr("linkage.beta_max")])
    ctrl_values = {
        "beta_min": beta_min,
        "beta_max": beta_max,
        **overrides.get("controller", {}),
        **ctrl_cfg,
    }
    coupled = connected(plant, pf, coupled_pairs(files))
    ctrl = files.controller.instantiate(f"controller{name}")
    try:
        _initialise(ctrl, files.controller, ctrl_values, opt, inputs=coupled)
    except Exception:
        _free(ctrl, terminate=False)
        raise
    return ctrl


def _run_coupled(files: FmuFiles, config: str, overrides: dict, opt: Options, name: str) -> Result:
    """:func:`run` with a weather and/or a thermal FMU."""
    plant_cfg, ctrl_cfg = config_values(files, config)
    wf, tf, pf = files.weather, files.thermal, files.plant
    thermal_values = dict(overrides.get("thermal", {}))
    ambient = {}
    if tf is not None:
        given = {k: thermal_values.pop(k) for k in DESIGN_DAY_AMBIENT if k in thermal_values}
        if given and wf is not None:
            raise ValueError(
                f"thermal inputs {sorted(given)} come from the weather FMU; "
                "give them only without one"
            )
        ambient = {**DESIGN_DAY_AMBIENT, **given}
    plant = ctrl = weather = thermal = None
    ok = False
    try:
        site, plant_inputs = {}, {}
        if wf is not None:
            weather = wf.instantiate(f"weather{name}")
            _initialise(weather, wf, overrides.get("weather", {}), opt)
            site = weather_site(files, weather, config)
            to_plant = pairs(files, "weather", "plant")
            to_thermal = pairs(files, "weather", "thermal")
            plant_inputs = connected(weather, wf, to_plant)
            ambient = connected(weather, wf, to_thermal)
        plant = pf.instantiate(f"plant{name}")
        plant.setupExperiment(startTime=opt.start, stopTime=opt.stop)
        set_values(plant, pf, {**site, **overrides.get("plant", {}), **plant_cfg})
        plant.enterInitializationMode()
        set_values(plant, pf, plant_inputs)
        if tf is not None:
            # The thermal FMU starts from the plant's initial I_eff; its initial f_T is
            # the plant's bio_scale from the start.
            from_plant = pairs(files, "plant", "thermal")
            to_plant = pairs(files, "thermal", "plant")
            i_eff = connected(plant, pf, from_plant)
            thermal = tf.instantiate(f"thermal{name}")
            _initialise(thermal, tf, thermal_values, opt, inputs={**i_eff, **ambient})
            plant.setReal(
                [pf.vr(b) for _, b in to_plant], thermal.getReal([tf.vr(a) for a, _ in to_plant])
            )
        plant.exitInitializationMode()
        ctrl = _controller(files, plant, ctrl_cfg, overrides, opt, name)
        res = _loop_coupled(files, plant, ctrl, weather, thermal, config, opt)
        res.limits = tuple(plant.getReal([pf.vr("linkage.beta_min"), pf.vr("linkage.beta_max")]))
        ok = True
        return res
    finally:
        for fmu in (ctrl, thermal, plant, weather):
            _free(fmu, terminate=ok)


def _arr(ctype, values):
    return (ctype * len(values))(*values)


def _loop(
    files: FmuFiles, plant: FMU2Slave, ctrl: FMU2Slave | None, config: str, opt: Options
) -> Result:
    """The Gauss-Seidel stepping loop and the bookkeeping of the result."""
    pf, cf = files.plant, files.controller
    n_steps = int(round((opt.stop - opt.start) / opt.comm_step))
    if not math.isclose(opt.start + n_steps * opt.comm_step, opt.stop, rel_tol=1e-12, abs_tol=1e-9):
        raise ValueError("the window must be a whole number of communication steps")
    dt, n_sub, start, record = opt.comm_step, opt.plant_substeps, opt.start, opt.record
    h = dt / n_sub

    # Raw ctypes entry points (argtypes already declared by FMPy) and their arguments,
    # built once: the loop below then makes only foreign calls.
    p_c, p_step, p_get, p_set = (
        plant.component,
        plant._functions["fmi2DoStep"],
        plant._functions["fmi2GetReal"],
        plant._functions["fmi2SetReal"],
    )
    coupled = coupled_pairs(files)
    n_coupled = len(coupled)
    vr_coupled_p = _arr(ctypes.c_uint, [pf.vr(p) for p, _ in coupled])
    val_coupled = (ctypes.c_double * n_coupled)()
    commands = pairs(files, "controller", "plant")
    n_u = len(commands)
    vr_u_p = _arr(ctypes.c_uint, [pf.vr(p) for _, p in commands])
    val_u = (ctypes.c_double * n_u)()
    recorder = _Recorder(files, plant, ctrl, n_steps + 1) if record else None
    if ctrl is not None:
        c_c, c_step, c_get, c_set = (
            ctrl.component,
            ctrl._functions["fmi2DoStep"],
            ctrl._functions["fmi2GetReal"],
            ctrl._functions["fmi2SetReal"],
        )
        vr_coupled_c = _arr(ctypes.c_uint, [cf.vr(c) for _, c in coupled])
        vr_u_c = _arr(ctypes.c_uint, [cf.vr(c) for c, _ in commands])

    for i in range(n_steps):
        t = start + i * dt  # no accumulated round-off in the communication points
        status = 0
        if ctrl is not None:
            # fmi2Status values OR together: the result is > 1 iff some call returned
            # discard/error/fatal, so one test per step suffices.
            status = (
                p_get(p_c, vr_coupled_p, n_coupled, val_coupled)  # plant outputs at t
                | c_set(c_c, vr_coupled_c, n_coupled, val_coupled)  # -> controller inputs
                | c_step(c_c, t, dt, 1)  # controller samples at t
                | c_get(c_c, vr_u_c, n_u, val_u)
                | p_set(p_c, vr_u_p, n_u, val_u)
            )  # -> plant u_cmd, held
        if record:
            recorder.row(i)  # plant outputs at t, controller outputs after its sample
        if n_sub == 1:
            status |= p_step(p_c, t, dt, 1)
        else:
            for j in range(n_sub):
                status |= p_step(p_c, t + j * h, h, 1)
        if status > 1:
            raise FmuError(f"an FMI call in the step from t = {t} returned status {status}")
    if record:
        recorder.row(n_steps)
    return _result(files, plant, ctrl, config, opt, recorder)


def _loop_coupled(
    files: FmuFiles,
    plant: FMU2Slave,
    ctrl: FMU2Slave | None,
    weather: FMU2Slave | None,
    thermal: FMU2Slave | None,
    config: str,
    opt: Options,
) -> Result:
    """:func:`_loop` with a weather and/or thermal FMU, stepped by the stages of the
    coupling (:func:`coupling`); every FMU's outputs are recorded at t after the
    controller's sample, before the last stage steps."""
    n_steps = int(round((opt.stop - opt.start) / opt.comm_step))
    if not math.isclose(opt.start + n_steps * opt.comm_step, opt.stop, rel_tol=1e-12, abs_tol=1e-9):
        raise ValueError("the window must be a whole number of communication steps")
    dt, n_sub, start, record = opt.comm_step, opt.plant_substeps, opt.start, opt.record
    h = dt / n_sub
    slaves = {
        k: (fmu, file)
        for k, fmu, file in (
            ("plant", plant, files.plant),
            ("controller", ctrl, files.controller),
            ("weather", weather, files.weather),
            ("thermal", thermal, files.thermal),
        )
        if fmu is not None
    }
    connections, stages = coupling(files.coupling, slaves)
    plans = [_stage_plan(slaves, connections, stage, n_sub) for stage in stages]
    # f_T at t, as the plant takes it (for the run's mean).
    f_t = next(
        (
            (buf, names.index("f_T"))
            for sets, _ in plans
            for *_, buf, names in sets
            if "f_T" in names
        ),
        None,
    )
    extra = [
        (k, files.weather if k == "weather" else files.thermal, slaves[k][0])
        for k in ("weather", "thermal")
        if k in slaves
    ]
    recorder = _Recorder(files, plant, ctrl, n_steps + 1, extra) if record else None
    last = plans[-1][0]

    def set_inputs(sets) -> int:
        status = 0
        for get, src, vr_src, n, set_, dst, vr_dst, buf, _ in sets:
            status |= get(src, vr_src, n, buf) | set_(dst, vr_dst, n, buf)
        return status

    f_sum = 0.0
    for i in range(n_steps):
        t = start + i * dt
        status = 0
        for sets, steps in plans:
            status |= set_inputs(sets)
            if sets is last:
                if f_t is not None:
                    f_sum += f_t[0][f_t[1]]
                if record:
                    recorder.row(i)  # every FMU's outputs at t (controller after its sample)
            for step, c, n in steps:
                if n == 1:
                    status |= step(c, t, dt, 1)
                else:
                    for j in range(n):
                        status |= step(c, t + j * h, h, 1)
        if status > 1:
            raise FmuError(f"an FMI call in the step from t = {t} returned status {status}")
    if set_inputs(last) > 1:
        raise FmuError(f"setting the inputs at t = {opt.stop} failed")
    if record:
        recorder.row(n_steps)
    res = _result(files, plant, ctrl, config, opt, recorder)
    if thermal is not None:
        tf = files.thermal
        totals = dict(
            zip(THERMAL_TOTALS, thermal.getReal([tf.vr(n) for n in THERMAL_TOTALS]), strict=False)
        )
        res.T_peak, res.t_above_T_max, res.E_cool = (
            totals["T_peak"],
            totals["t_above_T_max"],
            totals["E_cool"],
        )
        res.f_T_mean = f_sum / n_steps if n_steps else math.nan
    return res


def _stage_plan(slaves: dict, connections: list, stage: list, n_sub: int) -> tuple[list, list]:
    """One stage as raw ctypes calls with their arguments built once: per element of
    the stage and per element feeding it, a get of the outputs into a buffer and a set
    of the inputs from it; then the doSteps (the plant in ``n_sub`` slices)."""

    def fn(k, name):
        return slaves[k][0]._functions[name]

    sets = []
    for target in stage:
        feeding = [c for c in connections if c[2] == target]
        for source in dict.fromkeys(c[0] for c in feeding):
            wired = [(o, i) for s, o, _, i in feeding if s == source]
            sets.append(
                (
                    fn(source, "fmi2GetReal"),
                    slaves[source][0].component,
                    _arr(ctypes.c_uint, [slaves[source][1].vr(o) for o, _ in wired]),
                    len(wired),
                    fn(target, "fmi2SetReal"),
                    slaves[target][0].component,
                    _arr(ctypes.c_uint, [slaves[target][1].vr(i) for _, i in wired]),
                    (ctypes.c_double * len(wired))(),
                    [o for o, _ in wired],
                )
            )
    steps = [
        (fn(k, "fmi2DoStep"), slaves[k][0].component, n_sub if k == "plant" else 1) for k in stage
    ]
    return sets, steps


class _Recorder:
    """Trajectory buffers: one row per communication point, filled from ctypes buffers."""

    def __init__(
        self,
        files: FmuFiles,
        plant: FMU2Slave,
        ctrl: FMU2Slave | None,
        rows: int,
        extra: list | None = None,
    ):
        """``extra``: (prefix, FmuFile, slave) of further FMUs whose Real outputs are
        recorded as ``<prefix>.<name>`` (e.g. ``thermal.T``)."""
        pf, cf = files.plant, files.controller
        self.extra = []
        for prefix, file, fmu in extra or ():
            names = file.iface.outputs("Real")
            buf = (ctypes.c_double * len(names))()
            self.extra.append(
                (
                    prefix,
                    names,
                    fmu._functions["fmi2GetReal"],
                    fmu.component,
                    _arr(ctypes.c_uint, [file.vr(n) for n in names]),
                    buf,
                    np.ctypeslib.as_array(buf),
                    np.empty((rows, len(names))),
                )
            )
        self.plant, self.ctrl = plant, ctrl
        self.p_get, self.p_c = plant._functions["fmi2GetReal"], plant.component
        # Every Real output of the plant; the controller's Real and Integer outputs.
        self.plant_names = pf.iface.outputs("Real")
        self.ctrl_real, self.ctrl_int = cf.iface.outputs("Real"), cf.iface.outputs("Integer")
        self.vr_p = _arr(ctypes.c_uint, [pf.vr(n) for n in self.plant_names])
        self.buf_p = (ctypes.c_double * len(self.plant_names))()
        self.view_p = np.ctypeslib.as_array(self.buf_p)
        self.plant_rows = np.empty((rows, len(self.plant_names)))
        if ctrl is not None:
            self.c_get, self.c_geti, self.c_c = (
                ctrl._functions["fmi2GetReal"],
                ctrl._functions["fmi2GetInteger"],
                ctrl.component,
            )
            self.vr_cr = _arr(ctypes.c_uint, [cf.vr(n) for n in self.ctrl_real])
            self.buf_cr = (ctypes.c_double * len(self.ctrl_real))()
            self.vr_ci = _arr(ctypes.c_uint, [cf.vr(n) for n in self.ctrl_int])
            self.buf_ci = (ctypes.c_int * len(self.ctrl_int))()
            self.n_cr = len(self.ctrl_real)
            self.ctrl_rows = np.empty((rows, self.n_cr + len(self.ctrl_int)))

    def row(self, i: int) -> None:
        status = self.p_get(self.p_c, self.vr_p, len(self.buf_p), self.buf_p)
        self.plant_rows[i] = self.view_p
        if self.ctrl is not None:
            status |= self.c_get(self.c_c, self.vr_cr, self.n_cr, self.buf_cr)
            status |= self.c_geti(self.c_c, self.vr_ci, len(self.buf_ci), self.buf_ci)
            self.ctrl_rows[i, : self.n_cr] = self.buf_cr
            self.ctrl_rows[i, self.n_cr :] = self.buf_ci
        for _, _names, get, c, vr, buf, view, rows in self.extra:
            status |= get(c, vr, len(buf), buf)
            rows[i] = view
        if status > 1:
            raise FmuError(f"reading outputs for row {i} returned status {status}")

    def trajectories(self, start: float, dt: float) -> dict[str, np.ndarray]:
        traj = {"time": start + dt * np.arange(self.plant_rows.shape[0])}
        traj.update({k: self.plant_rows[:, i] for i, k in enumerate(self.plant_names)})
        if self.ctrl is not None:
            names = self.ctrl_real + self.ctrl_int
            traj.update({k: self.ctrl_rows[:, i] for i, k in enumerate(names)})
        for prefix, names, *_, rows in self.extra:
            traj.update({f"{prefix}.{k}": rows[:, i] for i, k in enumerate(names)})
        return traj


def _result(
    files: FmuFiles,
    plant: FMU2Slave,
    ctrl: FMU2Slave | None,
    config: str,
    opt: Options,
    recorder: _Recorder | None,
) -> Result:
    """Totals read from the plant at the end, switches from the controller, and the
    recorded figures (Mode II time, peaks) when there is a trajectory."""
    pf, cf = files.plant, files.controller
    totals = dict(zip(TOTALS, plant.getReal([pf.vr(n) for n in TOTALS]), strict=False))
    switches = ctrl.getInteger([cf.vr("switches")])[0] if ctrl is not None else 0
    traj = recorder.trajectories(opt.start, opt.comm_step) if recorder is not None else {}
    if "mode" in traj:
        # mode[i] holds over the step [t_i, t_i + dt): count the steps, not the last point.
        defocusing = cf.iface.choice("mode", "defocusing")
        mode2_time = float(np.count_nonzero(traj["mode"][:-1] == defocusing) * opt.comm_step)
    else:
        mode2_time = 0.0 if ctrl is None else math.nan
    return Result(
        config=config,
        E_bio=totals["E_bio"],
        E_drive=totals["E_drive"],
        E_standby=totals["E_standby"],
        E_net=totals["E_net"],
        t_over=totals["t_over"],
        t_moving=totals["t_moving"],
        t_over_band=totals["t_over_band"],
        H_over=totals["H_over"],
        switches=int(switches),
        mode2_time=mode2_time,
        I_eff_peak=float(traj["I_eff"].max()) if traj else math.nan,
        P_drive_peak=float(traj["P_drive"].max()) if traj else math.nan,
        run_length=opt.stop - opt.start,
        traj=traj,
    )


def run_all(
    files: FmuFiles, overrides: dict | None = None, opt: Options | None = None
) -> dict[str, Result]:
    """The three configurations with the same overrides."""
    return {c: run(files, c, overrides, opt) for c in PAPER_CONFIGS}


def plant_only(files: FmuFiles, plant_values: dict, opt: Options | None = None) -> Result:
    """The plant alone (inputs at their defaults), e.g. for Fig. 9 or the sun-position test."""
    opt = opt or Options()
    with instance(files.plant, "plant_only", plant_values, opt) as fmu:
        return _loop(files, fmu, None, "plant", opt)


@contextmanager
def instance(file: FmuFile, name: str, values: dict, opt: Options, inputs: dict | None = None):
    """An initialised slave (setup, parameters, initialization mode, inputs), freed on exit."""
    fmu = file.instantiate(name)
    ok = False
    try:
        _initialise(fmu, file, values, opt, inputs)
        yield fmu
        ok = True
    finally:
        _free(fmu, terminate=ok)
