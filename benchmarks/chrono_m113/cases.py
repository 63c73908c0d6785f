"""The cross-check cases on Chrono's M113 (issue #29, the Chrono columns), one folder per run.

Families (``--only`` picks some; every run goes through ``run_chrono.run_chrono``, so the indices
are the workbench's own ``run-study metrics``):

- ``flat``: flat ground at 10 m/s for 10 s: static and mean wheel loads, speed hold;
- ``half_round``: half-rounds of 0.10, 0.20, 0.25 m at 5, 10, 15, 20 km/h: y5 (the 30 Hz
  shock peak) against speed and the speed where it reaches 2.5 g, per height;
- ``road``: ISO 8608 class C and D (seed 1, waviness 2, isotropic coherence over the M113's 2.159 m
  gauge) at five speeds each, 10 s from x = 0: weighted RMS and absorbed power against speed, the
  6 W speed;
- ``step`` and ``gap``: a wall and a 2 m deep trench at 5 km/h, bisected to ``--tolerance-m``:
  the largest step climbed and gap crossed (published: 0.61 m and 1.68 m).

    nice -n 10 python benchmarks/chrono_m113/cases.py --driver /path/to/m113_driver --out RUNS_DIR

``--drive workbench`` puts the workbench's drive law (the M113 file's engine power and sprocket torque
limit) on Chrono's sprockets in place of its powertrain; ``--road-speeds D=10,15,20`` (repeatable)
replaces the road family's classes and speeds; ``--road-ground`` chooses the road family's ground:
``boxes`` (default), collision boxes following the road (``export_terrain.ground_boxes``), or ``mesh``,
the exported triangle mesh (4-6 times slower). ``--steer-brake 1`` brakes the inner track when the path
follower steers: without it the M113 drifted off the 6 m road sideways at 20 km/h, on either ground.

Writes ``RUNS_DIR/<family>/<run>/`` per run, ``RUNS_DIR/cases.json`` (every run's summary) and
``RUNS_DIR/cases.md`` (the tables, with wall time per simulated second of each run). A run already
in its folder (``summary.json`` present) is read, not repeated.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from export_terrain import build_for_m113, terrain_from_block  # noqa: E402
from run_chrono import ChronoRun, WorkbenchDrive, find_driver, run_chrono  # noqa: E402
from study.shared.errors import EXIT_BAD_INPUT, EXIT_OK, InputError  # noqa: E402

G = 9.80665
#: NRMM's obstacle ride limit: 2.5 g peak at the driver [m/s^2].
SHOCK_LIMIT_MPS2 = 2.5 * G
#: NRMM's random-terrain ride limit: 6 W absorbed power at the driver.
POWER_LIMIT_W = 6.0
HALF_ROUND_HEIGHTS_M = (0.10, 0.20, 0.25)
#: 20 km/h is as fast as Chrono's M113 gets on a run-up of reasonable length (5.8 m/s after 12 s from rest)
HALF_ROUND_SPEEDS_KMH = (5, 10, 15, 20)
ROAD_SPEEDS_KMH = {"C": (20, 30, 40, 50, 60), "D": (10, 15, 20, 30, 40)}
M113_TRACK_GAUGE_M = 2.159
CROSSING_SPEED_KMH = 5.0
#: Obstacle position from x = 0 (the CoM at the window start) [m] and the drive past it [m].
OBSTACLE_POSITION_M = 7.0
PAST_OBSTACLE_M = 10.0
#: Bisection brackets [m]: (surely crossed, surely not) before checking them.
STEP_BRACKET_M = (0.3, 1.0)
GAP_BRACKET_M = (1.0, 3.2)  # ours crosses 2.87 m (passability --verify): the bracket reaches past it
FAMILIES = ("flat", "half_round", "road", "step", "gap")


def crossing_limit_s(distance_m: float, speed_mps: float, run_up_m: float) -> float:
    """Driving-time limit of an obstacle run [s]: twice the nominal time (run-up included) plus 5 s."""
    return 2.0 * (distance_m + run_up_m) / speed_mps + 5.0


class Cases:
    """Runs the families into ``out`` with ``driver``, caching each run's summary."""

    def __init__(self, driver: Path, out: Path, step_s: float, drive: WorkbenchDrive | None = None,
                 road_speeds_kmh: dict[str, tuple] | None = None, road_ground: str = "boxes", steer_brake: float = 0.0):
        self.driver, self.out, self.step_s, self.drive = driver, out, step_s, drive
        self.road_ground, self.steer_brake = road_ground, steer_brake
        self.road_speeds_kmh = road_speeds_kmh or ROAD_SPEEDS_KMH
        self.summaries: dict[str, dict] = {}

    def run(self, key: str, run: ChronoRun) -> dict:
        folder = self.out / key
        cached = folder / "summary.json"
        if cached.is_file():
            summary = json.loads(cached.read_text())
        else:
            run.step_s = self.step_s
            summary = run_chrono(run, folder, self.driver)
        wall = summary.get("wall_per_simulated_s", float("nan"))
        print(f"{key}: {summary['status']}, wall {wall:.3g} s per simulated s", flush=True)
        self.summaries[key] = summary
        return summary

    # -- families -------------------------------------------------------------------------------------
    def flat(self) -> dict:
        spec = terrain_from_block({"type": "flat", "length_m": 200.0})
        return self.run("flat/flat_10mps", ChronoRun(spec, 10.0, duration_s=10.0, settle_s=3.0, drive=self.drive))

    def half_round(self) -> dict:
        table = {}
        for height in HALF_ROUND_HEIGHTS_M:
            spec = terrain_from_block({"type": "half_round", "height_m": height, "position_m": OBSTACLE_POSITION_M,
                                       "length_m": 40.0})
            end = build_for_m113(spec, apron_m=0.0).obstacle.end_m
            rows = []
            for kmh in HALF_ROUND_SPEEDS_KMH:
                s = self.run(f"half_round/h{height:.2f}_v{kmh}", ChronoRun(spec, kmh / 3.6, distance_m=end + PAST_OBSTACLE_M,
                                                                          obstacle_end_m=end, drive=self.drive))
                rows.append((kmh, s.get("metrics", {}).get("shock_peak_mps2"), s.get("wall_per_simulated_s"),
                             s.get("mean_speed_mps")))
            # the threshold on the speed each run held over the obstacle (Chrono's controller overshoots:
            # 16.8-18.5 km/h at a 15 km/h target), the target where a run has none
            held = sorted((mean * 3.6 if mean is not None else kmh, y5) for kmh, y5, _, mean in rows)
            table[f"{height:.2f}"] = {"rows": rows, "speed_at_2p5g_kmh": first_crossing(held, SHOCK_LIMIT_MPS2)}
        return table

    def road(self) -> dict:
        table = {}
        for road_class, speeds in self.road_speeds_kmh.items():
            rows = []
            for kmh in speeds:
                length = math.ceil(kmh / 3.6 * 10.0 * 1.1 + 30.0)
                spec = terrain_from_block({"type": "iso8608", "road_class": road_class, "waviness": 2.0, "seed": 1,
                                           "length_m": float(length), "lead_in_m": 15.0, "coherence": "isotropic",
                                           "track_gauge_m": M113_TRACK_GAUGE_M})
                s = self.run(f"road/{road_class}_v{kmh:g}", ChronoRun(spec, kmh / 3.6, duration_s=10.0, drive=self.drive,
                                                                              ground=self.road_ground,
                                                                              steer_brake=self.steer_brake))
                m = s.get("metrics", {})
                rows.append((kmh, m.get("awz_mps2"), m.get("av_mps2"), m.get("absorbed_power_w"),
                             s.get("wall_per_simulated_s")))
            power_rows = [(kmh, power, wall) for kmh, _, _, power, wall in rows]
            table[road_class] = {"rows": rows, "speed_at_6w_kmh": first_crossing(power_rows, POWER_LIMIT_W)}
        return table

    def bisect(self, family: str, block_of, bracket: tuple[float, float], tolerance_m: float) -> dict:
        """Largest obstacle size crossed at CROSSING_SPEED_KMH: check the bracket, then halve it."""
        speed = CROSSING_SPEED_KMH / 3.6
        runs = []

        def crossed(size: float) -> bool:
            spec = terrain_from_block(block_of(size))
            end = build_for_m113(spec, apron_m=0.0).obstacle.end_m
            distance = OBSTACLE_POSITION_M + PAST_OBSTACLE_M
            run = ChronoRun(spec, speed, distance_m=distance, obstacle_end_m=end, drive=self.drive)
            run.max_time_s = crossing_limit_s(distance, speed, run.run_up())
            s = self.run(f"{family}/{family}_{size:.3f}", run)
            ok = bool(s.get("crossed", False)) and s["status"] != "failed"
            runs.append((size, ok, s["status"], s.get("past_obstacle_m"), s.get("wall_per_simulated_s")))
            return ok

        lo, hi = bracket
        if not crossed(lo):
            return {"runs": runs, "largest_crossed_m": None, "note": f"{lo:g} m not crossed: bracket too high"}
        if crossed(hi):
            return {"runs": runs, "largest_crossed_m": hi, "note": f"{hi:g} m crossed: bracket too low"}
        while hi - lo > tolerance_m:
            mid = round(0.5 * (lo + hi), 3)
            lo, hi = (mid, hi) if crossed(mid) else (lo, mid)
        return {"runs": runs, "largest_crossed_m": lo, "smallest_failed_m": hi}

    def step(self, tolerance_m: float) -> dict:
        return self.bisect("step", lambda h: {"type": "wall", "height_m": h, "position_m": OBSTACLE_POSITION_M,
                                              "length_m": 40.0}, STEP_BRACKET_M, tolerance_m)

    def gap(self, tolerance_m: float) -> dict:
        return self.bisect("gap", lambda w: {"type": "trench", "width_m": w, "depth_m": 2.0,
                                             "position_m": OBSTACLE_POSITION_M, "length_m": 40.0},
                           GAP_BRACKET_M, tolerance_m)


def parse_road_speeds(items: list[str]) -> dict[str, tuple] | None:
    """``["D=10,15,20", ...]`` as {"D": (10.0, 15.0, 20.0)}; None for none given; InputError on a bad item."""
    if not items:
        return None
    table = {}
    for item in items:
        road_class, sep, speeds = item.partition("=")
        try:
            values = tuple(float(v) for v in speeds.split(","))
        except ValueError:
            values = ()
        if not sep or road_class not in "ABCDEFGH" or len(road_class) != 1 or not values or min(values) <= 0:
            raise InputError(f"--road-speeds: expected CLASS=KMH,KMH,... (an ISO 8608 class A-H, positive "
                             f"speeds), not {item!r}")
        table[road_class] = values
    return table


def first_crossing(rows, limit: float) -> float | None:
    """The speed [km/h] where a response first reaches ``limit``, linear between the bracketing speeds;
    ``rows`` (speed, value, ...) in increasing speed; None if it never does (or a value is missing)."""
    previous = None
    for row in rows:
        speed, value = row[0], row[1]
        if value is None:
            return None
        if value >= limit:
            if previous is None:
                return float(speed)
            s0, v0 = previous
            return float(s0 + (limit - v0) * (speed - s0) / (value - v0))
        previous = (speed, value)
    return None


def markdown(results: dict) -> str:
    """The tables of ``results`` as markdown."""
    def fmt(value, digits=3):
        return "-" if value is None else f"{value:.{digits}g}"

    lines = []
    if "flat" in results:
        s = results["flat"]
        loads = [v for k, v in s.items() if k.startswith("static_load_wheel")]
        lines += ["| flat, 10 m/s | value | wall s / sim s |", "|---|---|---|",
                  f"| static wheel loads: sum, error against the weight | {fmt(s.get('static_wheel_load_total_n'), 6)} N, "
                  f"{fmt(s.get('static_load_error_pct'), 2)} % (mass {fmt(s.get('vehicle_mass_kg'), 6)} kg) | |",
                  f"| static wheel loads (L1..5, R1..5) | {', '.join(f'{v:.0f}' for v in loads)} N | |",
                  f"| mean speed, error | {fmt(s.get('mean_speed_mps'), 4)} m/s, {fmt(s.get('speed_error_pct'), 2)} % | "
                  f"{fmt(s.get('wall_per_simulated_s'))} |",
                  f"| driveline power into the tracks, over the mean speed | {fmt(s.get('mean_sprocket_power_w'), 4)} W, "
                  f"{fmt(s.get('sprocket_power_over_speed_n'), 4)} N | |",
                  f"| static CoM height | {fmt(s.get('static_com_z_m'), 4)} m | |", ""]
    if "half_round" in results:
        lines += ["| half-round | target km/h | mean speed km/h | y5 m/s^2 | wall s / sim s |", "|---|---|---|---|---|"]
        for height, entry in results["half_round"].items():
            for kmh, y5, wall, *speed in entry["rows"]:   # rows of older summaries have no speed
                mean = speed[0] * 3.6 if speed and speed[0] is not None else None
                lines.append(f"| {height} m | {kmh} | {fmt(mean)} | {fmt(y5)} | {fmt(wall)} |")
            lines.append(f"| {height} m | 2.5 g speed (on the held speeds) | | {fmt(entry['speed_at_2p5g_kmh'])} km/h | |")
        lines.append("")
    if "road" in results:
        lines += ["| road | speed km/h | awz m/s^2 | av m/s^2 | absorbed power W | wall s / sim s |",
                  "|---|---|---|---|---|---|"]
        for road_class, entry in results["road"].items():
            for kmh, awz, av, power, wall in entry["rows"]:
                lines.append(f"| ISO 8608 {road_class} | {kmh} | {fmt(awz)} | {fmt(av)} | {fmt(power)} | {fmt(wall)} |")
            lines.append(f"| ISO 8608 {road_class} | 6 W speed | {fmt(entry['speed_at_6w_kmh'])} km/h | | | |")
        lines.append("")
    for family, published in (("step", 0.61), ("gap", 1.68)):
        if family in results:
            entry = results[family]
            lines += [f"| {family} at 5 km/h: size m | crossed | status | past obstacle m | wall s / sim s |",
                      "|---|---|---|---|---|"]
            lines += [f"| {size:.3f} | {ok} | {status} | {fmt(past)} | {fmt(wall)} |"
                      for size, ok, status, past, wall in entry["runs"]]
            note = f" ({entry['note']})" if "note" in entry else ""
            lines += [f"| largest crossed | {fmt(entry.get('largest_crossed_m'))} m (published {published} m){note} | | | |", ""]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, help="runs folder")
    parser.add_argument("--driver", help="the m113_driver binary (default: $CHRONO_M113_DRIVER)")
    parser.add_argument("--only", default=",".join(FAMILIES), help=f"families, comma separated ({','.join(FAMILIES)})")
    parser.add_argument("--step-s", type=float, default=5e-4, help="integration step [s] (default 5e-4)")
    parser.add_argument("--tolerance-m", type=float, default=0.04, help="bisection tolerance [m] (default 0.04)")
    parser.add_argument("--drive", choices=("chrono", "workbench"), default="chrono",
                        help="Chrono's M113 powertrain (default) or the workbench's drive law on its sprockets")
    parser.add_argument("--road-ground", choices=("boxes", "mesh"), default="boxes",
                        help="the road family's ground: collision boxes following the road (default) or the mesh")
    parser.add_argument("--steer-brake", type=float, default=0.0,
                        help="road family: brake the inner track by this x |steering| (the driver's --steer-brake; "
                        "default 0: steering by the drive alone, which let the M113 drift off the road at 20 km/h)")
    parser.add_argument("--road-speeds", action="append", default=[], metavar="CLASS=KMH,KMH,...",
                        help="road class and speeds [km/h] (repeatable; default C=20..60, D=10..40)")
    args = parser.parse_args(argv)
    families = [f.strip() for f in args.only.split(",") if f.strip()]
    unknown = [f for f in families if f not in FAMILIES]
    try:
        if unknown:
            raise InputError(f"--only: unknown families {', '.join(unknown)} (known: {', '.join(FAMILIES)})")
        road_speeds = parse_road_speeds(args.road_speeds)
        driver = find_driver(args.driver)
        drive = WorkbenchDrive.from_vehicle_file() if args.drive == "workbench" else None
    except InputError as exc:
        for problem in exc.problems:
            print(problem, file=sys.stderr)
        return EXIT_BAD_INPUT
    out = Path(args.out)
    cases = Cases(driver, out, args.step_s, drive, road_speeds, args.road_ground, args.steer_brake)
    results = {}
    for family in families:
        if family == "flat":
            results["flat"] = cases.flat()
        elif family == "half_round":
            results["half_round"] = cases.half_round()
        elif family == "road":
            results["road"] = cases.road()
        elif family == "step":
            results["step"] = cases.step(args.tolerance_m)
        else:
            results["gap"] = cases.gap(args.tolerance_m)
        (out / "cases.json").write_text(json.dumps({"results": results, "runs": cases.summaries}, indent=2) + "\n")
        (out / "cases.md").write_text(markdown(results) + "\n")
    print(markdown(results))
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
