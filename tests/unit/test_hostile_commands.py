"""Command-line options a hostile tester tried: every size that allocates is bounded before the
work (with the bound in the message), OS errors are one line naming the path (exit 2 for a path
the user gave, 1 for a full disk ...), malformed Dask addresses are refused at once, and SIGTERM
stops every command with exit code 130, fit and report included."""
from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from test_report_data import write_timeseries

from study.cli import main
from study.run.results import RunResult

REPO = Path(__file__).resolve().parents[2]
VEHICLE = str(REPO / "scenarios" / "vehicles" / "reference.yaml")
FLAT = str(REPO / "scenarios" / "checks" / "flat_30kmh.yaml")
STUDY = str(REPO / "scenarios" / "quick.yaml")
#: One path component longer than any file system's 255 bytes.
LONG_NAME = "x" * 300


def _cli(args: list[str], capsys) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return code, out, err


def _no_simulation(monkeypatch):
    import study.run.simulate

    def refuse(*args, **kwargs):
        raise AssertionError("a simulation started before the input was checked")

    monkeypatch.setattr(study.run.simulate, "simulate", refuse)


def _no_study(monkeypatch):
    """A study started fails the test (before it could start worker processes or a Dask cluster)."""
    import study.execution.runner as runner

    monkeypatch.setattr(runner, "run_study", lambda *a, **k: pytest.fail("the study started"))


def _table(path: Path, rows: int = 14) -> Path:
    x = np.linspace(0.0, 1.0, rows).tolist()
    z = ((np.arange(rows) * 7 % 5) / 4.0).tolist()
    path.write_text("a,b,y\n" + "".join(f"{a!r},{b!r},{a * a + b + a * b!r}\n" for a, b in zip(x, z)))
    return path


def test_a_drive_too_short_to_record_is_refused_before_simulating(tmp_path, capsys, monkeypatch):
    """``--duration-s 1e-12`` exited 0 and printed "written: timeseries.csv" for a file it never wrote."""
    _no_simulation(monkeypatch)
    code, _, err = _cli(["simulate", FLAT, "--out", str(tmp_path), "--duration-s", "1e-12"], capsys)
    assert code == 2 and "--duration-s" in err and "shorter than the 2 samples a run must record" in err, err


def test_simulate_names_only_the_files_it_wrote(tmp_path, capsys, monkeypatch):
    import study.run.simulate

    monkeypatch.setattr(study.run.simulate, "simulate",
                        lambda scenario, progress=False: RunResult("failed", reason="solver error at t = 0"))
    code, out, _ = _cli(["simulate", FLAT, "--out", str(tmp_path), "--quiet"], capsys)
    assert code == 1 and not (tmp_path / "timeseries.csv").exists()
    written = next(line for line in out.splitlines() if "written:" in line)
    assert "timeseries.csv" not in written and "summary.json" in written and "no samples recorded" in written, out


def test_a_terrain_mesh_too_large_is_refused_before_it_is_allocated(tmp_path):
    """A 10 km road at ``--max-dx-m 0.001`` tried to allocate 3.2 GiB (MemoryError traceback). Run
    under a 1.5 GiB address-space limit: the refusal must come before the allocation."""
    run = tmp_path / "long.yaml"
    run.write_text(f"kind: run\nvehicle: {VEHICLE}\nterrain: {{type: flat, length_m: 10000}}\n"
                   "speed_kmh: 30\nduration_s: 10\n")
    limit = textwrap.dedent(f"""
        import resource, sys
        resource.setrlimit(resource.RLIMIT_AS, (1536 * 2 ** 20, resource.RLIM_INFINITY))
        from study.cli import main
        sys.exit(main(["terrain", {str(run)!r}, "--out", {str(tmp_path / 'out')!r}, "--max-dx-m", "0.001"]))
    """)
    result = subprocess.run([sys.executable, "-c", limit], capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and "Traceback" not in result.stderr, result.stderr
    assert "--max-dx-m" in result.stderr and "30,030,003 nodes, more than the 2,000,000" in result.stderr
    assert "use a step of at least 0.0151 m" in result.stderr
    assert not (tmp_path / "out" / "nodes.csv").exists()


@pytest.mark.parametrize("option, value, message", [
    ("--kriging-restarts", "100000", "between 0 and 100 (got 100000)"),
    ("--kriging-restarts", "-1", "between 0 and 100 (got -1)"),
    ("--seed", "-5", "between 0 and 4294967295"),
])
def test_fit_bounds_its_optimiser_before_fitting(tmp_path, capsys, monkeypatch, option, value, message):
    """``--kriging-restarts 100000`` was taken as it came (hours of likelihood optimisation)."""
    import study.commands.fit as fit

    monkeypatch.setattr(fit, "fit_all", lambda *a, **k: pytest.fail("fitting started before the options were checked"))
    code, _, err = _cli(["fit", str(_table(tmp_path / "t.csv")), "--inputs", "a,b", "--outputs", "y",
                         option, value], capsys)
    assert code == 2 and option in err and message in err, err


def test_fit_refuses_a_header_only_prediction_file_before_fitting(tmp_path, capsys, monkeypatch):
    import study.commands.fit as fit

    monkeypatch.setattr(fit, "fit_all", lambda *a, **k: pytest.fail("fitting started before the points were read"))
    points = tmp_path / "points.csv"
    points.write_text("a,b\n")
    code, _, err = _cli(["fit", str(_table(tmp_path / "t.csv")), "--inputs", "a,b", "--outputs", "y",
                         "--predict", str(points), "--out", str(tmp_path / "pred.csv")], capsys)
    assert code == 2 and f"{points}:1:" in err and "no points to predict at" in err, err


def test_fit_refuses_a_header_only_test_table_and_a_table_beyond_a_studys_size(tmp_path, capsys, monkeypatch):
    import study.commands.fit as fit

    monkeypatch.setattr(fit, "fit_all", lambda *a, **k: pytest.fail("fitting started on tables it cannot use"))
    empty = tmp_path / "empty.csv"
    empty.write_text("a,b,y\n")
    code, _, err = _cli(["fit", str(_table(tmp_path / "t.csv")), "--inputs", "a,b", "--outputs", "y",
                         "--test", str(empty)], capsys)
    assert code == 2 and f"{empty}:1:" in err and "no completed rows to test the surrogates on" in err, err
    code, _, err = _cli(["fit", str(_table(tmp_path / "big.csv", rows=10_001)), "--inputs", "a,b", "--outputs", "y"],
                        capsys)
    assert code == 2 and "10001 usable rows: more than the 10000 runs a study may have" in err, err


def test_passability_refuses_a_friction_its_formulas_cannot_take(capsys):
    """Found by the command-line fuzz: ``--friction 7.4e-47`` raised "f(a) and f(b) must have
    different signs" from the wall formula's root finding."""
    code, _, err = _cli(["passability", VEHICLE, "--friction", "7.408801266857004e-47"], capsys)
    assert code == 2 and "--friction" in err and "at least 0.01" in err, err


def test_passability_bounds_its_bisection(capsys, monkeypatch):
    """``--verify --tolerance-m 1e-300`` would halve its bracket by simulation a thousand times."""
    _no_simulation(monkeypatch)
    code, _, err = _cli(["passability", VEHICLE, "--verify", "--tolerance-m", "1e-300"], capsys)
    assert code == 2 and "--tolerance-m" in err and "at least 0.001 m" in err, err


def test_fit_refuses_an_input_named_like_a_prediction_column(tmp_path, capsys):
    table = tmp_path / "t.csv"
    table.write_text(_table(tmp_path / "t0.csv").read_text().replace("a,b,y", "y_std,b,y"))
    points = tmp_path / "points.csv"
    points.write_text("y_std,b\n0.5,0.5\n")
    code, _, err = _cli(["fit", str(table), "--inputs", "y_std,b", "--outputs", "y", "--predict", str(points),
                         "--out", str(tmp_path / "pred.csv")], capsys)
    assert code == 2 and "y_std: an input named like a column of the predictions" in err, err


@pytest.mark.parametrize("command", [
    lambda out: ["run", STUDY, "--out", out, "--quiet"],
    lambda out: ["simulate", FLAT, "--out", out, "--quiet"],
    lambda out: ["terrain", FLAT, "--out", out],
    lambda out: ["report", str(REPO), "--out", out],
    lambda out: ["compare", "m.csv", "--scenario", FLAT, "--out", out],
    lambda out: ["schema", "--out", out],
    lambda out: ["passability", VEHICLE, "--out", out + "/p.json"],
    lambda out: ["fit", "t.csv", "--inputs", "a,b", "--outputs", "y", "--fit-json", out + "/fit.json"],
], ids=["run", "simulate", "terrain", "report", "compare", "schema", "passability", "fit"])
def test_an_out_name_too_long_is_one_line_and_exit_2(tmp_path, capsys, monkeypatch, command):
    """A 300-character ``--out`` component raised ENAMETOOLONG tracebacks in six commands."""
    _no_simulation(monkeypatch)
    code, _, err = _cli(command(str(tmp_path / LONG_NAME)), capsys)
    assert code == 2 and ("--out" in err or "--fit-json" in err), err
    assert "File name too long" in err and len(err.strip().splitlines()) == 1, err


@pytest.mark.parametrize("address", ["garbage", "tcp://127.0.0.1", "http://127.0.0.1:8786", "tcp://127.0.0.1:99999",
                                     "tcp://:8786", "local:0", "local:100000"])
def test_a_malformed_dask_address_is_refused_at_once(tmp_path, capsys, monkeypatch, address):
    """They raised ValueError/TypeError tracebacks, or waited 30 s for a connection that could not be."""
    _no_study(monkeypatch)
    started = time.monotonic()
    code, _, err = _cli(["run", STUDY, "--out", str(tmp_path / "s"), "--dask", address, "--quiet"], capsys)
    assert code == 2 and "--dask" in err and "bad Dask address" in err, err
    assert time.monotonic() - started < 10.0 and not (tmp_path / "s").exists()


def test_the_worker_count_is_bounded(tmp_path, capsys, monkeypatch):
    _no_study(monkeypatch)
    code, _, err = _cli(["run", STUDY, "--out", str(tmp_path / "s"), "--jobs", "100000"], capsys)
    assert code == 2 and "--jobs" in err and "between 1 and 256" in err, err


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_run_report_in_a_read_only_folder_is_refused(tmp_path, capsys):
    run = tmp_path / "run"
    run.mkdir()
    write_timeseries(run / "timeseries.csv", seed=1, duration_s=1.0)
    run.chmod(0o555)
    try:
        code, _, err = _cli(["report", "--run", str(run)], capsys)
    finally:
        run.chmod(0o755)
    assert code == 2 and "cannot write" in err and str(run) in err, err


@pytest.mark.parametrize("number, code", [(errno.EACCES, 2), (errno.EROFS, 2), (errno.ENOSPC, 1)])
def test_an_os_error_while_writing_a_report_is_one_line(tmp_path, capsys, monkeypatch, number, code):
    """A folder that turns read-only (or a disk that fills) while the report is written: one line
    with the path and the system's reason, never a traceback (as root, chmod cannot show it)."""
    import study.report.html as html

    def fail(report, path):
        raise OSError(number, os.strerror(number), str(path))

    monkeypatch.setattr(html, "write_html", fail)
    run = tmp_path / "run"
    run.mkdir()
    write_timeseries(run / "timeseries.csv", seed=1, duration_s=1.0)
    exit_code, _, err = _cli(["report", "--run", str(run)], capsys)
    assert exit_code == code and f"{run / 'run_report.html'}: {os.strerror(number)}" in err, err
    assert len(err.strip().splitlines()) == 1, err


SIGTERM_DURING = """
import os, signal, sys, time
sys.path.insert(0, {here!r})
import {module} as target
def stop(*args, **kwargs):
    os.kill(os.getpid(), signal.SIGTERM)
    time.sleep(30)  # the signal arrives here, in the middle of the work
target.{function} = stop
from study.cli import main
sys.exit(main({argv!r}))
"""


@pytest.mark.parametrize("command", ["fit", "report"])
def test_sigterm_during_fit_or_report_exits_130_with_the_message(tmp_path, command):
    """Fit and report were killed by SIGTERM (no exit 130, no message) while run's studies were not."""
    from test_report_data import write_wall_study

    if command == "fit":
        module, function = "study.commands.fit", "fit_all"
        argv = ["fit", str(_table(tmp_path / "t.csv")), "--inputs", "a,b", "--outputs", "y"]
    else:
        module, function = "study.report.build", "assemble"
        argv = ["report", str(write_wall_study(tmp_path))]
    code = SIGTERM_DURING.format(here=str(Path(__file__).parent), module=module, function=function, argv=argv)
    started = time.monotonic()
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 130, (result.returncode, result.stderr)
    assert "interrupted; finished work is kept" in result.stderr and "Traceback" not in result.stderr
    assert time.monotonic() - started < 25.0  # stopped at once, not after the 30 s of work


def test_sigterm_handler_is_restored_after_a_command(tmp_path, capsys):
    before = signal.getsignal(signal.SIGTERM)
    main(["schema", "--out", str(tmp_path)])
    capsys.readouterr()
    assert signal.getsignal(signal.SIGTERM) is before
