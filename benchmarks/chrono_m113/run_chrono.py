"""Run Chrono's M113 on one of the workbench's roads with the cross-check driver, and measure it with
the workbench's own ``run-study metrics``.

The driver binary (``m113_driver``, built by the user from ``m113_driver.cpp`` against their
Chrono::Vehicle build) is named by ``--driver PATH`` or the environment variable
``CHRONO_M113_DRIVER``. One run writes into ``--out DIR``:

- ``ground.obj``: the road (``export_terrain.py``), with a flat apron behind x = 0 where the vehicle
  settles and gets up to speed; ``ground_boxes.csv``: the same road as collision boxes, when the run's
  ground is the box ground (``--ground boxes``);
- ``chrono.csv``: the driver's samples; ``driver.log``: its console output;
- ``seat.csv``: the samples up to the end of the evaluation window (``chrono_csv.py``), the input of
  ``run-study metrics seat.csv --start-s <window start>``;
- ``metrics.json``: that command's indices; ``summary.json``: the run's figures (speed hold, static
  and mean wheel loads, crossing of an obstacle, wall time per simulated second, exit status).

    CHRONO_M113_DRIVER=/path/to/m113_driver python benchmarks/chrono_m113/run_chrono.py \
        scenarios/checks/flat_30kmh.yaml --speed-kmh 36 --out /tmp/chrono/flat_36

Exit codes: 0 the run finished and was measured (an obstacle not crossed is a result, not an error),
1 the driver failed (the model broke or the binary crashed), 2 bad input.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import os
import re
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
for path in (str(ROOT), str(HERE)):
    if path not in sys.path:
        sys.path.insert(0, path)

from chrono_csv import crossing, read_driver_csv, road_window, static_state, window_figures, write_metrics_input  # noqa: E402
from export_terrain import (build_for_m113, parse_value, terrain_from_block, terrain_from_run_file, write_boxes,  # noqa: E402
                            write_obj)
from study.cli import main as cli_main  # noqa: E402
from study.config.loader import load_run_file, load_vehicle  # noqa: E402
from study.shared.errors import EXIT_BAD_INPUT, EXIT_OK, EXIT_RUNTIME, InputError, Problem  # noqa: E402

DRIVER_ENV = "CHRONO_M113_DRIVER"
#: collision sweep radius of the exported mesh ground in Chrono [m]: with none, Chrono's M113 broke 1.1 s into
#: settling on the flat OBJ (a shoe off its track); with 0.01 m it settles and drives (benchmarks/RESULTS.md)
MESH_SWEEP_M = 0.01
#: Chassis reference point (sprocket axles) ahead of the chassis centre of mass [m] (Chrono 10.0.0,
#: M113_Chassis.cpp:38).
REFERENCE_AHEAD_OF_COM_M = 2.006
#: Track length behind the reference point plus the sprocket ahead of it [m]: the apron must hold it.
VEHICLE_LENGTH_M = 4.205 + 0.3
#: Acceleration assumed when sizing the run-up [m/s^2]. Chrono's M113 from rest at full throttle on flat
#: ground (measured): 97 % of 5, 10, 15, 20 km/h after 0.8, 3.6, 10.5, 34.6 m (its driveline gives 55-86 kW
#: above 3 m/s); v^2 / (2 x 0.4) + 5 m is 6.2, 14.6, 26.7, 43.6 m. A run-up too short shows as a speed
#: error in summary.json.
RUN_UP_ACCELERATION_MPS2 = 0.4
#: The same with the workbench's drive on Chrono's sprockets (``WorkbenchDrive``) [m/s^2]: measured 0 to
#: 2.7 m/s in 0.6 s (the 11 kN m torque limit), above that the 156 kW power limit (1.4 m/s^2 at 8 m/s
#: less the tracks' resistance); 1.0 leaves a margin.
WORKBENCH_DRIVE_RUN_UP_ACCELERATION_MPS2 = 1.0
#: The workbench's M113 file, whose drive (engine power, sprocket torque limit) ``WorkbenchDrive`` reads.
M113_VEHICLE_FILE = ROOT / "scenarios" / "vehicles" / "m113.yaml"
#: A centre of mass this far below the lowest point of the ground [m] fell through it: the run failed
#: (the driver's own check sees a shoe off its track or a non-finite state, not a vehicle below the mesh).
FELL_THROUGH_M = 1.0
#: A duration run whose driving time exceeds this factor times the time the target speed would take
#: (run-up and window) ends 'held': the vehicle never reached x = 0 or stalled in the window.
HELD_FACTOR = 3.0
STANDARD_GRAVITY_MPS2 = 9.81  # Chrono::Vehicle's default gravity (ChSystem: (0, 0, -9.81))
#: Driver exit codes (m113_driver.cpp).
DRIVER_DONE, DRIVER_FAILED, DRIVER_BAD_INPUT, DRIVER_HELD = 0, 1, 2, 3


@dataclass(frozen=True)
class WorkbenchDrive:
    """The workbench's drive law on Chrono's sprockets (the driver's ``--drive workbench:P,T``): each sprocket
    throttle x ``max_sprocket_torque_nm``, both lowered together within ``engine_power_w`` of driving
    power, in place of Chrono's engine, automatic transmission and driveline. So the two engines' tracks
    can be compared under one drive (Chrono's powertrain gives 2.1-2.5 kN m a sprocket at 5 km/h, ours up
    to 11 kN m)."""

    engine_power_w: float
    max_sprocket_torque_nm: float

    @classmethod
    def from_vehicle_file(cls, path: Path = M113_VEHICLE_FILE) -> "WorkbenchDrive":
        drive = load_vehicle(path).drive
        return cls(drive.engine_power_w, drive.max_sprocket_torque_nm)

    def driver_args(self) -> list[str]:
        return ["--drive", f"workbench:{self.engine_power_w:.9g},{self.max_sprocket_torque_nm:.9g}"]


@dataclass
class ChronoRun:
    """One run of the driver. ``terrain`` a workbench terrain spec; ``speed_mps`` target; exactly one of
    ``distance_m`` (centre of mass from x = 0) and ``duration_s`` (from x = 0); ``run_up_m`` flat ground
    the CoM starts behind x = 0 (None: sized from the speed); ``max_time_s`` driving-time limit of an
    obstacle run (None: none); ``obstacle_end_m`` where an obstacle ends (crossing check); ``ground``
    "primitives" builds a flat road, a half-round, a wall or a trench (sharp edges) from Chrono's
    collision primitives (:func:`primitive_ground`) and any other road from the exported mesh, "boxes"
    the same primitives and any other road from collision boxes following it
    (``export_terrain.ground_boxes``), "mesh" the mesh always. On the mesh Chrono's M113 ran at 33 s of
    wall time per simulated second (7 on primitives; the boxes 9) and fell through the flat mesh 14 s
    into driving at 8 m/s; on the class D road at 20 km/h it drove off the mesh's side (the steering, not the
    mesh: it did the same on the boxes; ``steer_brake``). ``drive`` None is Chrono's own powertrain, a
    :class:`WorkbenchDrive` the workbench's drive law."""

    terrain: object
    speed_mps: float
    distance_m: float | None = None
    duration_s: float | None = None
    sample_rate_hz: float = 500.0
    settle_s: float = 2.0
    step_s: float = 5e-4
    run_up_m: float | None = None
    max_time_s: float | None = None
    chassis_collision: str = "primitives"
    obstacle_end_m: float | None = None
    extra_args: list[str] = field(default_factory=list)
    mesh_sweep_m: float = MESH_SWEEP_M
    ground: str = "primitives"
    drive: WorkbenchDrive | None = None
    #: the driver's --steer-brake: the inner track braked by this x |steering| (0: steering by the drive alone,
    #: which let the M113 drift off the 6 m road sideways at 20 km/h on the class D road, on the mesh and the boxes)
    steer_brake: float = 0.0

    def run_up(self) -> float:
        """Run-up length [m]: the given one, or the distance to reach the speed at the drive's run-up
        acceleration (RUN_UP_ACCELERATION_MPS2, WORKBENCH_DRIVE_RUN_UP_ACCELERATION_MPS2) plus 5 m to
        settle the controller."""
        if self.run_up_m is not None:
            return self.run_up_m
        a = RUN_UP_ACCELERATION_MPS2 if self.drive is None else WORKBENCH_DRIVE_RUN_UP_ACCELERATION_MPS2
        return math.ceil(self.speed_mps ** 2 / (2 * a) + 5.0)


def find_driver(given: str | None) -> Path:
    """The driver binary from ``given`` or $CHRONO_M113_DRIVER; InputError if missing or not executable."""
    text = given or os.environ.get(DRIVER_ENV)
    if not text:
        raise InputError(Problem("--driver", 0, 0, "driver", f"give --driver PATH or set {DRIVER_ENV}"))
    path = Path(text)
    if not (path.is_file() and os.access(path, os.X_OK)):
        raise InputError(Problem(str(path), 0, 0, "driver", "not an executable file"))
    return path


GROUNDS = ("primitives", "boxes", "mesh")
#: The box ground's file in a run folder, beside ground.obj.
BOXES_FILE = "ground_boxes.csv"


def ground_args(run: ChronoRun, obj: Path) -> list[str]:
    """The driver's ground arguments: the primitives where they stand for the road (unless the ground is
    "mesh"), else the box file BOXES_FILE beside ``obj`` (ground "boxes") or the mesh ``obj``."""
    ground = primitive_ground(run.terrain) if run.ground != "mesh" else None
    if ground is not None:
        return ground
    if run.ground == "boxes":
        return ["--terrain", f"boxes:{obj.with_name(BOXES_FILE)}"]
    return ["--terrain", str(obj)]


def driver_command(driver: Path, run: ChronoRun, obj: Path, csv_path: Path) -> list[str]:
    """The driver's command line for ``run`` (the CoM starts ``run_up`` behind x = 0); a box ground is
    read from BOXES_FILE beside ``obj``."""
    run_up = run.run_up()
    start_x = -run_up + REFERENCE_AHEAD_OF_COM_M
    if run.distance_m is not None:
        end = ["--distance-m", f"{run_up + run.distance_m + 0.5:.9g}"]
    else:   # the duration counts from the CoM at x = 0, whatever speed the vehicle reaches on its run-up
        end = ["--duration-s", f"{run.duration_s + 1.0 / run.sample_rate_hz:.9g}", "--clock-from-com-x", "0"]
    command = [str(driver), *ground_args(run, obj), "--speed-mps", f"{run.speed_mps:.9g}",
               *end, "--out", str(csv_path), "--step-s", f"{run.step_s:.9g}",
               "--sample-hz", f"{run.sample_rate_hz:.9g}", "--settle-s", f"{run.settle_s:.9g}",
               "--start-x", f"{start_x:.9g}", "--chassis-collision", run.chassis_collision,
               "--mesh-sweep-m", f"{run.mesh_sweep_m:.9g}"]
    max_time_s = run.max_time_s
    if max_time_s is None and run.duration_s is not None:
        # a vehicle that never reaches x = 0 ends 'held' instead of driving for ever
        max_time_s = HELD_FACTOR * (run_up / run.speed_mps + run.duration_s) + 10.0
    if max_time_s is not None:
        command += ["--max-time-s", f"{max_time_s:.9g}"]
    if run.drive is not None:
        command += run.drive.driver_args()
    if run.steer_brake > 0:
        command += ["--steer-brake", f"{run.steer_brake:.9g}"]
    return command + list(run.extra_args)


def primitive_ground(terrain) -> list[str] | None:
    """The driver's ground arguments for a road Chrono builds from collision primitives on its flat patch
    (``--terrain flat`` and ``--obstacle KIND:...`` in the workbench's terrain fields): flat ground, a
    half-round, a wall or a trench with sharp edges; None for any other road (the exported mesh)."""
    kind = getattr(terrain, "type", None)
    if kind == "flat":
        return ["--terrain", "flat"]
    if kind == "half_round":
        obstacle = f"half_round:{terrain.height_m:.9g},{terrain.position_m:.9g}"
    elif kind == "wall" and terrain.edge_radius_m == 0:
        obstacle = f"wall:{terrain.height_m:.9g},{terrain.position_m:.9g}"
    elif kind == "trench" and terrain.edge_radius_m == 0:
        obstacle = f"trench:{terrain.width_m:.9g},{terrain.position_m:.9g},{terrain.depth_m:.9g}"
    else:
        return None
    return ["--terrain", "flat", "--obstacle", obstacle]


def parse_wall_time(log: str) -> dict[str, float]:
    """Wall time per simulated second from the driver's 'wall time:' line (settling included, and driving
    alone); empty if the line is missing."""
    match = re.search(r"wall time: ([\d.eE+-]+) s for ([\d.eE+-]+) s simulated .*?: ([\d.eE+-]+) s per simulated s; "
                      r"driving alone ([\d.eE+-]+) s per simulated s", log)
    if not match:
        return {}
    wall, sim, per, driving = (float(g) for g in match.groups())
    return {"wall_s": wall, "simulated_s": sim, "wall_per_simulated_s": per, "driving_wall_per_simulated_s": driving}


def parse_mass(log: str) -> dict[str, float]:
    """The vehicle mass [kg] from the driver's first line; empty if missing."""
    match = re.search(r"mass ([\d.eE+-]+) kg", log)
    return {"vehicle_mass_kg": float(match.group(1))} if match else {}


def metrics(seat_csv: Path, start_s: float) -> dict:
    """The workbench's ``run-study metrics SEAT_CSV --json --start-s START_S`` (run in this process)."""
    printed, errors = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(printed), contextlib.redirect_stderr(errors):
        code = cli_main(["metrics", str(seat_csv), "--json", "--start-s", f"{start_s:.9g}"])
    if code != EXIT_OK:
        raise RuntimeError(f"run-study metrics {seat_csv} failed: {errors.getvalue().strip()}")
    return json.loads(printed.getvalue())


def run_chrono(run: ChronoRun, out: Path, driver: Path) -> dict:
    """Run ``run`` into folder ``out``; returns (and writes) summary.json's content. The road, the driver's
    CSV and log stay in ``out`` whatever the outcome."""
    out.mkdir(parents=True, exist_ok=True)
    if run.ground not in GROUNDS:
        raise InputError(Problem("<run>", 0, 0, "ground", f"one of {', '.join(GROUNDS)}, not {run.ground!r}"))
    terrain = build_for_m113(run.terrain, apron_m=run.run_up() + VEHICLE_LENGTH_M + 5.0)
    obj = out / "ground.obj"
    write_obj(terrain, obj)
    if run.ground == "boxes" and primitive_ground(run.terrain) is None:
        write_boxes(terrain, out / BOXES_FILE)
    lowest_ground_z = float(terrain.mesh.points[:, 2].min())
    csv_path = out / "chrono.csv"
    command = driver_command(driver, run, obj, csv_path)
    started = time.monotonic()
    done = subprocess.run(command, capture_output=True, text=True)
    (out / "driver.log").write_text(" ".join(command) + "\n" + done.stdout + done.stderr)
    summary: dict = {"command": command, "driver_exit": done.returncode, "speed_target_mps": run.speed_mps,
                     "process_wall_s": time.monotonic() - started, **parse_wall_time(done.stdout),
                     **parse_mass(done.stdout)}
    if done.returncode == DRIVER_BAD_INPUT:
        raise InputError(Problem(str(driver), 0, 0, "driver arguments", done.stderr.strip()))
    summary["status"] = {DRIVER_DONE: "completed", DRIVER_HELD: "held (time limit)"}.get(done.returncode, "failed")
    record = read_driver_csv(csv_path) if done.returncode in (DRIVER_DONE, DRIVER_HELD) else None
    if record is not None and record.columns["com_z_m"].min() < lowest_ground_z - FELL_THROUGH_M:
        i = int(record.columns["com_z_m"].argmin())
        summary["status"] = "failed"
        summary["failure"] = (f"fell through the ground: centre of mass at z = {record.columns['com_z_m'][i]:.3g} m "
                              f"at t = {record.time_s[i]:.4g} s, x = {record.columns['com_x_m'][i]:.4g} m "
                              f"(lowest ground {lowest_ground_z:.3g} m)")
        record = None
    if record is not None:
        summary.update(static_state(record))
        if "vehicle_mass_kg" in summary:
            weight = summary["vehicle_mass_kg"] * STANDARD_GRAVITY_MPS2
            summary["static_load_error_pct"] = 100 * (summary["static_wheel_load_total_n"] - weight) / weight
        if run.obstacle_end_m is not None:
            summary.update(crossing(record, run.obstacle_end_m))
        try:
            window = road_window(record, run.distance_m, run.duration_s)
        except ValueError as exc:
            summary["window_error"] = str(exc)
        else:
            write_metrics_input(record, window, out / "seat.csv")
            summary.update(window_figures(record, window, run.speed_mps))
            indices = metrics(out / "seat.csv", window.start_s)
            (out / "metrics.json").write_text(json.dumps(indices, indent=2) + "\n")
            summary["metrics"] = {k: indices[k] for k in ("awz_mps2", "av_mps2", "absorbed_power_w",
                                                          "shock_peak_mps2", "crest_factor", "vdv_mps175")}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def run_from_args(args: argparse.Namespace) -> ChronoRun:
    """A ChronoRun from a run scenario file (or --terrain-json) and the command's overrides."""
    overrides = {}
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep:
            raise InputError(Problem("--set", 0, 0, item, "expected terrain.FIELD=VALUE"))
        overrides[key] = parse_value(value)
    if args.terrain_json is not None:
        spec = terrain_from_block(json.loads(args.terrain_json), "--terrain-json")
        speed_kmh, distance_m, duration_s, rate, settle = args.speed_kmh, args.distance_m, args.duration_s, 500.0, 2.0
    else:
        run_file, _ = load_run_file(args.scenario)
        spec = terrain_from_run_file(args.scenario, overrides)
        speed_kmh = args.speed_kmh or run_file.speed_kmh
        distance_m, duration_s = run_file.distance_m, run_file.duration_s
        if args.distance_m is not None or args.duration_s is not None:
            distance_m, duration_s = args.distance_m, args.duration_s
        rate, settle = run_file.sample_rate_hz, run_file.settle_s
    if args.settle_s is not None:
        settle = args.settle_s
    if speed_kmh is None or not speed_kmh > 0:
        raise InputError(Problem("--speed-kmh", 0, 0, "speed_kmh", "a positive speed is needed"))
    if (distance_m is None) == (duration_s is None):
        raise InputError(Problem("--distance-m", 0, 0, "distance_m", "give exactly one of --distance-m and --duration-s"))
    obstacle = build_for_m113(spec, apron_m=0.0).obstacle
    return ChronoRun(spec, speed_kmh / 3.6, distance_m, duration_s, rate, settle, args.step_s, args.run_up_m,
                     args.max_time_s, args.chassis_collision, obstacle.end_m if obstacle is not None else None,
                     drive=WorkbenchDrive.from_vehicle_file() if args.drive == "workbench" else None,
                     ground=args.ground, steer_brake=args.steer_brake)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("scenario", nargs="?", help="run scenario YAML (kind: run): terrain, speed, distance/duration")
    source.add_argument("--terrain-json", help="a terrain block as JSON instead of a scenario file")
    parser.add_argument("--out", required=True, help="run folder")
    parser.add_argument("--driver", help=f"the m113_driver binary (default: ${DRIVER_ENV})")
    parser.add_argument("--set", action="append", default=[], metavar="terrain.FIELD=VALUE",
                        help="change a field of the scenario's terrain block (repeatable)")
    parser.add_argument("--speed-kmh", type=float, help="target speed [km/h] (default: the scenario's)")
    parser.add_argument("--distance-m", type=float, help="evaluated distance from x = 0 [m] (overrides the scenario)")
    parser.add_argument("--duration-s", type=float, help="evaluated time from x = 0 [s] (overrides the scenario)")
    parser.add_argument("--run-up-m", type=float, help="flat run-up behind x = 0 [m] (default: from the speed)")
    parser.add_argument("--max-time-s", type=float, help="driving-time limit [s] (an obstacle that holds the vehicle)")
    parser.add_argument("--settle-s", type=float, help="settling with the brakes on before driving [s] "
                        "(default: the scenario's)")
    parser.add_argument("--step-s", type=float, default=5e-4, help="integration step [s] (default 5e-4)")
    parser.add_argument("--chassis-collision", choices=("none", "primitives"), default="primitives",
                        help="hull belly contact with the ground (default primitives)")
    parser.add_argument("--steer-brake", type=float, default=0.0,
                        help="brake the inner track by this x |steering| (0 to 1; default 0, steering by the drive alone)")
    parser.add_argument("--ground", choices=GROUNDS, default="primitives",
                        help="primitives where they stand for the road, else the mesh (default); boxes: the same "
                        "primitives, else collision boxes following the road; mesh: the mesh always")
    parser.add_argument("--drive", choices=("chrono", "workbench"), default="chrono",
                        help="Chrono's M113 powertrain (default) or the workbench's drive law with the power and "
                        "torque limit of scenarios/vehicles/m113.yaml")
    args = parser.parse_args(argv)
    try:
        driver = find_driver(args.driver)
        run = run_from_args(args)
        summary = run_chrono(run, Path(args.out), driver)
    except InputError as exc:
        for problem in exc.problems:
            print(problem, file=sys.stderr)
        return EXIT_BAD_INPUT
    except (RuntimeError, ValueError, OSError) as exc:
        print(f"run_chrono: {exc}", file=sys.stderr)
        return EXIT_RUNTIME
    print(json.dumps({k: v for k, v in summary.items() if k != "command"}, indent=2))
    return EXIT_OK if summary["status"] != "failed" else EXIT_RUNTIME


if __name__ == "__main__":
    sys.exit(main())
