"""Cheap stand-ins for the runner tests (no tests here): a fake study and fake simulations.

The fake study bypasses the YAML loader (``run_study`` takes any object with ``.study`` and
``.scenario_for``): trench width 2.0-2.6 m x speed 10-30 km/h, 3 x 3 grid, plus test points.
The fake simulations are module-level functions, so worker processes import them by name.

Environment: ``FAKE_SIM_SLEEP_S`` (seconds each fake run sleeps), ``FAKE_SIM_COUNTER`` (a file
each fake run appends ``[speed_kmh, width_m or height_m]`` to, one JSON line per computed run) and
``FAKE_SIM_GATE`` (a path: once the counter holds ``FAKE_SIM_GATE_AFTER`` runs, each further run
waits, up to :data:`GATE_TIMEOUT_S`, until that path exists; a test then knows its study is still
running, however loaded the machine).
"""
from __future__ import annotations

import functools
import json
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from study.config.loader import load_vehicle, set_dotted
from study.config.scenario import RunScenario
from study.config.study_file import StudyFile
from study.config.vehicle import VehicleSpec
from study.run.results import RunResult

REFERENCE_VEHICLE = os.path.join(os.path.dirname(__file__), "..", "..", "scenarios", "vehicles", "reference.yaml")

BASE = {"name": "fake", "terrain": {"type": "trench", "width_m": 2.0, "depth_m": 2.0, "position_m": 12.0,
                                    "length_m": 40.0},
        "speed_kmh": 10.0, "duration_s": 1.0, "settle_s": 0.2, "sample_rate_hz": 250.0}


@functools.cache
def make_vehicle() -> VehicleSpec:
    """The shipped reference vehicle, for fake scenarios."""
    return load_vehicle(REFERENCE_VEHICLE)


#: The base run of the fake road study: an ISO 8608 road whose Gd(n0) the study varies.
ROAD_BASE = {"name": "fake-road", "terrain": {"type": "iso8608", "gd_n0_m3": 2.56e-4, "length_m": 80.0,
                                              "lead_in_m": 5.0, "ramp_in_m": 5.0},
             "speed_kmh": 20.0, "duration_s": 1.0, "settle_s": 0.2, "sample_rate_hz": 250.0}


@dataclass
class FakeStudy:
    """The two members run_study needs: ``study`` and ``scenario_for`` (on ``base``)."""

    study: StudyFile
    vehicle: VehicleSpec
    base: dict = None

    def scenario_for(self, point: dict[str, float]) -> RunScenario:
        data = json.loads(json.dumps(self.base or BASE))
        paths = {v.name: v.path for v in self.study.variables}
        for name, value in point.items():
            set_dotted(data, paths[name], float(value))
        return RunScenario.model_validate(dict(data, vehicle=self.vehicle))


def fake_study(speed_max: float = 30.0, test_count: int = 3, method: str = "grid",
               start_s: float = 0.2) -> FakeStudy:
    design = {"method": method} if method == "grid" else {"method": method, "samples": 6, "seed": 5}
    study = StudyFile(
        name="fake", study_type="trench", base="unused.yaml",
        variables=[{"name": "width_m", "path": "terrain.width_m", "min": 2.0, "max": 2.6, "levels": 3},
                   {"name": "speed_kmh", "path": "speed_kmh", "min": 10.0, "max": speed_max, "levels": 3}],
        design=design, test_points={"count": test_count, "seed": 7},
        responses=["y5_shock_peak_mps2"], report={"evaluation_start_s": start_s})
    return FakeStudy(study, make_vehicle())


def fake_road_study() -> FakeStudy:
    """A road study on the fake simulation: speed 10-40 km/h x Gd(n0) at the ISO 8608 class means B-D,
    3 x 3 grid, no test points, one ride index (y2, to fit few surrogates). The driver's absorbed
    power of :func:`fake_responses` reaches 6 W at 25 km/h on the class D road and not below 50 km/h
    on the others (:func:`severity`)."""
    study = StudyFile(
        name="fake-road", study_type="road", base="unused.yaml",
        variables=[{"name": "speed_kmh", "path": "speed_kmh", "min": 10.0, "max": 40.0, "levels": 3},
                   {"name": "gd_n0_m3", "path": "terrain.gd_n0_m3", "min": 6.4e-5, "max": 1.024e-3, "levels": 3}],
        design={"method": "grid"}, test_points={"count": 0}, responses=["y2_driver_awz_mps2"],
        report={"evaluation_start_s": 0.2})
    return FakeStudy(study, make_vehicle(), ROAD_BASE)


def severity(scenario: RunScenario) -> float:
    """What scales the fake accelerations besides speed: the trench width or wall height [m], or on a
    road 0.8 sqrt(Gd(n0) / 2.56e-4 m³) (so that the driver's seat RMS is 0.0283 m/s² per km/h on the
    class C road, twice that on class D)."""
    terrain = scenario.terrain
    if terrain.type == "iso8608":
        return 0.8 * float(np.sqrt(terrain.gd_n0_m3 / 2.56e-4))
    return getattr(terrain, "width_m", None) or terrain.height_m


def fake_simulate(scenario: RunScenario, progress: bool = False, log=None) -> RunResult:
    """A completed run: sine seat accelerations whose amplitude grows with speed and obstacle size
    (trench width or wall height)."""
    time.sleep(float(os.environ.get("FAKE_SIM_SLEEP_S", "0")))
    counter = os.environ.get("FAKE_SIM_COUNTER")
    _wait_at_gate(counter)
    if counter:
        line = json.dumps(run_id(scenario.model_dump(mode="json"))) + "\n"
        fd = os.open(counter, os.O_WRONLY | os.O_APPEND | os.O_CREAT)
        try:
            os.write(fd, line.encode())
        finally:
            os.close(fd)
    if log is not None:
        log.info("fake run at %s km/h", scenario.speed_kmh)
    return RunResult("completed", timeseries=_signals(scenario, scenario.drive_time_s), summary={"fake": True})


#: Longest a fake run waits at its gate [s] (a test that never opens it fails on its own timeout first).
GATE_TIMEOUT_S = 120.0


def _wait_at_gate(counter: str | None) -> None:
    """Wait for ``FAKE_SIM_GATE`` to exist once ``counter`` holds ``FAKE_SIM_GATE_AFTER`` runs."""
    gate = os.environ.get("FAKE_SIM_GATE")
    if not gate or not counter:
        return
    done = len(Path(counter).read_text().splitlines()) if os.path.exists(counter) else 0
    if done < int(os.environ.get("FAKE_SIM_GATE_AFTER", "0")):
        return
    deadline = time.monotonic() + GATE_TIMEOUT_S
    while not os.path.exists(gate) and time.monotonic() < deadline:
        time.sleep(0.02)


def mixed_simulate(scenario: RunScenario, progress: bool = False, log=None) -> RunResult:
    """Outcomes by corner of the fake design: widest trench not passed (the fastest one raises),
    narrowest trench at the lowest speed failed, every other point completed."""
    width, speed = scenario.terrain.width_m, scenario.speed_kmh
    if width == 2.6 and speed == 30.0:
        raise RuntimeError("solver diverged at t = 0.4 s")
    if width == 2.6:
        return RunResult("not_passed", reason="hull stuck in the trench",
                         timeseries=_signals(scenario, 0.5 * scenario.drive_time_s))
    if width == 2.0 and speed == 10.0:
        return RunResult("failed", reason="contact search failed")
    return fake_simulate(scenario, progress, log)


def crashing_simulate(scenario: RunScenario, progress: bool = False, log=None) -> RunResult:
    """Kills its worker process at the centre point of the fake grid; else :func:`fake_simulate`."""
    if scenario.terrain.width_m == 2.3 and scenario.speed_kmh == 20.0:
        os._exit(3)
    return fake_simulate(scenario, progress, log)


def fake_responses(timeseries: dict, evaluation: dict) -> dict[str, float]:
    """Responses from the fake channels, over ``time_s >= evaluation['start_s']``."""
    keep = timeseries["time_s"] >= evaluation["start_s"]
    az = timeseries["driver_az_mps2"][keep]
    rms = float(np.sqrt(np.mean(az ** 2)))
    return {"y1_driver_av_mps2": rms, "y2_driver_awz_mps2": 0.9 * rms,
            "y3_travel_rms_m": float(np.sqrt(np.mean(timeseries["travel_wheel1_m"][keep] ** 2))),
            "y4_gunner_av_mps2": float(np.sqrt(np.mean(timeseries["gunner_az_mps2"][keep] ** 2))),
            "y5_shock_peak_mps2": float(np.max(np.abs(az))), "driver_absorbed_power_w": 3.0 * rms ** 2,
            "not_a_number": float("nan")}


def run_id(scenario: dict) -> list[float]:
    """``[speed_kmh, obstacle size]`` of a scenario dict (as in scenario.json)."""
    terrain = scenario["terrain"]
    return [scenario["speed_kmh"], terrain.get("width_m", terrain.get("height_m"))]


def _signals(scenario: RunScenario, drive_s: float) -> dict[str, np.ndarray]:
    t = np.arange(int(drive_s * scenario.sample_rate_hz)) / scenario.sample_rate_hz
    amplitude = 0.05 * scenario.speed_kmh * severity(scenario)
    wave = np.sin(2 * np.pi * 2.0 * t)
    side = 0.1 * amplitude * np.cos(2 * np.pi * 1.5 * t)
    return {"time_s": t, "speed_mps": np.full_like(t, scenario.speed_mps),
            "driver_ax_mps2": side, "driver_ay_mps2": 0.5 * side, "driver_az_mps2": amplitude * wave,
            "gunner_ax_mps2": side, "gunner_ay_mps2": 0.5 * side, "gunner_az_mps2": 0.8 * amplitude * wave,
            "travel_wheel1_m": 0.002 * amplitude * wave}


def interrupted_main(out_dir: str) -> None:
    """Run the fake study with 2 worker processes (the SIGINT test runs this in a subprocess).

    SIGINT handled as at a terminal: a test run started in the background by a non-interactive shell
    (``./.ci/run &``) inherits SIGINT ignored, and the study would run to its end."""
    import signal

    from study.execution.runner import run_study

    signal.signal(signal.SIGINT, signal.default_int_handler)

    try:
        run_study(fake_study(), out_dir, executor="processes", jobs=2, simulate_fn=fake_simulate,
                  responses_fn=fake_responses, progress=False)
    except KeyboardInterrupt:
        sys.exit(130)

