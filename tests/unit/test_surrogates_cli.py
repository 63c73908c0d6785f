"""``run-study fit``: the command module on small CSV tables (Kriging restarts 0 for speed)."""
import argparse
import csv
import json

import numpy as np
import pytest
from scipy.stats import qmc

from study.commands import fit
from study.shared.errors import InputError

HEADER = ["run", "speed_kmh", "gd_n0_m3", "y1_driver_av_mps2", "y3_travel_rms_m", "outcome"]


def response(X):
    a, b = (X[:, 0] - 10.0) / 50.0, (X[:, 1] - 64e-6) / 4032e-6
    return 0.2 + a + 0.5 * b + 0.3 * a * b, 0.02 + 0.1 * a * b**0.5


def write_table(path, X, outcomes=None):
    y1, y3 = response(X)
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(HEADER)
        for i, row in enumerate(zip(X[:, 0], X[:, 1], y1, y3)):
            writer.writerow([i, *row, outcomes[i] if outcomes else "completed"])
    return str(path)


def parse(*argv):
    parser = argparse.ArgumentParser()
    fit.add_arguments(parser)
    return parser.parse_args([*argv, "--kriging-restarts", "0"])


@pytest.fixture
def tables(tmp_path):
    X = qmc.scale(qmc.LatinHypercube(d=2, seed=0).random(14), [10.0, 64e-6], [60.0, 4096e-6])
    X_test = qmc.scale(np.random.default_rng(1).random((5, 2)), [10.0, 64e-6], [60.0, 4096e-6])
    outcomes = ["failed", "not_passed"] + ["completed"] * 12
    return write_table(tmp_path / "train.csv", X, outcomes), write_table(tmp_path / "test.csv", X_test)


def test_json_output_per_response_and_excluded_rows(tables, capsys):
    train, test = tables
    assert fit.run(parse(train, "--inputs", "speed_kmh,gd_n0_m3", "--outputs", "y1_driver_av_mps2",
                         "--test", test, "--json")) == 0
    captured = capsys.readouterr()
    result = json.loads(captured.out)["y1_driver_av_mps2"]
    assert set(result) >= {"prsm", "kriging", "rbfnn", "best"}
    assert result["best"] in ("prsm", "kriging", "rbfnn")
    for name in ("prsm", "kriging", "rbfnn"):
        assert {"r2", "rel_rmse", "q2_loo"} <= set(result[name]) and result[name]["n_train"] == 12
    # y1 is an exact quadratic: the response surface is exact on the test points
    assert result["prsm"]["r2"] == pytest.approx(1.0, abs=1e-9)
    assert "excluded 2 row(s)" in captured.err


def test_text_table_names_the_formula_and_writes_predictions(tables, tmp_path, capsys):
    train, test = tables
    out = tmp_path / "pred.csv"
    assert fit.run(parse(train, "--inputs", "speed_kmh,gd_n0_m3", "--outputs", "y1_driver_av_mps2,y3_travel_rms_m",
                         "--rel-rmse", "mean_relative", "--predict", test, "--model", "prsm", "--out", str(out))) == 0
    text = capsys.readouterr().out
    assert "sqrt(mean(((y - yhat) / y)^2))" in text and "y3_travel_rms_m" in text
    assert "best by test RMSE: - (no test set)" in text
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 5
    assert list(rows[0]) == ["speed_kmh", "gd_n0_m3", "y1_driver_av_mps2", "y1_driver_av_mps2_std",
                             "y3_travel_rms_m", "y3_travel_rms_m_std"]
    X = np.array([[float(r["speed_kmh"]), float(r["gd_n0_m3"])] for r in rows])
    np.testing.assert_allclose([float(r["y1_driver_av_mps2"]) for r in rows], response(X)[0], rtol=1e-6)


def test_fit_json_holds_metrics_and_a_surface_per_model(tables, tmp_path):
    train, test = tables
    path = tmp_path / "fit.json"
    assert fit.run(parse(train, "--inputs", "speed_kmh,gd_n0_m3", "--outputs", "y3_travel_rms_m",
                         "--test", test, "--fit-json", str(path))) == 0
    document = json.loads(path.read_text())
    assert document["inputs"] == ["speed_kmh", "gd_n0_m3"]
    assert document["rel_rmse_formula"]["name"] == "rmse_over_mean"
    entry = document["responses"]["y3_travel_rms_m"]
    assert entry["best"] in entry["surfaces"] and entry["best_by_test"] in ("prsm", "kriging", "rbfnn")
    surface = entry["surfaces"]["kriging"]
    assert len(surface["x1"]) == len(surface["x2"]) == 41 and all(len(row) == 41 for row in surface["z"])
    assert surface["x1"][0] == pytest.approx(min(surface["x1"])) and surface["x2"][-1] == max(surface["x2"])


def problem_of(args):
    with pytest.raises(InputError) as error:
        fit.run(args)
    assert error.value.exit_code == 2
    return error.value.problems[0]


def test_missing_file_and_missing_column(tables, tmp_path):
    train, _ = tables
    assert problem_of(parse(str(tmp_path / "none.csv"), "--inputs", "a", "--outputs", "b")).message == "file not found"
    problem = problem_of(parse(train, "--inputs", "speed_kmh,width_m", "--outputs", "y1_driver_av_mps2"))
    assert (problem.line, problem.field) == (1, "width_m") and "column missing" in problem.message


def test_nan_cell_names_line_column_and_field(tmp_path):
    X = qmc.LatinHypercube(d=2, seed=0).random(10) * [50.0, 4e-3] + [10.0, 64e-6]
    path = write_table(tmp_path / "t.csv", X)
    lines = open(path).read().splitlines()
    cells = lines[4].split(",")
    cells[3] = "nan"
    lines[4] = ",".join(cells)
    open(path, "w").write("\n".join(lines) + "\n")
    problem = problem_of(parse(path, "--inputs", "speed_kmh,gd_n0_m3", "--outputs", "y1_driver_av_mps2"))
    assert (problem.line, problem.field) == (5, "y1_driver_av_mps2")
    assert problem.col == len(",".join(cells[:3])) + 2 and "nan" in problem.message


def test_too_few_rows(tmp_path):
    X = qmc.LatinHypercube(d=2, seed=0).random(7) * [50.0, 4e-3] + [10.0, 64e-6]
    few = write_table(tmp_path / "few.csv", X)
    problem = problem_of(parse(few, "--inputs", "speed_kmh,gd_n0_m3", "--outputs", "y1_driver_av_mps2"))
    assert "too few rows: 7 usable" in problem.message and "needs 8" in problem.message


def test_constant_output_and_non_numbers(tmp_path):
    X = qmc.LatinHypercube(d=2, seed=0).random(10) * [50.0, 4e-3] + [10.0, 64e-6]
    table = write_table(tmp_path / "t.csv", X)
    # every row's outcome is "completed": a text column is not a number
    problem = problem_of(parse(table, "--inputs", "speed_kmh,gd_n0_m3", "--outputs", "outcome"))
    assert (problem.line, problem.field) == (2, "outcome") and "not a finite number: 'completed'" in problem.message
    lines = open(table).read().splitlines()
    lines = [lines[0] + ",const"] + [line + ",0.5" for line in lines[1:]]
    open(table, "w").write("\n".join(lines) + "\n")
    problem = problem_of(parse(table, "--inputs", "speed_kmh,gd_n0_m3", "--outputs", "const"))
    assert problem.field == "const" and "constant response" in problem.message


def test_option_misuse_is_bad_input(tables):
    train, _ = tables
    problem = problem_of(parse(train, "--inputs", "speed_kmh", "--outputs", "speed_kmh"))
    assert "both input and output" in problem.message
    assert "go together" in problem_of(parse(train, "--inputs", "speed_kmh", "--outputs", "y1_driver_av_mps2",
                                             "--out", "x.csv")).message
