"""The Excel workbook and the CSV tables of the report: sheet names, shapes, values equal to the
study table, frozen headers, units, number formats, outcome marks and native charts."""
from __future__ import annotations

import csv
import json
import re

import openpyxl
import pytest
from test_report_data import (
    ROAD_FAILED, ROAD_RESPONSES, TRENCH_OUTCOMES, TRENCH_SPEEDS, TRENCH_WIDTHS, WALL_HEIGHTS, WALL_SPEEDS,
    built_reports, read_table_csv, write_road_study, write_wall_study,
)

from study.report.excel import FIRST_DATA_ROW, HEADER_ROW

FAILED_FILL, NOT_PASSED_FILL = "FBE1E1", "FDF0D2"


@pytest.fixture(scope="module")
def reports(tmp_path_factory):
    return built_reports(tmp_path_factory)


def _workbook(reports, name):
    return openpyxl.load_workbook(reports[name]["excel"])


def _block(ws, n_rows, n_cols, first_col=1):
    return [[ws.cell(row=FIRST_DATA_ROW + i, column=first_col + j).value for j in range(n_cols)] for i in range(n_rows)]


def _fill(c):
    return c.fill.fgColor.rgb[-6:] if c.fill and c.fill.fill_type == "solid" else None


def test_sheet_names_follow_the_paper(reports):
    road, trench, wall = (_workbook(reports, n).sheetnames for n in ("road", "trench", "wall"))
    assert road[0] == "Notes"
    for sheet in ("Table 1", "Table 6", "Table 7", "Table 8", "Table 11", "Table 12", "Table 13", "Table 14",
                  "Table 15", "Threshold speeds"):
        assert sheet in road
    assert {"Table 9", "Table 10", "Table 16", "Table 17"}.isdisjoint(road)
    assert {"Notes", "Table 1", "Table 9", "Table 16", "Threshold speeds"} <= set(trench)
    assert {"Notes", "Table 1", "Table 10", "Table 17", "Threshold speeds"} <= set(wall)
    assert "Table 7" not in trench  # no passability.json in the trench folder: no sheet, no numbers


@pytest.mark.parametrize("study, sheet, sizes, speeds, size", [
    ("trench", "Table 9", TRENCH_WIDTHS, TRENCH_SPEEDS, "width_m"),
    ("wall", "Table 10", WALL_HEIGHTS, WALL_SPEEDS, "height_m"),
])
def test_grid_sheet_is_the_pivoted_study_table(reports, study, sheet, sizes, speeds, size):
    ws = _workbook(reports, study)[sheet]
    rows = read_table_csv(reports[study]["dir"] / "table.csv")
    expected = {(float(r[size]), float(r["speed_kmh"])): (float(r["y5_shock_peak_mps2"]) if r["y5_shock_peak_mps2"] else None)
                for r in rows}
    header = [ws.cell(row=HEADER_ROW, column=2 + j).value for j in range(len(speeds))]
    assert header == pytest.approx(speeds)
    assert ws.cell(row=HEADER_ROW, column=2 + len(speeds)).value is None
    labels = [ws.cell(row=FIRST_DATA_ROW + i, column=1).value for i in range(len(sizes))]
    assert labels == pytest.approx(sizes)
    assert ws.cell(row=FIRST_DATA_ROW + len(sizes), column=2).value is None  # exactly len(sizes) rows
    values = _block(ws, len(sizes), len(speeds), first_col=2)
    for i, s in enumerate(sizes):
        for j, v in enumerate(speeds):
            assert values[i][j] == (pytest.approx(expected[(s, v)]) if expected[(s, v)] is not None else None)
    assert ws.freeze_panes == f"B{FIRST_DATA_ROW}"
    assert "[m]" in ws.cell(row=HEADER_ROW, column=1).value and "[km/h]" in ws.cell(row=HEADER_ROW, column=1).value
    assert len(ws._charts) == 1 and len(ws._charts[0].series) == len(sizes)


def test_grid_sheet_marks_runs_that_did_not_complete(reports):
    ws = _workbook(reports, "trench")["Table 9"]
    for (width, speed), (outcome, reason) in TRENCH_OUTCOMES.items():
        c = ws.cell(row=FIRST_DATA_ROW + TRENCH_WIDTHS.index(width), column=2 + TRENCH_SPEEDS.index(speed))
        assert _fill(c) == (FAILED_FILL if outcome == "failed" else NOT_PASSED_FILL)
        assert reason in c.comment.text
    footnotes = [ws.cell(row=r, column=1).value or "" for r in range(FIRST_DATA_ROW + 8, FIRST_DATA_ROW + 14)]
    assert sum("did not pass" in f for f in footnotes) == 2 and sum(" failed: " in f for f in footnotes) == 1


def test_table_6_has_one_row_per_training_sample(reports):
    ws = _workbook(reports, "road")["Table 6"]
    rows = read_table_csv(reports["road"]["dir"] / "table.csv")
    header = [ws.cell(row=HEADER_ROW, column=j).value for j in range(1, ws.max_column + 1)]
    names = ["speed_kmh", "gd_n0_m3", *ROAD_RESPONSES]
    assert header[:7] == ["Point", "Speed [km/h]", "Roughness Gd(n0) [m³]", "y1 driver total weighted RMS [m/s²]",
                          "y2 driver vertical weighted RMS [m/s²]", "y3 wheel-1 dynamic travel RMS [mm]",
                          "y4 gunner total weighted RMS [m/s²]"]
    block = _block(ws, 41, 7)
    assert block[40] == [None] * 7 or str(block[40][0]).startswith(("a:", "b:"))
    for got, row in zip(block[:40], rows):
        assert str(got[0]).split(" ")[0] == row["point"]
        scale = [1000.0 if n == "y3_travel_rms_m" else 1.0 for n in names]  # y3 shown in mm
        assert got[1:] == [pytest.approx(float(row[n]) * k) if row[n] else None for n, k in zip(names, scale)]
    assert ws.freeze_panes == f"A{FIRST_DATA_ROW}"
    assert ws.cell(row=FIRST_DATA_ROW, column=2).number_format == "0.0"
    assert ws.cell(row=FIRST_DATA_ROW, column=3).number_format == "0.000E+00"


def test_table_6_marks_failed_runs_with_their_reason(reports):
    ws = _workbook(reports, "road")["Table 6"]
    marked = {}
    for i in range(40):
        c = ws.cell(row=FIRST_DATA_ROW + i, column=1)
        assert c.value == i + 1 and c.data_type == "n"  # the point: a number, not text
        if _fill(c):
            marked[str(c.value)] = c
    assert set(marked) == set(ROAD_FAILED)
    for point, c in marked.items():
        assert _fill(c) == FAILED_FILL and re.match(r"\([a-z]\) ", c.comment.text) and ROAD_FAILED[point] in c.comment.text
    notes = " ".join(str(ws.cell(row=r, column=1).value) for r in range(FIRST_DATA_ROW + 41, FIRST_DATA_ROW + 43))
    assert all(reason in notes for reason in ROAD_FAILED.values())


def test_accuracy_sheets_equal_fit_json(reports):
    wb = _workbook(reports, "road")
    fit = json.loads((reports["road"]["dir"] / "fit.json").read_text())["responses"]
    for sheet, metric in (("Table 14", "r2"), ("Table 15", "rel_rmse")):
        ws = wb[sheet]
        assert [ws.cell(row=HEADER_ROW, column=j).value for j in range(2, 6)] == ["y1", "y2", "y3", "y4"]
        for i, model in enumerate(("prsm", "kriging", "rbfnn")):
            got = [ws.cell(row=FIRST_DATA_ROW + i, column=2 + k).value for k in range(4)]
            assert got == pytest.approx([fit[r][model][metric] for r in ROAD_RESPONSES])
    assert "RMSE / mean(y)" in wb["Table 15"].cell(row=2, column=1).value
    for study, sheet in (("trench", "Table 16"), ("wall", "Table 17")):
        ws = _workbook(reports, study)[sheet]
        fit = json.loads((reports[study]["dir"] / "fit.json").read_text())["responses"]["y5_shock_peak_mps2"]
        assert [ws.cell(row=HEADER_ROW, column=j).value for j in (2, 3)] == ["y5 R²", "y5 rel. RMSE"]
        assert ws.cell(row=FIRST_DATA_ROW + 2, column=2).value == pytest.approx(fit["rbfnn"]["r2"])
        assert "RMSE / mean(y)" in ws.cell(row=2, column=1).value


def test_threshold_sheet_has_numbers_statuses_and_bands_and_a_chart(reports):
    ws = _workbook(reports, "road")["Threshold speeds"]
    thresholds = json.loads((reports["road"]["dir"] / "thresholds.json").read_text())["rows"]
    header = [ws.cell(row=HEADER_ROW, column=j).value for j in range(1, ws.max_column + 1)]
    assert header[:6] == ["Roughness Gd(n0) [m³]", "ISO 8608 class", "y1 speed [km/h]", "y1 speed status",
                          "y1 speed, band low [km/h]", "y1 speed, band high [km/h]"]
    for i, row in enumerate(thresholds):
        entry = row["limits"]["y1_driver_av_mps2"]
        got = [ws.cell(row=FIRST_DATA_ROW + i, column=j).value for j in range(3, 7)]
        # "above range" is a number (the range top) with its status, never a blank
        expected = entry["speed_kmh"] if entry["status"] != "below_studied_range" else 10.0
        assert got[0] == pytest.approx(expected) and isinstance(got[0], (int, float))
        assert got[1] == entry["status"].replace("_", " ")
        assert got[2:] == [None if v is None else pytest.approx(v, rel=1e-14)
                           for v in (entry["speed_low_kmh"], entry["speed_high_kmh"])]
    assert len(ws._charts) == 1 and ws._charts[0].x_axis.scaling.logBase == 10
    wall = _workbook(reports, "wall")["Threshold speeds"]
    assert len(wall._charts) == 1 and wall.cell(row=HEADER_ROW, column=2).value == "Rated speed [km/h]"


@pytest.mark.parametrize("study", ["road", "trench", "wall", "combined"])
def test_every_sheet_holds_the_values_of_its_csv(reports, study):
    """Excel and CSV come from the same cells: every number equal (as a number, not text), every
    text equal apart from Excel's footnote marks; bands and statuses included."""
    from study.report.build import assemble, load_studies

    wb = _workbook(reports, study)
    dirs = [reports[n]["dir"] for n in ("road", "trench", "wall")] if study == "combined" else [reports[study]["dir"]]
    checked = 0
    for table in assemble(load_studies(dirs)).tables:
        with open(reports[study]["tables"] / f"{table.key}.csv", newline="", encoding="utf-8") as f:
            lines = [line for line in csv.reader(f) if line and not line[0].startswith("# ")]
        ws = wb[table.sheet]
        assert lines[0] == [c.key for c in table.columns]
        for i, line in enumerate(lines[1:]):
            for j, text in enumerate(line):
                got = ws.cell(row=FIRST_DATA_ROW + i, column=j + 1).value
                if text == "":
                    assert got is None, (table.key, i, j)
                    continue
                if isinstance(table.rows[i][j].value, str):  # a text (a hash of digits too) stays a text
                    assert isinstance(got, str) and got.split(" (")[0] == text.split(" (")[0], (table.key, i, j, got)
                    continue
                number = float(text)
                assert isinstance(got, (int, float)) and not isinstance(got, bool), (table.key, i, j, got)
                assert got == pytest.approx(number, rel=1e-12), (table.key, i, j)
                checked += 1
    assert checked > 200


def test_report_files_honour_the_umask(tmp_path):
    import os
    import stat

    from study.report.build import build_report

    d = write_wall_study(tmp_path)
    old = os.umask(0o022)
    try:
        written = build_report([d], tmp_path / "out")
    finally:
        os.umask(old)
    files = [written["html"], written["excel"], *written["tables"].glob("*.csv")]
    assert len(files) > 5
    assert {stat.S_IMODE(p.stat().st_mode) for p in files} == {0o644}


def test_combined_workbook_holds_every_study(reports):
    names = _workbook(reports, "combined").sheetnames
    for sheet in ("Table 6", "Table 9", "Table 10", "Table 14", "Table 15", "Table 16", "Table 17",
                  "Threshold speeds (trench)", "Runs (wall)"):
        assert sheet in names
    assert len(set(n.lower() for n in names)) == len(names) and all(len(n) <= 31 for n in names)


def test_every_table_has_a_csv(reports):
    tables = reports["trench"]["tables"]
    names = {p.stem for p in tables.glob("*.csv")}
    assert {"table-1", "table-9", "table-16", "threshold-speeds", "runs", "provenance", "assumptions"} <= names
    with open(tables / "table-9.csv", newline="") as f:
        lines = list(csv.reader(f))
    assert lines[0][0] == "width_m" and [float(v) for v in lines[0][1:]] == pytest.approx(TRENCH_SPEEDS)
    assert len([line for line in lines[1:] if not line[0].startswith("#")]) == 8
    assert sum(line[0].startswith("# ") for line in lines) == 3


def test_the_model_summary_and_provenance_keep_numbers_as_numbers_and_say_every_field_in_words(tmp_path):
    from study.report.build import build_report

    d = write_road_study(tmp_path)
    meta = json.loads((d / "study.json").read_text())
    meta.update(wall_time_s=1480.651, base_file="/studies/quick_base.yaml", evaluation={"start_s": 0.0},
                design={"method": "lhs", "samples": 8, "seed": 1, "along": None, "budget": None},
                command=["run-study", "run", "quick.yaml"])
    (d / "study.json").write_text(json.dumps(meta))
    book = openpyxl.load_workbook(build_report([d], d)["excel"])

    def rows(sheet):
        ws = book[sheet]
        return {ws.cell(row=r, column=1).value: ws.cell(row=r, column=2) for r in range(FIRST_DATA_ROW, ws.max_row + 1)
                if ws.cell(row=r, column=1).value}

    summary = rows("Model summary")
    assert {k: c.value for k, c in summary.items()} == {
        "Rigid bodies": 231, "Coordinates": 1386, "Real-time factor (simulated time / wall time), median": 14.5,
        "Real-time factor, lowest": 13.5, "Real-time factor, highest": 15.5,
        "Total wall time of the runs": sum(100.0 + p % 7 for p in [*range(1, 41), *range(101, 116)])}
    assert all(c.data_type == "n" for c in summary.values())
    provenance = rows("Provenance")
    assert provenance["Wall time of the study [s]"].value == 1480.651
    assert provenance["Wall time of the study [s]"].data_type == "n" and provenance["Test runs"].value == 15
    assert provenance["Design"].value == "method lhs, samples 8, seed 1"
    assert provenance["Evaluation of the indices"].value == "start 0 s"
    assert provenance["Base run file"].value == "/studies/quick_base.yaml"
    assert provenance["Command"].value == "run-study run quick.yaml"
    assert provenance["Seed note"].value == "extra keys are tolerated"  # an unknown key, labelled
    for item, c in provenance.items():
        assert "_" not in item and not str(c.value).startswith(("{", "[")), item
