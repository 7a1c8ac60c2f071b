"""The practitioner's sections of `make paper` (results/paper/): break-even, sensitivity,
miscalibration, noise at the switching instants, calibration, and the provenance of every
figure labelled as the paper's.

One module fixture runs a reduced practitioner study through the FMUs (three sensitivity
parameters, I_sat at 405/450/495 W/m², σ = 50 W/m² at both switching instants); the tests
about the report's text use the committed results/paper/ (summary.json and REPORT.md) and
a report rendered from that summary by the current code.
"""

from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path

import pytest

from experiments.engine.master import Options, merge, run
from experiments.engine.sweep import run_unique, tasks_for_all
from experiments.studies import paper, paper_report, practitioner

REPO = Path(__file__).resolve().parent.parent
RESULTS = REPO / "results" / "paper"
#: The specification lives beside the repository (override with BPV_SPEC_DIR).
SPEC_DIR = Path(os.environ.get("BPV_SPEC_DIR", REPO.parent / "shared" / "spec"))
REDUCED = practitioner.Practice(
    sensitivity=("I_sat_culture", "P_max", "P_standby"),
    miscal_isat=(405.0, 450.0, 495.0),
    noise_sigmas=(0.0, 50.0),
)
#: The crossing check: a simulation at the reported P_max puts dual-mode and A this close,
#: relative to the day's energy (A's gross biological output there).
CROSSING_TOL_PCT = 0.5


@pytest.fixture(scope="module")
def study(plant_fmu, controller_fmu) -> dict:
    """The reduced practitioner study, both phases, through the FMUs on two workers."""
    base, window = merge({}), Options()
    sweep = Options(window.start, window.stop, window.comm_step, record=False)
    first = (
        tasks_for_all("nominal", base, Options(record=True))
        + tasks_for_all("pmax", merge(base, {"plant": {"bio.P_max": paper.PMAX_LOW}}), sweep)
        + practitioner.tasks(base, window, REDUCED)
    )
    res, _ = run_unique(first, "fmu", 2, label="report")
    second = practitioner.verify_tasks(res, base, window, REDUCED)
    res.update(run_unique(second, "fmu", 2, label="verify")[0])
    return practitioner.summarise(res, base, REDUCED)


@pytest.fixture(scope="module")
def committed() -> dict:
    return json.loads((RESULTS / "summary.json").read_text())


def _numbers_finite(x, path="") -> list[str]:
    """Paths of every number in x that is not finite (bools and strings skipped)."""
    if isinstance(x, dict):
        return [p for k, v in x.items() for p in _numbers_finite(v, f"{path}.{k}")]
    if isinstance(x, list):
        return [p for i, v in enumerate(x) for p in _numbers_finite(v, f"{path}[{i}]")]
    if isinstance(x, (int, float)) and not isinstance(x, bool) and not math.isfinite(x):
        return [path]
    return []


def _check_keys(s: dict, params: tuple) -> None:
    for k in ("P_max_vs_A", "P_max_vs_B", "P_standby_vs_A"):
        assert isinstance(s["break_even"][k], float) and math.isfinite(s["break_even"][k]), k
        assert s["break_even"][k] > 0, (k, s["break_even"][k])
    assert [r["param"] for r in s["sensitivity"]] == list(params)
    for r in s["sensitivity"]:
        for side in ("minus", "plus"):
            for k in ("value", "dE_net_dual_kJ", "d_gain_vs_A_pp", "d_gain_vs_B_pp"):
                assert math.isfinite(r[side][k]), (r["param"], side, k)
    for k in ("miscalibration", "noise_switching", "calibration"):
        assert s[k], k
    bad = _numbers_finite(
        {
            k: s[k]
            for k in (
                "break_even",
                "sensitivity",
                "miscalibration",
                "noise_switching",
                "calibration",
            )
        }
    )
    assert not bad, bad


def test_summary_has_every_key_with_finite_values(study):
    _check_keys(study, REDUCED.sensitivity)


def test_committed_summary_has_every_key_with_finite_values(committed):
    _check_keys(committed, practitioner.Practice().sensitivity)


def test_break_even_verified_at_the_crossing(study):
    """The verification runs of the study itself sit on the crossing."""
    for which in ("P_max_vs_A", "P_max_vs_B", "P_standby_vs_A"):
        v = study["break_even"]["verification"][which]
        assert abs(v["difference_pct_of_day"]) <= CROSSING_TOL_PCT, (which, v)
    # The two-point lines really are lines: E_bio in proportion to P_max.
    assert study["break_even"]["linearity_rel_dev"] < 1e-9


def test_committed_break_even_crosses_where_summary_says(fmu_files, committed):
    """One simulation per configuration at the committed P_max: dual-mode = A there."""
    p = committed["break_even"]["P_max_vs_A"]
    opt = Options(record=False)
    d, a = (run(fmu_files, c, {"plant": {"bio.P_max": p}}, opt) for c in ("dual", "A"))
    assert abs(d.E_net - a.E_net) <= CROSSING_TOL_PCT / 100 * a.E_bio, (
        p,
        d.E_net,
        a.E_net,
        a.E_bio,
    )
    # And not on either side of it by accident: 10 % off P_max the difference is clearly signed.
    lo = {c: run(fmu_files, c, {"plant": {"bio.P_max": 0.9 * p}}, opt) for c in ("dual", "A")}
    assert lo["dual"].E_net < lo["A"].E_net - CROSSING_TOL_PCT / 100 * lo["A"].E_bio


def _signs(rows: list[dict]) -> None:
    r = {x["param"]: x for x in rows}
    m, p = r["I_sat_culture"]["minus"], r["I_sat_culture"]["plus"]
    # A saturating culture that saturates sooner punishes the strategies that do not defocus.
    assert m["d_gain_vs_A_pp"] > 0 > p["d_gain_vs_A_pp"]
    assert m["d_gain_vs_B_pp"] > 0 > p["d_gain_vs_B_pp"]
    m, p = r["P_max"]["minus"], r["P_max"]["plus"]
    assert m["dE_net_dual_kJ"] < 0 < p["dE_net_dual_kJ"]
    assert m["d_gain_vs_A_pp"] < 0 < p["d_gain_vs_A_pp"]  # parasitics weigh less
    m, p = r["P_standby"]["minus"], r["P_standby"]["plus"]
    assert m["dE_net_dual_kJ"] > 0 > p["dE_net_dual_kJ"]
    assert m["d_gain_vs_A_pp"] > 0 > p["d_gain_vs_A_pp"]  # A has no standby
    assert m["d_gain_vs_B_pp"] < 0 < p["d_gain_vs_B_pp"]  # the same loss on both trackers


def test_sensitivity_signs(study):
    _signs(study["sensitivity"])


def test_committed_sensitivity_signs(committed):
    _signs(committed["sensitivity"])


# --------------------------------------------------------------------------- provenance

NUMBER = re.compile(r"\d+(?:\.\d+)?")


def _numbers(text: str) -> set[float]:
    return {float(x) for x in NUMBER.findall(text)}


def printed_numbers() -> set[float]:
    """The numbers MODEL.md section 10 lists as printed by the paper (the quantity and paper
    columns of its table, without the implied cell, and its sentence on what the paper also
    reports), plus figures MODEL.md quotes as the paper's elsewhere (`the paper's "…"`)."""
    path = SPEC_DIR / "MODEL.md"
    if not path.is_file():
        pytest.skip(f"{path} not found (set BPV_SPEC_DIR to the specification's directory)")
    text = path.read_text()
    section = text.split("\n## 10.")[1].split("\n## ")[0]
    out: set[float] = set()
    for line in section.splitlines():
        if line.startswith("|") and not line.startswith("|---"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            out |= {x for c in cells[:2] if "*implied*" not in c for x in _numbers(c)}
    also = re.search(r"The paper also reports([^.]*(?:\.\d[^.]*)*)\.", section)
    assert also, "MODEL.md section 10 no longer says what else the paper reports"
    out |= _numbers(also.group(1))
    for quoted in re.findall(r"the paper's \"([^\"]+)\"", text):
        out |= _numbers(quoted)
    return out


def paper_values(report: str) -> list[tuple[float, str]]:
    """Every number the report labels as the paper's: cells of a "paper" column, a number
    tagged "(paper)", and "the paper's <number>"."""
    found = []
    header = None
    for line in report.splitlines():
        if not line.startswith("|"):
            header = None
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None:
            header = [i for i, c in enumerate(cells) if c == "paper" or c.endswith(", paper")]
            continue
        if line.startswith("|---"):
            continue
        for i in header:
            found += [(x, line) for x in _numbers(cells[i])]
    for m in re.finditer(r"(\d+(?:\.\d+)?)\s*(?:[^\s\d()|]+\s*){0,2}\(paper\)", report):
        found.append((float(m.group(1)), m.group(0)))
    for m in re.finditer(r"paper's\s+(?:[a-z-]+\s+){0,2}[±+−-]?(\d+(?:\.\d+)?)", report):
        found.append((float(m.group(1)), m.group(0)))
    return found


def _check_provenance(report: str) -> None:
    printed = printed_numbers()
    values = paper_values(report)
    assert len(values) >= 20, (
        f"only {len(values)} paper values found: the parser lost the report's format"
    )
    unlisted = [(x, where) for x, where in values if x not in printed]
    assert not unlisted, unlisted


def test_printed_numbers_parse():
    printed = printed_numbers()
    assert {
        1482.6,
        6.3,
        14.9,
        126.0,
        5.28,
        3.08,
        571.0,
        1554.2,
        0.54,
        13.9,
        27.1,
        98.1,
        0.21,
        9.5,
    } <= printed
    assert 1394.7 not in printed and 1393.7 not in printed and 4.24 not in printed


def test_committed_report_labels_only_printed_values_as_the_papers():
    _check_provenance((RESULTS / "REPORT.md").read_text())


def test_rendered_report_labels_only_printed_values_as_the_papers(committed, tmp_path):
    path = paper_report.write_report(committed, tmp_path, 0, "fmu", "the nominal day.")
    text = path.read_text()
    _check_provenance(text)
    for heading in (
        "## For a practitioner",
        "## Break-even power density and standby",
        "## One-at-a-time sensitivity",
        "## Miscalibrated controller",
        "## Noise where it matters",
        "## Calibration note (Fig. 6)",
    ):
        assert heading in text, heading
    # The report's own Baseline A figures stay out of the paper column.
    assert "| not printed | 1394.7 kJ (implied by the paper) |" in text
