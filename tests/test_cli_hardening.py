"""The command line and the executor under abuse:
ratios without a base, integers beyond 32 bits, FIFOs, silent schedulers, broken
resume files, interrupted writes, ignored options and the messages of failures."""

from __future__ import annotations

import io
import json
import math
import os
import socket
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from experiments.__main__ import cli, main
from experiments.common import REPO, fmt_or_na, gain_pct, write_atomic
from experiments.engine import executor
from experiments.engine.master import check_overrides, coerce, parse_set, refuse_configured

# ------------------------------------------------------------------ 7: ratios


def test_ratios_without_a_positive_base_are_nan_and_print_as_na():
    assert math.isnan(gain_pct(1.0, 0.0)) and math.isnan(gain_pct(1.0, -5.0))
    assert gain_pct(110.0, 100.0) == pytest.approx(10.0)
    assert fmt_or_na(math.nan, "{:.1f} %") == "n/a" and fmt_or_na(2.0, "{:.1f} %") == "2.0 %"


def test_run_where_tracking_never_exceeds_i_sat_prints_na(
    run_into, capsys, plant_fmu, controller_fmu
):
    res = run_into(["--set", "plant.bio.I_sat=2000", "--start", "43200", "--stop", "43260"])
    assert res["B"].H_over == 0.0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.startswith("dose reduction, dual vs B"))
    assert "n/a" in line, line
    assert "wrote" in out


@pytest.mark.parametrize(
    "window",
    [
        ["--start", "43200", "--stop", "43200"],
        ["--start", "43200", "--stop", "40000"],
        ["--start", "nan"],
    ],
)
def test_a_window_without_a_run_is_refused_not_divided_by(plant_fmu, capsys, window):
    # The duty cycle is t_moving over the run's length.
    assert cli(["run", *window]) == 2
    assert "stop must be after start" in capsys.readouterr().err


# ------------------------------------------------------------------ 8: 32-bit integers


@pytest.mark.parametrize(
    "name, value",
    [
        ("site.day_of_year", "4294967468"),
        ("sensor.noise_seed", "4294967303"),
        ("sensor.noise_seed", "-2147483649"),
        ("site.day_of_year", "367"),
        ("site.day_of_year", "0"),
    ],
)
def test_integers_beyond_their_range_are_refused_naming_the_variable(plant_fmu, name, value):
    with pytest.raises(ValueError, match=rf"{name} = {value}: must lie in \["):
        check_overrides(parse_set([f"plant.{name}={value}"]))


def test_integers_within_range_keep_every_digit(plant_fmu):
    from experiments.engine import interface

    var = interface.var("plant", "sensor.noise_seed")
    assert coerce(var, "2147483647") == 2**31 - 1
    assert coerce(var, "-2147483648") == -(2**31)
    assert coerce(var, "12.0") == 12


def test_run_refuses_a_wrapping_integer_before_simulating(plant_fmu, capsys):
    assert cli(["run", "--set", "plant.site.day_of_year=4294967468"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "site.day_of_year = 4294967468" in err, err


# ------------------------------------------------------------------ 9: FIFO


def test_run_weather_fifo_is_refused_at_once(tmp_path, capsys):
    fifo = tmp_path / "w.csv"
    os.mkfifo(fifo)
    t0 = time.monotonic()
    with pytest.raises(SystemExit):
        main(["run", "--thermal", "--weather", str(fifo)])
    assert time.monotonic() - t0 < 10
    assert "not a regular file" in capsys.readouterr().err


# ------------------------------------------------------------------ 15: silent scheduler


def test_a_scheduler_that_never_answers_is_an_error_within_the_deadline():
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    accepted = []
    stop = threading.Event()

    def accept():
        server.settimeout(0.2)
        while not stop.is_set():
            try:
                accepted.append(server.accept()[0])  # held open, never answered
            except OSError:
                pass

    threading.Thread(target=accept, daemon=True).start()
    address = f"tcp://127.0.0.1:{server.getsockname()[1]}"
    t0 = time.monotonic()
    try:
        with pytest.raises((TimeoutError, ConnectionError), match=address):
            executor.connect(address, timeout=2.0)
    finally:
        stop.set()
        for c in accepted:
            c.close()
        server.close()
    assert time.monotonic() - t0 < 15


# ------------------------------------------------------------------ 16: resume lines


def _double(item, paths):
    return item * 2


def test_malformed_resume_lines_are_skipped_reported_and_run_again(tmp_path, capsys):
    resume = tmp_path / "r.jsonl"
    executor.execute(_double, [1, 2, 3], workers=1, resume=resume)
    lines = resume.read_text().splitlines()
    good = json.loads(lines[0])
    null = dict(json.loads(lines[1]), result=None)
    resume.write_text(
        "\n".join([json.dumps(good), "[1, 2]", json.dumps(null), "42", "{torn"]) + "\n"
    )
    capsys.readouterr()
    calls = []

    def counted(item, paths):
        calls.append(item)
        return item * 2

    assert executor.execute(counted, [1, 2, 3], workers=1, resume=resume) == [2, 4, 6]
    assert sorted(calls) == [2, 3]  # the null result's task and the missing one
    err = capsys.readouterr().err
    assert "line 2" in err and "line 3" in err and "line 4" in err and "skipped" in err, err


# ------------------------------------------------------------------ 17: atomic writes


def test_an_interrupted_write_leaves_the_old_file_whole(tmp_path, monkeypatch):
    target = tmp_path / "summary.json"
    target.write_text("old")

    def interrupted(src, dst):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_atomic(target, "new " * 1000)
    assert target.read_text() == "old"
    assert list(tmp_path.iterdir()) == [target]  # no temporary left behind


def test_trajectories_are_never_left_truncated(tmp_path, monkeypatch):
    from experiments.common import Result
    from experiments.studies import design_day

    traj = {"time": np.arange(3.0), "I_eff": np.ones(3)}
    res = {
        c: Result(
            config=c,
            E_bio=0,
            E_drive=0,
            E_standby=0,
            E_net=0,
            t_over=0,
            t_moving=0,
            t_over_band=0,
            H_over=0,
            switches=0,
            mode2_time=0,
            I_eff_peak=1,
            P_drive_peak=0,
            run_length=2,
            traj=traj,
        )
        for c in ("A", "B", "dual")
    }
    path = tmp_path / "trajectories.csv"
    design_day.write_trajectories(res, path)
    whole = path.read_text()
    real_savetxt = np.savetxt

    def savetxt_cut_by_ctrl_c(fname, *a, **k):
        buf = io.StringIO()
        real_savetxt(buf, *a, **k)
        half = buf.getvalue()[: len(buf.getvalue()) // 2]
        if hasattr(fname, "write"):
            fname.write(half)
        else:
            Path(fname).write_text(half)
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "savetxt", savetxt_cut_by_ctrl_c)
    with pytest.raises(KeyboardInterrupt):
        design_day.write_trajectories(res, path)
    assert path.read_text() == whole


# ------------------------------------------------------------------ 18: ignored options


@pytest.mark.parametrize(
    "extra", [["--scheduler", "local:1"], ["--resume", "r.jsonl"], ["--workers", "1"]]
)
def test_run_coupled_refuses_options_it_would_ignore(extra, capsys):
    with pytest.raises(SystemExit):
        main(["run", "--thermal", *extra])
    assert "would be ignored" in capsys.readouterr().err


@pytest.mark.parametrize("item", ["controller.strategy=tracking", "plant.mount.type=fixed"])
def test_overriding_what_the_configurations_set_is_refused(item):
    with pytest.raises(ValueError, match="cannot be overridden: each configuration sets it"):
        refuse_configured(parse_set([item]))


# ------------------------------------------------------------------ 19: messages


def test_a_failed_run_does_not_terminate_the_failed_instances(fmu_files, capfd):
    from experiments.engine.master import run

    # Whichever error the refused value raises: the test is about the cleanup after it.
    with pytest.raises(Exception):  # noqa: B017
        run(fmu_files, "dual", {"plant": {"array.P": 1e9}})
    out = capfd.readouterr()
    assert "illegal call sequence" not in out.out + out.err, out


def test_bad_arguments_are_one_line_errors(plant_fmu, capsys):
    assert cli(["run", "--set", "plant.no_such_variable=1"]) == 2
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err and err.count("\n") == 0 and "no_such_variable" in err, err


def test_local_scheduler_is_bounded_by_the_machine(capsys):
    with pytest.raises(SystemExit):
        main(["paper", "--scheduler", "local:100000"])
    assert "at most" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["paper", "--workers", "0"])
    with pytest.raises(ValueError, match="at most"):
        executor.execute(_double, [1], scheduler="local:100000")


# ------------------------------------------------------------------ 20: README


def test_readme_warns_about_plain_tcp_and_shows_tls():
    text = (REPO / "README.md").read_text()
    assert "run code on every worker" in text
    assert "distributed.security.Security" in text and "tls://" in text
