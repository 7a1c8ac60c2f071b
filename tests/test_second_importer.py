"""A second, independent importer agrees with FMPy (FMI.md item 26): the coupled nominal
design day through the Rust `fmi` crate's importer (tests/importer, the `cosim` program)
equals the FMPy master's (experiments/engine/master.py) to 1e-9 relative, for the three
configurations: the end-of-day figures and the trajectories of beta, u_cmd and E_net at
every communication point."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
RTOL = 1e-9
CONFIGS = {"A": "A", "B": "B", "dual": "dual"}


@pytest.fixture(scope="module")
def cosim() -> Path:
    """Build (or reuse; `cargo test --workspace` has built it) the Rust master."""
    cargo = (
        os.environ.get("CARGO") or shutil.which("cargo") or str(Path.home() / ".cargo/bin/cargo")
    )
    subprocess.run(
        [cargo, "build", "--quiet", "-p", "cosim", "--bin", "cosim"],
        cwd=ROOT,
        check=True,
        timeout=1800,
    )
    exe = ROOT / "target" / "debug" / "cosim"
    assert exe.is_file(), exe
    return exe


def rel_diff(a, b) -> float:
    """max |a - b| / scale, scale the larger magnitude of each pair (floored at the signal's
    largest magnitude times 1e-300, so that exact zeros compare as equal)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = np.maximum(np.maximum(np.abs(a), np.abs(b)), 1e-300)
    return float(np.max(np.abs(a - b) / scale))


@pytest.mark.parametrize("config", list(CONFIGS))
def test_fmi_crate_master_agrees_with_fmpy(cosim, fmu_day, config):
    out = subprocess.run(
        [str(cosim), "--config", config], capture_output=True, text=True, check=True, timeout=600
    )
    rust = json.loads(out.stdout)
    py = fmu_day[config]
    assert rust["steps"] == 36000 and rust["every"] == 1
    figures = {
        "E_net": py.E_net,
        "E_bio": py.E_bio,
        "E_drive": py.E_drive,
        "E_standby": py.E_standby,
        "t_over": py.t_over,
        "t_moving": py.t_moving,
        "mode2_time": py.mode2_time,
        "I_eff_peak": py.I_eff_peak,
    }
    worst = {}
    for name, value in figures.items():
        worst[name] = rel_diff([rust[name]], [value])
    assert rust["switches"] == py.switches
    traj = py.traj
    # The Rust trace is taken after each step: plant values at t_k + 1, and the command
    # held over [t_k, t_k + 1); FMPy records row k at t_k before the plant's step.
    tr = rust["trace"]
    np.testing.assert_array_equal(tr["time"], traj["time"][1:])
    worst["beta(t)"] = rel_diff(tr["beta"], traj["beta"][1:])
    worst["E_net(t)"] = rel_diff(tr["E_net"], traj["E_net"][1:])
    if config != "A":
        worst["u_cmd(t)"] = rel_diff(tr["u_cmd"], traj["u_cmd"][:-1])
    print(
        f"{config}: max relative difference fmi crate vs FMPy: "
        + ", ".join(f"{k} {v:.1e}" for k, v in worst.items())
    )
    bad = {k: v for k, v in worst.items() if not v <= RTOL}
    assert not bad, bad
