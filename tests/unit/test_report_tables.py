"""Table model and builders: labels and units, marks, the comfort scale, threshold cells,
verification without measurements, grids with a missing run, CSV output."""
from __future__ import annotations

import json

import pytest
from test_report_data import write_road_study, write_trench_study

from study.report import annex_tables, study_tables, threshold_tables
from study.report.inputs import load_study_dir
from study.report.tables import Column, Table, cell, footnote_mark, label_of, quantity_column, unit_of, write_csv


def test_units_and_labels_come_from_the_names():
    assert unit_of("speed_kmh") == "km/h" and unit_of("gd_n0_m3") == "m³" and unit_of("y3_travel_rms_m") == "m"
    assert unit_of("y5_shock_peak_mps2") == "m/s²" and unit_of("driver_absorbed_power_w") == "W"
    assert unit_of("surrogate") == ""
    assert label_of("width_m") == "Trench width" and label_of("hull_mass_kg") == "hull mass"
    col = quantity_column("speed_kmh")
    assert col.header == "Speed [km/h]" and cell(57.6, col).text == "57.6" and cell(None, col).text == "—"


def test_footnote_marks_run_a_to_z_then_on():
    assert [footnote_mark(i) for i in (0, 1, 25, 26, 27, 52)] == ["a", "b", "z", "aa", "ab", "ba"]


def test_a_row_must_fill_every_column():
    table = Table("t", "T", "T", "", [Column("a", "A"), Column("b", "B")])
    with pytest.raises(ValueError):
        table.add_row([cell(1, table.columns[0])])


def test_comfort_scale_lists_the_standard_and_the_rule_used():
    table = study_tables.comfort_table()
    reactions = [row[2].value for row in table.rows]
    assert reactions[0] == "not uncomfortable" and reactions[-1] == "extremely uncomfortable" and len(reactions) == 6
    fairly = table.rows[2]
    assert (fairly[0].value, fairly[1].value) == (0.5, 1.0)     # the standard's range
    assert (fairly[3].value, fairly[4].value) == (0.63, 1.0)    # the upper-bound rule's class
    assert table.rows[-1][4].value is None and "upper-bound rule" in table.caption


def test_threshold_cells_hold_a_value_and_state_the_range_status():
    within = threshold_tables.speed_cells({"speed_kmh": 23.44, "status": "within_range", "speed_low_kmh": 21.0,
                                           "speed_high_kmh": 25.5}, 10.0)
    above = threshold_tables.speed_cells({"speed_kmh": 60.0, "status": "above_studied_range"}, 10.0)
    below = threshold_tables.speed_cells({"speed_kmh": None, "status": "below_studied_range"}, 10.0)
    assert (within[0].value, within[0].text, within[2].value, within[3].value) == (23.44, "23.4 (21.0–25.5)", 21.0, 25.5)
    # "above range" is the range top with its status, not a blank: Excel charts and CSV readers get a number
    assert (above[0].value, above[0].text, above[1].value) == (60.0, "≥ 60.0", "above studied range")
    assert (below[0].value, below[0].text, below[1].value) == (10.0, "< 10.0", "below studied range")


def test_ride_threshold_table_follows_thresholds_json(tmp_path):
    data = load_study_dir(write_road_study(tmp_path))
    table = threshold_tables.threshold_table(data)
    rows = json.loads((data.directory / "thresholds.json").read_text())["rows"]
    assert len(table.rows) == len(rows)
    keys = [c.key for c in table.columns]
    for row, source in zip(table.rows, rows):
        ride = row[keys.index("ride_limited_speed_kmh")]
        limiting = row[keys.index("limiting_index")]
        assert ride.value == pytest.approx(source["ride_limited_speed_kmh"])
        if source["limiting_index"]:
            assert limiting.text == "y1" and row[keys.index("ride_limited_speed_status")].value == "within range"
        else:
            assert ride.text.startswith("≥") and limiting.value is None
        assert row[keys.index("iso8608_class")].value[0] in "ABCD"
    assert "y2 0.69 m/s²" in table.caption and "y3 120 mm" in table.caption


def test_verification_without_measurement_says_so(tmp_path):
    data = load_study_dir(write_road_study(tmp_path))
    data.verification = [{"case": "c", "terrain": "iso8608",
                          "channels": {"az_mps2": {"sim_rms": 1.0, "meas_rms": None, "sim_dominant_hz": 2.0,
                                                   "meas_dominant_hz": None}}}]
    t11, t12 = annex_tables.verification_tables(data)
    assert t11.key == "table-11" and t12.key == "table-12"
    assert "no measurement was supplied" in t11.caption
    sim, meas, diff = t11.rows[0][3:6]
    assert (sim.value, meas.value, meas.mark, diff.value) == (1.0, None, "n", None)


def test_grid_marks_a_missing_run(tmp_path):
    d = write_trench_study(tmp_path)
    lines = (d / "table.csv").read_text().splitlines()
    (d / "table.csv").write_text("\n".join(lines[:10] + lines[11:]) + "\n")   # drop point 10 (2.1 m, 14.4 km/h)
    table, why = study_tables.grid_table(load_study_dir(d))
    assert why == "" and len(table.rows) == 8 and len(table.columns) == 9
    assert table.rows[1][2].css == "no-run" and table.rows[1][2].value is None


def test_csv_has_keys_values_and_footnotes(tmp_path):
    data = load_study_dir(write_trench_study(tmp_path))
    table, _ = study_tables.grid_table(data)
    text = write_csv(table, tmp_path / "t.csv").read_text().splitlines()
    assert text[0].split(",")[0] == "width_m" and len(text) == 1 + 8 + 3
    assert text[-1].startswith("# c: point 58")


def test_table_8_shows_the_verification_bracket_and_its_runs():
    from types import SimpleNamespace

    verification = {"passed_m": 2.755, "failed_m": 2.793, "runs": [[2.38, True], [2.98, False], [2.755, True],
                                                                  [2.793, False]], "status": "bracketed"}
    p = {"trench": {"static_method_m": 2.68, "simulated_limit_m": 2.755, "verification": verification},
         "wall": {"stage1_m": 0.967, "simulated_limit_m": None}}
    t8 = annex_tables.passability_tables(SimpleNamespace(passability=p, name="s"))[-1]
    rows = {r[0].text: (r[1].value, r[2].value) for r in t8.rows}
    assert rows["Trench width, smallest failed in simulation"] == (2.793, 2.75)   # paper: 2.75 m fails
    assert rows["Trench width, largest passed in simulation"] == (2.755, 2.70)
    assert all(not isinstance(value, dict) for value, _ in rows.values())        # nothing raw reaches Excel
    assert ("trench search", "bracketed: 2.380 m passes, 2.980 m fails, 2.755 m passes, 2.793 m fails") in t8.footnotes


def test_threshold_figure_draws_a_band_that_does_not_hold_the_estimate():
    # the trench study's 2.6 m row: the fold models (the band) all cross below the full model's estimate
    from types import SimpleNamespace

    from study.report.threshold_figures import threshold_figure
    from study.shared.study_kinds import KINDS

    rows = [{"width_m": 2.5, "speed_kmh": None, "status": "below_studied_range", "limit": 25.0},
            {"width_m": 2.6, "speed_kmh": 10.66, "status": "within_range", "limit": 25.0,
             "speed_low_kmh": 7.2, "speed_high_kmh": 8.128},
            {"width_m": 2.7, "speed_kmh": 12.0, "status": "within_range", "limit": 25.0,
             "speed_low_kmh": 9.0, "speed_high_kmh": 14.0}]
    data = SimpleNamespace(name="trench", meta={}, kind=KINDS["trench"],
                           thresholds={"kind": "obstacle", "size_name": "width_m", "limit_mps2": 25.0, "rows": rows})
    figure = threshold_figure(data)
    assert figure is not None and "<svg" in figure.svg


def test_accuracy_is_in_display_units_and_the_selected_surrogate_is_said_to_be_bold(tmp_path):
    data = load_study_dir(write_road_study(tmp_path))
    table = study_tables.cross_validation_table(data, list(data.fit["responses"]), "RMSE / mean(y)")
    keys = [c.key for c in table.columns]
    y3 = [dict(zip(keys, row)) for row in table.rows if row[0].text == "y3"]
    fit = data.fit["responses"]["y3_travel_rms_m"]
    assert [r["rmse"].value for r in y3] == [pytest.approx(fit[m]["rmse"] * 1000.0) for m in ("prsm", "kriging", "rbfnn")]
    assert {r["rmse_unit"].text for r in y3} == {"mm"} and "y3 in mm" in table.caption
    y1 = next(dict(zip(keys, row)) for row in table.rows if row[0].text == "y1")
    assert y1["rmse"].value == data.fit["responses"]["y1_driver_av_mps2"]["prsm"]["rmse"]  # m/s²: as fitted
    assert y1["rmse_unit"].text == "m/s²"
    by_model = threshold_tables.by_model_table(data)
    assert "Bold: the selected model" in by_model.caption and "Shaded" not in by_model.caption
    assert any(c.css == "best" for row in by_model.rows for c in row)


def test_a_road_studys_table_of_runs_has_the_absorbed_power(tmp_path):
    """Table 6 gets the driver's absorbed power beside the study's responses; an obstacle study's
    tables do not."""
    root = tmp_path
    road = load_study_dir(write_road_study(root))
    table = study_tables.points_table(road, road.train)
    keys = [c.key for c in table.columns]
    assert keys[1:8] == ["speed_kmh", "gd_n0_m3", "y1_driver_av_mps2", "y2_driver_awz_mps2", "y3_travel_rms_mm",
                         "y4_gunner_av_mps2", "driver_absorbed_power_w"]
    column = keys.index("driver_absorbed_power_w")
    assert [row[column].value for row in table.rows] == [run.values["driver_absorbed_power_w"] for run in road.train]
    assert "P, the driver absorbed power [W]" in table.caption
    trench = load_study_dir(write_trench_study(root))
    assert "driver_absorbed_power_w" not in [c.key for c in study_tables.points_table(trench, trench.train).columns]
