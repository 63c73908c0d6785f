"""The ``metrics`` command: indices of an accelerometer CSV, and bad input as InputError."""
import argparse
import json
import math

import numpy as np
import pytest

from study.commands import metrics
from study.shared.errors import EXIT_BAD_INPUT, InputError
from study.metrics.absorbed_power import absorbed_power_coefficient
from study.metrics.weighting import analog_response

FS_HZ = 500.0


def parse(*argv):
    parser = argparse.ArgumentParser(prog="run-study metrics")
    metrics.add_arguments(parser)
    return parser.parse_args([str(a) for a in argv])


def write_csv(path, columns, fmt="%.9g"):
    names = list(columns)
    np.savetxt(path, np.column_stack([columns[n] for n in names]), delimiter=",",
               header=",".join(names), comments="", fmt=fmt)
    return path


def accelerometer(duration_s=30.0, fs_hz=FS_HZ):
    t = np.arange(round(duration_s * fs_hz)) / fs_hz
    return {"time_s": t,
            "ax_mps2": 0.5 * np.sin(2 * math.pi * 2.0 * t),
            "ay_mps2": np.zeros_like(t),
            "az_mps2": math.sqrt(2) * np.sin(2 * math.pi * 5.0 * t)}


def problem_of(args):
    with pytest.raises(InputError) as caught:
        metrics.run(args)
    assert caught.value.exit_code == EXIT_BAD_INPUT
    return caught.value.problems[0]


def test_json_output_has_every_index(tmp_path, capsys):
    """Sines on x (2 Hz, 0.5 amplitude) and z (5 Hz, 1 m/s^2 RMS), evaluated after 5 s:
    1 % bounds as in the index tests."""
    path = write_csv(tmp_path / "acc.csv", accelerometer())
    assert metrics.run(parse(path, "--json", "--start-s", 5)) == 0
    report = json.loads(capsys.readouterr().out)
    awx = 0.5 / math.sqrt(2) * abs(analog_response("Wd", 2.0))
    awz = abs(analog_response("Wk", 5.0))
    assert report["awx_mps2"] == pytest.approx(awx, rel=0.01)
    assert report["awy_mps2"] == 0.0
    assert report["awz_mps2"] == pytest.approx(awz, rel=0.01)
    assert report["av_mps2"] == pytest.approx(math.hypot(awx, awz), rel=0.01)
    assert report["absorbed_power_w"] == pytest.approx(absorbed_power_coefficient(5.0), rel=0.01)
    assert report["crest_factor"] == pytest.approx(math.sqrt(2), rel=0.01)
    assert report["vdv_mps175"] == pytest.approx((1.5 * awz**4 * 25.0) ** 0.25, rel=0.01)
    assert report["shock_peak_mps2"] == pytest.approx(math.sqrt(2), rel=0.01)
    assert report["comfort_class"] == "uncomfortable"
    assert report["sample_rate_hz"] == pytest.approx(FS_HZ)
    assert report["duration_s"] == pytest.approx(30.0 - 1 / FS_HZ)


def test_table_output_names_the_units(tmp_path, capsys):
    path = write_csv(tmp_path / "acc.csv", accelerometer())
    assert metrics.run(parse(path)) == 0
    table = capsys.readouterr().out
    for text in ("weighted RMS z (Wk)", "m/s^2", "absorbed power", " W", "m/s^1.75", "comfort"):
        assert text in table


def test_other_column_names(tmp_path, capsys):
    columns = {f"driver_{k}" if k != "time_s" else "t": v for k, v in accelerometer().items()}
    path = write_csv(tmp_path / "run.csv", columns)
    args = parse(path, "--json", "--time-col", "t", "--ax-col", "driver_ax_mps2",
                 "--ay-col", "driver_ay_mps2", "--az-col", "driver_az_mps2")
    assert metrics.run(args) == 0
    assert json.loads(capsys.readouterr().out)["awz_mps2"] > 1.0


def test_seat_columns_of_a_simulated_timeseries(tmp_path, capsys):
    """``--seat driver`` reads driver_a?_mps2 (simulate's timeseries.csv); an explicit column wins."""
    acc = accelerometer()
    columns = {"time_s": acc["time_s"]}
    for seat, gain in (("driver", 1.0), ("gunner", 0.5)):
        columns.update({f"{seat}_{k}": gain * v for k, v in acc.items() if k != "time_s"})
    path = write_csv(tmp_path / "timeseries.csv", columns)
    values = {}
    for seat in ("driver", "gunner"):
        assert metrics.run(parse(path, "--json", "--seat", seat)) == 0
        values[seat] = json.loads(capsys.readouterr().out)["awz_mps2"]
    assert values["gunner"] == pytest.approx(0.5 * values["driver"], rel=1e-6)
    assert metrics.run(parse(path, "--json", "--seat", "gunner", "--az-col", "driver_az_mps2")) == 0
    assert json.loads(capsys.readouterr().out)["awz_mps2"] == pytest.approx(values["driver"], rel=1e-9)


def test_missing_file(tmp_path):
    problem = problem_of(parse(tmp_path / "nothing.csv"))
    assert problem.path.endswith("nothing.csv") and "cannot read" in problem.message


def test_missing_column_names_the_column_and_suggests(tmp_path):
    columns = accelerometer()
    columns["a_z_mps2"] = columns.pop("az_mps2")
    problem = problem_of(parse(write_csv(tmp_path / "acc.csv", columns)))
    assert (problem.line, problem.field) == (1, "az_mps2")
    assert "a_z_mps2" in problem.message


def test_nan_sample_names_its_line_and_column(tmp_path):
    columns = accelerometer()
    columns["ay_mps2"][99] = np.nan  # data row 100 is line 101 (the header is line 1)
    problem = problem_of(parse(write_csv(tmp_path / "acc.csv", columns)))
    assert (problem.line, problem.field) == (101, "ay_mps2")
    assert "NaN" in problem.message
    line = (tmp_path / "acc.csv").read_text().splitlines()[100]
    assert line[problem.col - 1:].startswith("nan")


def test_text_in_a_number_cell(tmp_path):
    path = write_csv(tmp_path / "acc.csv", accelerometer())
    lines = path.read_text().splitlines()
    lines[5] = lines[5].rsplit(",", 1)[0] + ",oops"
    path.write_text("\n".join(lines) + "\n")
    problem = problem_of(parse(path))
    assert (problem.line, problem.field) == (6, "az_mps2")
    assert "oops" in problem.message


def test_non_uniform_time_names_the_first_irregular_line(tmp_path):
    columns = {k: np.delete(v, 200) for k, v in accelerometer().items()}  # sample 200 dropped
    problem = problem_of(parse(write_csv(tmp_path / "acc.csv", columns)))
    assert (problem.line, problem.field) == (202, "time_s")
    assert "uniformly" in problem.message


def test_sample_rate_too_low(tmp_path):
    path = write_csv(tmp_path / "acc.csv", accelerometer(fs_hz=100.0))
    problem = problem_of(parse(path))
    assert problem.field == "time_s" and "100 Hz" in problem.message


def test_start_after_the_end(tmp_path):
    problem = problem_of(parse(write_csv(tmp_path / "acc.csv", accelerometer()), "--start-s", 99))
    assert problem.field == "--start-s"


def test_header_only(tmp_path):
    path = tmp_path / "acc.csv"
    path.write_text("time_s,ax_mps2,ay_mps2,az_mps2\n")
    assert "two data rows" in problem_of(parse(path)).message
