"""``python -m experiments bench``: the Python reference vs the FMUs on the design day.

Times the dual-mode design day three ways and checks that they agree:

* the Python reference model (``experiments.reference``), the way the paper's authors
  worked: one Python loop over 0.1 s RK4 substeps;
* the FMUs coupled by the FMPy master at 1 s (the plant substeps internally);
* the plant FMU alone over the whole day in one ``fmi2DoStep`` (Baseline A, the same
  physics minus the controller), which shows the FMU's own cost without the master's
  per-step Python overhead.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from . import reference
from .common import START, STOP
from .master import FmuFiles, Options, run


def time_reference_design_day(config: str = "dual") -> tuple[float, float]:
    """(seconds, E_net in J) of one design day with the Python reference model."""
    t0 = time.perf_counter()
    res = reference.simulate(config, record=False)
    return time.perf_counter() - t0, res.E_net


def time_fmu_design_day(files: FmuFiles, config: str = "dual", repeat: int = 3,
                        opt: Options | None = None) -> tuple[float, float]:
    """(best-of-``repeat`` seconds, E_net in J) of one design day through FMPy."""
    opt = opt or Options(record=False)
    best, e_net = float("inf"), float("nan")
    for _ in range(repeat):
        t0 = time.perf_counter()
        e_net = run(files, config, None, opt).E_net
        best = min(best, time.perf_counter() - t0)
    return best, e_net


def main(rel_tol: float = 1e-3, json_path: str | None = None) -> int:
    """Print timings and ratios (optionally also as JSON); non-zero exit code if the results disagree."""
    files = FmuFiles()
    try:
        t_ref, e_ref = time_reference_design_day("dual")
        t_fmu, e_fmu = time_fmu_design_day(files, "dual")
        t_ref_a, e_ref_a = time_reference_design_day("A")
        whole_day = Options(comm_step=STOP - START, record=False)
        t_fmu_a, e_fmu_a = time_fmu_design_day(files, "A", opt=whole_day)
    finally:
        files.cleanup()
    rows = [
        ("dual-mode, Python reference (0.1 s substeps)", t_ref, e_ref),
        ("dual-mode, FMUs via FMPy master (1 s steps)", t_fmu, e_fmu),
        ("Baseline A, Python reference", t_ref_a, e_ref_a),
        ("Baseline A, plant FMU, one doStep per day", t_fmu_a, e_fmu_a),
    ]
    for label, t, e in rows:
        print(f"{label:<48s} {t * 1e3:10.1f} ms   E_net = {e / 1e3:9.3f} kJ")
    ratio, ratio_a = t_ref / t_fmu, t_ref_a / t_fmu_a
    print(f"speed-up, coupled dual-mode day (incl. Python master overhead): {ratio:8.1f} x")
    print(f"speed-up, plant physics alone (Baseline A, no master overhead):  {ratio_a:8.1f} x")
    ok = abs(e_fmu / e_ref - 1) <= rel_tol and abs(e_fmu_a / e_ref_a - 1) <= rel_tol
    print(f"agreement of E_net within {rel_tol:g} relative: {'yes' if ok else 'NO'} "
          f"(dual {100 * (e_fmu / e_ref - 1):+.4f} %, A {100 * (e_fmu_a / e_ref_a - 1):+.4f} %)")
    if json_path:
        Path(json_path).write_text(json.dumps(
            {"reference_dual_s": t_ref, "fmu_dual_s": t_fmu, "ratio_dual": ratio,
             "reference_A_s": t_ref_a, "fmu_A_s": t_fmu_a, "ratio_A": ratio_a,
             "E_net_reference_dual": e_ref, "E_net_fmu_dual": e_fmu, "agree": ok}, indent=1))
    return 0 if ok else 1
