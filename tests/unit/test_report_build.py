"""``run-study report`` and ``build_report``: where the files go, bad input (exit 2), and folders
that hold only the required files."""
from __future__ import annotations

import csv
import json

import openpyxl
import pytest
from test_report_data import write_road_study, write_timeseries, write_wall_study

from study.cli import main
from study.commands.report import default_out
from study.shared.errors import InputError
from study.report.build import build_report

OPTIONAL = ("test.csv", "fit.json", "thresholds.json", "passability.json", "verification.json", "assumptions.json")


def _bare(d, study_type=None):
    """Keep only study.json and table.csv in the folder."""
    for name in OPTIONAL:
        (d / name).unlink(missing_ok=True)
    if study_type:
        meta = json.loads((d / "study.json").read_text())
        meta["study_type"] = study_type
        (d / "study.json").write_text(json.dumps(meta))
    return d


def test_one_folder_gets_its_own_report(tmp_path, capsys):
    d = write_wall_study(tmp_path)
    assert main(["report", str(d)]) == 0
    assert (d / "report.html").is_file() and (d / "report.xlsx").is_file() and (d / "tables" / "table-10.csv").is_file()
    assert "report.html" in capsys.readouterr().out


def test_several_folders_make_one_combined_report(tmp_path):
    wall = write_wall_study(tmp_path)
    road = _bare(write_road_study(tmp_path))
    out = tmp_path / "combined"
    assert main(["report", str(road), str(wall), "--out", str(out)]) == 0
    sheets = openpyxl.load_workbook(out / "report.xlsx").sheetnames
    assert {"Table 6", "Table 10", "Table 17", "Runs (uneven_road)", "Runs (wall)"} <= set(sheets)
    assert default_out([road, wall]) == tmp_path.resolve() / "combined_report"


def _truncate_study_json(d):
    (d / "study.json").write_text('{"name": "wall",')
    return d


@pytest.mark.parametrize("break_folder, expected", [
    (lambda d: d / "missing", "study folder not found"),
    (lambda d: (d / "table.csv").unlink() or d, "table.csv not found"),
    (_truncate_study_json, "study.json:1:17: <file>: malformed JSON"),
])
def test_bad_input_exits_2_with_the_problem(tmp_path, capsys, break_folder, expected):
    d = break_folder(write_wall_study(tmp_path))
    assert main(["report", str(d)]) == 2
    assert expected in capsys.readouterr().err


def test_problems_of_every_folder_are_reported_together(tmp_path):
    with pytest.raises(InputError) as exc:
        build_report([tmp_path / "a", tmp_path / "b"], tmp_path / "out")
    assert len(exc.value.problems) == 2


def test_bare_folder_reports_what_is_missing_and_invents_nothing(tmp_path):
    d = _bare(write_road_study(tmp_path))
    written = build_report([d], d)
    sheets = openpyxl.load_workbook(written["excel"]).sheetnames
    assert sheets == ["Notes", "Fidelity", "Paper side by side", "Table 1", "Table 6", "Model summary", "Runs",
                      "Assumptions", "Provenance"]
    html = written["html"].read_text()
    for text in ("no fit.json", "no thresholds.json", "no test.csv", "Table 14 is not shown", "Table 7 is not shown"):
        assert text in html
    assert 'id="table-14"' not in html and 'id="figure-surfaces' not in html and 'id="headline-' not in html


def test_other_study_type_lists_its_training_points(tmp_path):
    d = _bare(write_wall_study(tmp_path), study_type="other")
    written = build_report([d], d)
    assert "Training points" in openpyxl.load_workbook(written["excel"]).sheetnames
    with open(written["tables"] / "training-points.csv", newline="") as f:
        rows = [r for r in csv.reader(f) if not r[0].startswith("#")]
    assert rows[0][:3] == ["point", "height_m", "speed_kmh"] and len(rows) == 1 + 48


def test_run_report_of_one_run_folder(tmp_path, capsys):
    """run-study report --run: the four figures of a run; its absorbed power is the index's."""
    import re

    import numpy as np

    from study.metrics.absorbed_power import absorbed_power_time
    from study.shared.tables import read_timeseries

    run = tmp_path / "run"
    run.mkdir()
    write_timeseries(run / "timeseries.csv", seed=4)
    assert main(["report", "--run", str(run)]) == 0
    html = (run / "run_report.html").read_text()
    assert capsys.readouterr().out.strip() == f"run report: {run / 'run_report.html'}"
    for what in ("seat", "psd", "wheel-loads", "absorbed-power"):
        assert f'id="figure-run-{what}-run"' in html, what
    ts = read_timeseries(run / "timeseries.csv")
    expected = absorbed_power_time(ts["driver_az_mps2"], 500.0)
    stated = float(re.search(r"running mean at the end of the record is ([0-9.e+-]+) W", html).group(1))
    assert stated == np.float64(float(f"{expected:.3g}"))
    assert main(["report", "--run", str(tmp_path)]) == 2  # no timeseries.csv: bad input
    assert "no timeseries.csv" in capsys.readouterr().err
