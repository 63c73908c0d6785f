"""Fuzz the command line: every subcommand with hostile option values and with mutated run, study
and vehicle files, CSV tables and study folders. Each call must end with exit code 0 (done) or 2
(bad input, with a message), never another code, a traceback or an exception out of ``main``, and
within :data:`EXAMPLE_LIMIT_S` of processor time.

No simulation runs: ``study.run.simulate.simulate`` returns a short completed run and ``run_study`` is
a stub (so ``run`` is fuzzed with ``--no-report``; the study's own checks before any run are in
tests/unit/test_runner.py).
The default run tries :data:`EXAMPLES` calls per command (278 in all, about half a minute on two cores);
``-m slow`` tries ten times as many; ``CLI_FUZZ_SCALE=N`` scales both by hand.
"""
from __future__ import annotations

import collections
import functools
import math
import os
import shutil
import signal
import sys
from pathlib import Path

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, Phase, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from ruamel.yaml import YAML  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
from test_report_data import write_road_study, write_timeseries  # noqa: E402
from test_scenario_fuzz import _dump, _mutate_structure, _mutate_text  # noqa: E402

import study.config.loader as loader  # noqa: E402
from study.cli import main  # noqa: E402
from study.run.results import RunResult  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
#: Most processor time one call may take [s] (a report draws its figures, a fit refits every model for
#: its checks: a few seconds each); counted in CPU time, so a loaded machine does not fail the test.
EXAMPLE_LIMIT_S = 20.0
#: Calls per command in the default run (``-m slow``: ten times as many).
EXAMPLES = {"validate": 40, "schema": 15, "terrain": 15, "simulate": 40, "run": 40, "fit": 15, "metrics": 40,
            "report": 8, "passability": 40, "compare": 25}
SCALE = int(os.environ.get("CLI_FUZZ_SCALE", "1"))
#: Option values a hostile tester types: numbers beyond every bound, non-numbers, paths.
HOSTILE = ["0", "-1", "1e-12", "1e300", "-1e300", "nan", "inf", "-inf", "1e8", "100000", "3", "0.5", "2", "",
           "x", "garbage", "../..", "/", "tcp://127.0.0.1", "tcp://127.0.0.1:99999", "http://h:1", "local:0",
           "local:x", "local:100000", "a,b", "y,y", ",", "x" * 300]
SOURCES = {"run": "checks/trench_2p7_6kmh.yaml", "study": "quick.yaml", "vehicle": "vehicles/reference.yaml"}


class _TooSlow(Exception):
    pass


def _alarm(signum, frame):
    raise _TooSlow(f"a command took more than {EXAMPLE_LIMIT_S} s of processor time")


def quick_simulate(scenario, progress=False, log=None, settled_dir=None) -> RunResult:
    """A completed 2 s run of the driver's and gunner's seats (no model)."""
    t = np.arange(1000) / 500.0
    wave = np.sin(2 * np.pi * 2.0 * t)
    ts = {"time_s": t, **{f"{seat}_{axis}_mps2": (1.0 if axis == "az" else 0.2) * wave
                           for seat in ("driver", "gunner") for axis in ("ax", "ay", "az")}}
    return RunResult("completed", timeseries=ts, summary={"fake": True})


class _Summary:
    def text(self) -> str:
        return "not run (fuzz)"


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    """A copy of scenarios/ (mutated files sit beside the originals, so relative paths resolve), a
    study folder, a run folder and CSV tables."""
    root = tmp_path_factory.mktemp("cli_fuzz")
    shutil.copytree(REPO / "scenarios", root / "scenarios")
    study = write_road_study(root / "folders")
    for name in ("test.csv", "fit.json", "thresholds.json", "verification.json"):  # a cheap report, still real
        (study / name).unlink(missing_ok=True)
    run = root / "run"
    run.mkdir()
    write_timeseries(run / "timeseries.csv", seed=5, duration_s=2.0)
    x = np.linspace(10.0, 40.0, 12).tolist()
    g = [(i * 5 % 12) / 11.0 for i in range(12)]
    (root / "table.csv").write_text("speed_kmh,gd,y1,outcome\n" + "".join(
        f"{a!r},{b!r},{0.1 + a / 100 + b * b!r},completed\n" for a, b in zip(x, g)))
    (root / "points.csv").write_text("speed_kmh,gd\n20.0,0.5\n")
    t = np.arange(2500) / 500.0
    (root / "measured.csv").write_text("time_s,ax_mps2,ay_mps2,az_mps2\n" + "".join(
        f"{x!r},{0.1 * math.sin(3 * x)!r},{0.1 * math.cos(2 * x)!r},{math.sin(9 * x)!r}\n" for x in t.tolist()))
    return {"root": root, "study_dir": study, "run_dir": run, "table": root / "table.csv",
            "points": root / "points.csv", "measured": root / "measured.csv"}


@pytest.fixture(scope="module", autouse=True)
def no_simulation_and_cached_vehicle(world):
    """Simulations replaced by :func:`quick_simulate`, studies by a stub, the unmutated vehicle
    loaded once (as in test_scenario_fuzz); every call runs in the fuzz folder, so a relative
    path among the hostile values (``--out 2``) lands there."""
    import study.execution.runner as runner
    import study.run.simulate

    cwd = os.getcwd()
    os.chdir(world["root"])

    patches = [(study.run.simulate, "simulate", quick_simulate),
               (runner, "run_study", lambda *args, **kwargs: _Summary()),
               (loader, "load_vehicle", functools.lru_cache(maxsize=8)(loader.load_vehicle))]
    originals = [(module, name, getattr(module, name)) for module, name, _ in patches]
    for module, name, value in patches:
        setattr(module, name, value)
    yield
    for module, name, value in originals:
        setattr(module, name, value)
    os.chdir(cwd)


def _file(data, world, kind: str) -> str:
    """A file of ``kind`` (run, study, vehicle): the shipped one, a mutated copy beside it, or a path
    that is no such file."""
    choice = data.draw(st.sampled_from(["original", "original", "mutated", "mutated", "missing", "folder"]),
                       label=f"{kind} file")
    source = world["root"] / "scenarios" / SOURCES[kind]
    if choice == "original":
        return str(source)
    if choice == "missing":
        return str(source.with_name("no_such_file.yaml"))
    if choice == "folder":
        return str(source.parent)
    text = (REPO / "scenarios" / SOURCES[kind]).read_bytes()
    if data.draw(st.booleans(), label="text level"):
        content = _mutate_text(data, text)
    else:
        content = _dump(_mutate_structure(data, YAML(typ="safe", pure=True).load(text)))
    target = source.with_name(f"fuzzed_{kind}.yaml")
    target.write_bytes(content)
    return str(target)


def _value(data, label: str, valid: list[str]) -> str:
    """One of ``valid`` half of the time, else a hostile value or any float."""
    return data.draw(st.sampled_from(valid) | st.sampled_from(HOSTILE) | st.floats(allow_nan=True).map(repr)
                     if data.draw(st.booleans(), label=f"{label} hostile") else st.sampled_from(valid), label=label)


def _options(data, options: dict[str, list[str]]) -> list[str]:
    """Some of ``options`` (name -> its valid values), each with a valid or a hostile value."""
    chosen = data.draw(st.lists(st.sampled_from(sorted(options)), max_size=len(options), unique=True), label="options")
    argv = []
    for name in chosen:
        argv += [name] if options[name] is None else [name, _value(data, name, options[name])]
    return argv


def _out(data, world) -> str:
    """The output folder, or (a quarter of the time each) a name too long, a file, a folder under a file."""
    good = str(world["root"] / "out")
    return data.draw(st.sampled_from([good, good, good, str(world["root"] / ("x" * 300)), str(world["table"]),
                                      str(world["table"] / "below")]), label="--out")


def _csv(data, world, name: str) -> str:
    """A CSV file: a good one, or a copy with a few bytes inserted, cut or repeated."""
    good = world[name]
    if data.draw(st.booleans(), label=f"{name} as it is"):
        return str(good)
    target = good.with_name(f"fuzzed_{good.name}")
    target.write_bytes(_mutate_text(data, good.read_bytes()))
    return str(target)


def _study_dir(data, world) -> str:
    """The study folder, or a copy whose study.json has a few bytes changed."""
    if data.draw(st.booleans(), label="study folder as it is"):
        return str(world["study_dir"])
    copy = world["root"] / "fuzzed_study"
    shutil.rmtree(copy, ignore_errors=True)
    shutil.copytree(world["study_dir"], copy)
    (copy / "study.json").write_bytes(_mutate_text(data, (copy / "study.json").read_bytes()))
    return str(copy)


def _argv(command: str, data, world) -> list[str]:
    if command == "validate":
        return ["validate", *[_file(data, world, kind) for kind in data.draw(
            st.lists(st.sampled_from(sorted(SOURCES)), min_size=1, max_size=3), label="kinds")]]
    if command == "schema":
        return ["schema", *_options(data, {"--kind": ["run", "study", "vehicle"], "--out": [str(world["root"] / "s")]})]
    if command == "terrain":
        return ["terrain", _file(data, world, "run"), "--out", _out(data, world),
                *_options(data, {"--max-dx-m": ["0.1", "0.05"], "--road-width-m": ["5", "8"]})]
    if command == "simulate":
        return ["simulate", _file(data, world, "run"), "--out", _out(data, world), "--quiet",
                *_options(data, {"--duration-s": ["0.5", "2"]})]
    if command == "run":
        return ["run", _file(data, world, "study"), "--out", _out(data, world), "--quiet", "--no-report",
                *_options(data, {"--jobs": ["1", "2"], "--retry-failed": None, "--force": None}),
                *(["--dask", _value(data, "--dask", ["local:1", "tcp://127.0.0.1:8786"])]
                  if data.draw(st.booleans(), label="dask") else [])]
    if command == "fit":
        return ["fit", _csv(data, world, "table"), "--inputs", _value(data, "--inputs", ["speed_kmh,gd"]),
                "--outputs", _value(data, "--outputs", ["y1"]), "--kriging-restarts", _value(data, "restarts", ["0"]),
                *_options(data, {"--kfold": ["3", "5"], "--seed": ["0", "7"], "--json": None,
                                 "--rel-rmse": ["mean_relative"]}),
                *(["--predict", _csv(data, world, "points"), "--out", _out(data, world) + "/pred.csv"]
                  if data.draw(st.booleans(), label="predict") else [])]
    if command == "metrics":
        return ["metrics", _csv(data, world, "measured"),
                *_options(data, {"--seat": ["driver", "gunner"], "--start-s": ["0.5", "1"], "--json": None,
                                 "--time-col": ["time_s"], "--az-col": ["driver_az_mps2"]})]
    if command == "report":
        if data.draw(st.booleans(), label="one run"):
            return ["report", "--run", data.draw(st.sampled_from([str(world["run_dir"]), str(world["root"]),
                                                                  str(world["root"] / "none")]), label="run dir"),
                    *(["--out", _out(data, world)] if data.draw(st.booleans(), label="out") else [])]
        return ["report", *[_study_dir(data, world) for _ in range(data.draw(st.integers(1, 2), label="folders"))],
                *(["--out", _out(data, world)] if data.draw(st.booleans(), label="out") else [])]
    if command == "passability":
        return ["passability", _file(data, world, "vehicle"),
                *_options(data, {"--friction": ["0.9", "0.5"], "--tolerance-m": ["0.05"], "--json": None}),
                *(["--out", _out(data, world) + "/p.json"] if data.draw(st.booleans(), label="out") else [])]
    if command == "compare":
        return ["compare", _csv(data, world, "measured"), "--scenario", _file(data, world, "run"),
                "--out", _out(data, world), *_options(data, {"--seat": ["driver"], "--start-s": ["0", "0.5"],
                                                             "--json": None})]
    raise AssertionError(command)


#: Exit codes seen, per command (printed with ``-s``; each command must have reached its work at least once).
SEEN: dict[str, collections.Counter] = collections.defaultdict(collections.Counter)


def _call(argv: list[str], capsys) -> int:
    previous = signal.signal(signal.SIGPROF, _alarm)
    signal.setitimer(signal.ITIMER_PROF, EXAMPLE_LIMIT_S)
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse: a value of the wrong type, a missing argument
        code = exc.code
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.signal(signal.SIGPROF, previous)
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "Traceback" not in out, (argv, err)
    assert code in (0, 2), (argv, code, err)
    if code == 2:
        assert err.strip(), (argv, "exit 2 without a message")
    return code


def _fuzz(command: str, world, capsys, scale: int) -> None:
    @settings(max_examples=EXAMPLES[command] * scale * SCALE, deadline=None, derandomize=True, database=None,
              phases=(Phase.explicit, Phase.generate, Phase.shrink),  # no line tracing ("explain"): it slows
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                     HealthCheck.function_scoped_fixture])
    @given(data=st.data())
    def example(data):
        SEEN[command][_call(_argv(command, data, world), capsys)] += 1

    SEEN[command].clear()
    example()
    with capsys.disabled():
        print(f"\n{command}: {sum(SEEN[command].values())} calls, exit codes {dict(sorted(SEEN[command].items()))}")
    assert SEEN[command][0] > 0, f"no {command} call got through to its work: the fuzz tests only the refusals"


@pytest.mark.parametrize("command", sorted(EXAMPLES))
def test_every_command_exits_0_or_2_without_a_traceback(world, capsys, command):
    _fuzz(command, world, capsys, scale=1)


@pytest.mark.slow
@pytest.mark.parametrize("command", sorted(EXAMPLES))
def test_many_more_command_lines(world, capsys, command):
    _fuzz(command, world, capsys, scale=10)


def test_the_fuzzed_calls_reach_the_work(world, capsys):
    """The fuzz is worth something only if valid calls get through: the shipped files with good
    options finish with exit 0 here (simulation and study stubbed)."""
    scenarios = world["root"] / "scenarios"
    for argv in (["validate", str(scenarios / "quick.yaml")],
                 ["simulate", str(scenarios / "checks" / "trench_2p7_6kmh.yaml"), "--out", str(world["root"] / "o")],
                 ["run", str(scenarios / "quick.yaml"), "--out", str(world["root"] / "q"), "--no-report"],
                 ["passability", str(scenarios / "vehicles" / "reference.yaml"), "--json"],
                 ["metrics", str(world["measured"])],
                 ["compare", str(world["measured"]), "--scenario", str(scenarios / "checks" / "flat_30kmh.yaml"),
                  "--out", str(world["root"] / "c")],
                 ["report", "--run", str(world["run_dir"]), "--out", str(world["root"] / "r")]):
        assert main(argv) == 0, (argv, capsys.readouterr().err)
