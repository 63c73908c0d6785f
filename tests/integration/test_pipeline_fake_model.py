"""The whole chain after the simulations: study -> table -> surrogates -> thresholds -> report,
on the runner's cheap fake simulation (the real model is too slow for this)."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import openpyxl

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "unit"))
from test_runner_support import fake_responses, fake_simulate, fake_study  # noqa: E402

from study.execution.runner import run_study  # noqa: E402
from study.answers.pipeline import after_study  # noqa: E402


def test_study_to_report(tmp_path):
    out = tmp_path / "fake"
    run_study(fake_study(), out, executor="serial", simulate_fn=fake_simulate, responses_fn=fake_responses,
              progress=False)
    written = after_study(out, log=lambda m: None)
    assert {"fit", "thresholds", "html", "excel"} <= set(written)
    fit = json.loads((out / "fit.json").read_text())
    entry = fit["responses"]["y5_shock_peak_mps2"]
    assert entry["best"] in ("prsm", "kriging", "rbfnn")
    thresholds = json.loads((out / "thresholds.json").read_text())
    assert thresholds["kind"] == "obstacle" and len(thresholds["rows"]) == 3
    book = openpyxl.load_workbook(out / "report.xlsx")
    assert "Table 9" in book.sheetnames and "Threshold speeds" in book.sheetnames
    html = (out / "report.html").read_text()
    assert 'id="table-9"' in html
