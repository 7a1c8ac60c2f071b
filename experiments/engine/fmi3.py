"""The FMI 3.0 archives (``target/fmu/fmi3/``) through the project's own master.

Each FMI 3.0 archive is its FMI 2.0 twin's model with the other standard's C API: the
same variables, names and value references. :class:`Fmi3Slave` puts FMPy's
``FMU3Slave`` behind the FMI 2.0 calls :mod:`experiments.engine.master` makes (the same
names and arguments, the raw entry points its loops call included), so the Gauss–Seidel
loop that runs the FMI 2.0 FMUs runs the FMI 3.0 ones unchanged, and any difference
in the results is the C face's.

    files = fmi3_files(FmuFiles())        # the same FMUs, FMI 3.0 archives
    run(files, "dual")
"""

from __future__ import annotations

import copy
import ctypes
import shutil
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave

from ..common import FMU_DIR
from .master import FmuFile, FmuFiles

#: Where the packager writes the FMI 3.0 archives, under the FMI 2.0 ones' names.
FMI3_DIR = FMU_DIR / "fmi3"


class Fmi3Slave:
    """An instantiated ``FMU3Slave`` answering the FMI 2.0 calls of the master:
    ``setupExperiment`` is kept for ``fmi3EnterInitializationMode``, Real is Float64,
    Integer is Int32, and ``_functions["fmi2DoStep"]`` etc. call the FMI 3.0 functions
    with FMI 2.0's arguments (``nValues`` = ``nValueReferences``, the four results of
    ``fmi3DoStep`` into buffers of this slave)."""

    def __init__(self, slave: FMU3Slave):
        self.slave = slave
        self.component = slave.component
        f = slave._functions
        do_step, get_f, set_f, get_i = (
            f["fmi3DoStep"],
            f["fmi3GetFloat64"],
            f["fmi3SetFloat64"],
            f["fmi3GetInt32"],
        )
        self.event, self.terminate_simulation, self.early = (
            ctypes.c_bool(),
            ctypes.c_bool(),
            ctypes.c_bool(),
        )
        self.last_successful_time = ctypes.c_double()
        results = (
            ctypes.byref(self.event),
            ctypes.byref(self.terminate_simulation),
            ctypes.byref(self.early),
            ctypes.byref(self.last_successful_time),
        )
        self._functions = {
            "fmi2DoStep": lambda c, t, h, no_prior: do_step(c, t, h, bool(no_prior), *results),
            "fmi2GetReal": lambda c, vr, n, values: get_f(c, vr, n, values, n),
            "fmi2SetReal": lambda c, vr, n, values: set_f(c, vr, n, values, n),
            "fmi2GetInteger": lambda c, vr, n, values: get_i(c, vr, n, values, n),
        }
        self._experiment = {"startTime": 0.0, "stopTime": None, "tolerance": None}

    def setupExperiment(self, tolerance=None, startTime=0.0, stopTime=None):
        self._experiment = {"startTime": startTime, "stopTime": stopTime, "tolerance": tolerance}

    def enterInitializationMode(self):
        self.slave.enterInitializationMode(**self._experiment)

    def exitInitializationMode(self):
        self.slave.exitInitializationMode()

    def getReal(self, vr):
        return self.slave.getFloat64(vr)

    def setReal(self, vr, values):
        self.slave.setFloat64(vr, values)

    def getInteger(self, vr):
        return self.slave.getInt32(vr)

    def setInteger(self, vr, values):
        self.slave.setInt32(vr, values)

    def getBoolean(self, vr):
        return self.slave.getBoolean(vr)

    def setBoolean(self, vr, values):
        self.slave.setBoolean(vr, values)

    def getString(self, vr):
        return self.slave.getString(vr)

    def setString(self, vr, values):
        self.slave.setString(vr, values)

    def doStep(
        self,
        currentCommunicationPoint,
        communicationStepSize,
        noSetFMUStatePriorToCurrentPoint=True,
    ):
        return self.slave.doStep(
            currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint
        )

    def terminate(self):
        self.slave.terminate()

    def freeInstance(self):
        self.slave.freeInstance()


class Fmi3File(FmuFile):
    """An FMI 3.0 archive, extracted once, with the interface of its FMI 2.0 twin (the
    same names and value references; the types under FMI 2.0's names, as the master
    reads them)."""

    def __init__(self, path: Path | str, twin: FmuFile, unzipdir: Path | str | None = None):
        self.path = Path(path)
        if not self.path.is_file():
            raise FileNotFoundError(
                f"FMU not found: {self.path} (build it with the packager first)"
            )
        self.md = read_model_description(str(self.path))
        if self.md.fmiVersion != "3.0":
            raise ValueError(f"{self.path} is FMI {self.md.fmiVersion}, not 3.0")
        self.twin = twin
        self.iface, self.vars, self.identifier = twin.iface, twin.vars, twin.identifier
        self.dir = extract(str(self.path), unzipdir=unzipdir)

    def instantiate(self, name: str) -> Fmi3Slave:
        slave = FMU3Slave(
            guid=self.md.instantiationToken,
            unzipDirectory=str(self.dir),
            modelIdentifier=self.identifier,
            instanceName=name,
        )
        slave.instantiate(loggingOn=False)
        return Fmi3Slave(slave)

    def cleanup(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)


def fmi3_files(
    files: FmuFiles, fmi3_dir: Path | str = FMI3_DIR, root: Path | str | None = None
) -> FmuFiles:
    """``files`` with each FMU replaced by its FMI 3.0 twin of the same file name in
    ``fmi3_dir`` (extracted into ``root/<fmu>3`` if given); ``files`` stays usable."""
    twins = copy.copy(files)
    for key in ("plant", "controller", "weather", "thermal"):
        file = getattr(files, key)
        if file is not None:
            sub = Path(root) / f"{key}3" if root is not None else None
            setattr(twins, key, Fmi3File(Path(fmi3_dir) / file.path.name, file, sub))
    return twins
