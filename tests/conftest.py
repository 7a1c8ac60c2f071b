"""Shared fixtures: the packaged FMUs (required: `make test` builds them first), their
extracted files, and the design day simulated once per session by FMUs and reference."""

from __future__ import annotations

from pathlib import Path

import pytest

from experiments.__main__ import main
from experiments.common import CONTROLLER_FMU, PLANT_FMU, REPO
from experiments.engine.master import FmuFiles, Options, run
from experiments.reference import model as reference


def _require(path: Path) -> Path:
    if not path.is_file():
        pytest.fail(
            f"{path.relative_to(REPO)} is missing: build the FMUs first "
            f"(`cargo run --release -p build-fmu`, or `make test` which does it)",
            pytrace=False,
        )
    return path


@pytest.fixture(scope="session")
def plant_fmu() -> Path:
    """Path of target/fmu/BpvPlant.fmu (fails the test if it has not been built)."""
    return _require(PLANT_FMU)


@pytest.fixture(scope="session")
def controller_fmu() -> Path:
    """Path of target/fmu/BpvController.fmu (fails the test if it has not been built)."""
    return _require(CONTROLLER_FMU)


@pytest.fixture(scope="session")
def fmu_files(plant_fmu, controller_fmu, tmp_path_factory):
    """Both FMUs extracted once for the whole session."""
    files = FmuFiles(plant_fmu, controller_fmu, root=tmp_path_factory.mktemp("fmus"))
    yield files
    files.cleanup()


@pytest.fixture(scope="session")
def fmu_day(fmu_files):
    """The nominal design day through the FMUs: {"A", "B", "dual"} -> Result (recorded, 1 s)."""
    opt = Options(record=True)
    return {c: run(fmu_files, c, None, opt) for c in ("A", "B", "dual")}


@pytest.fixture(scope="session")
def reference_day():
    """The nominal design day with the Python reference model (about 15 s)."""
    return reference.design_day(record=True)


@pytest.fixture
def run_into(tmp_path, monkeypatch):
    """`experiments.__main__.main(["run", ..., "--out", tmp_path])`: the design day's
    results, written into tmp_path instead of results/."""
    from experiments.engine import runner

    plain = runner.run
    captured = {}

    def wrapped(study, args):
        captured["res"] = plain(study, args)
        return captured["res"]

    monkeypatch.setattr(runner, "run", wrapped)

    def call(args):
        assert main(["run", *args, "--out", str(tmp_path)]) == 0
        return captured["res"]

    return call
