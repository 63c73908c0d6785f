"""``run-study passability VEHICLE [--verify] [--json]``: geometric trench and wall limits [m].

Without ``--verify`` only the formulas (instant). With ``--verify`` each limit is bracketed by
simulations of the full model at 6 km/h (bisection on trench width and on wall height down to
``--tolerance-m``, 0.05 m by default): several minutes per simulation, on ground of the ``--friction``
given, at the solver step ``--step-s`` (a vehicle with stiffer elements than the reference vehicle's
needs a smaller one: the M113 runs at 1/12000 s).
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile

from study.config.loader import load_vehicle
from study.config.solver import SolverSettings
from study.config.vehicle import MAX_FRICTION
from study.shared.errors import InputError, Problem
from study.shared.files import check_output_file, write_text

VERIFY_SPEED_KMH = 6.0
#: Crossing layout of the verification runs [m]: obstacle 7 m ahead, 17 m driven, 40 m of road.
OBSTACLE_AT_M, DRIVE_M, ROAD_M = 7.0, 17.0, 40.0
#: Least shoe/ground friction of the formulas [-] (wet ice is about 0.02; at 1e-47 the wall formula's
#: root finding fails in underflow).
MIN_FRICTION = 0.01
#: Narrowest and widest bracket --tolerance-m may ask for [m]: each halving of the 0.6 m starting
#: bracket is one simulation of minutes (1 mm: ten of them).
MIN_TOLERANCE_M, MAX_TOLERANCE_M = 0.001, 1.0
#: Longest --step-s [s], the solver block's own bound (study.config.solver.SolverSettings.step_size_s)
MAX_STEP_S = 2e-3


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("vehicle", metavar="VEHICLE", help="vehicle YAML file")
    parser.add_argument("--verify", action="store_true",
                        help="bracket both limits by simulation at 6 km/h (slow: minutes per run)")
    parser.add_argument("--tolerance-m", type=float, default=0.05, help="bracket width of --verify [m]")
    parser.add_argument("--friction", type=float, default=0.9, help="shoe/ground friction coefficient [-]")
    parser.add_argument("--step-s", type=float, default=SolverSettings.model_fields["step_size_s"].default,
                        help="solver step of --verify's runs [s] (default 1/3000; the M113 needs 1/12000)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--out", metavar="FILE", help="also write the JSON to FILE (e.g. STUDY_DIR/passability.json)")


def run(args: argparse.Namespace) -> int:
    from study.answers.passability import passability

    if not MIN_TOLERANCE_M <= args.tolerance_m <= MAX_TOLERANCE_M:  # NaN fails too
        raise InputError(Problem("--tolerance-m", 0, 0, "tolerance_m",
                                 f"must be at least {MIN_TOLERANCE_M:g} m and at most {MAX_TOLERANCE_M:g} m "
                                 f"(got {args.tolerance_m})"))
    if not MIN_FRICTION <= args.friction <= MAX_FRICTION:
        raise InputError(Problem("--friction", 0, 0, "friction",
                                 f"must be at least {MIN_FRICTION:g} and at most {MAX_FRICTION:g} (got {args.friction})"))
    if not 0 < args.step_s <= MAX_STEP_S:  # NaN fails too
        raise InputError(Problem("--step-s", 0, 0, "step_s",
                                 f"must be greater than 0 and at most {MAX_STEP_S:g} s (got {args.step_s})"))
    if args.out:
        check_output_file(args.out)
    spec = load_vehicle(args.vehicle)
    result = passability(spec, args.friction)
    if args.verify:
        result["trench"]["verification"], result["wall"]["verification"] = _verify(
            spec, result, args.tolerance_m, args.friction, args.step_s)
        for kind in ("trench", "wall"):
            v = result[kind]["verification"]
            result[kind]["simulated_limit_m"] = v["passed_m"] if v["status"] == "bracketed" else None
    text = json.dumps(result, indent=1, allow_nan=False)
    if args.out:
        write_text(args.out, text)
    if args.json:
        print(text)
    else:
        _print_table(result)
    return 0


def _verify(spec, result, tolerance_m, friction, step_s):
    from study.config.scenario import RunScenario
    from study.answers.passability import verify_limit
    from study.run.simulate import simulate

    log = lambda m: print(m, file=sys.stderr)  # noqa: E731
    with tempfile.TemporaryDirectory(prefix="passability-settled-") as settled:  # the runs share one settled state
        def passes(terrain):
            scenario = RunScenario(vehicle=spec, terrain={**terrain, "friction_static": friction},
                                   speed_kmh=VERIFY_SPEED_KMH, distance_m=DRIVE_M, name="passability",
                                   solver={"step_size_s": step_s})
            return simulate(scenario, settled_dir=settled).outcome == "completed"

        static = result["trench"]["static_method_m"]
        log(f"trench, static method {static:.2f} m: bracketing by simulation at {VERIFY_SPEED_KMH} km/h")
        trench = verify_limit(lambda w: passes({"type": "trench", "width_m": w, "position_m": OBSTACLE_AT_M,
                                                "length_m": ROAD_M}),
                              static - 0.3, static + 0.3, tolerance_m, log=log)
        s1, s2 = result["wall"]["stage1_m"], result["wall"]["stage2_m"]
        log(f"wall, stages {s1:.2f} / {s2:.2f} m: bracketing by simulation")
        wall = verify_limit(lambda h: passes({"type": "wall", "height_m": h, "position_m": OBSTACLE_AT_M,
                                              "length_m": ROAD_M}),
                            max(0.1, min(s1, s2) - 0.3), max(s1, s2) + 0.2, tolerance_m, log=log)
    return trench, wall


def _print_table(result: dict) -> None:
    v = result["vehicle"]
    print(f"vehicle {v['name']}: {v['total_mass_kg'] / 1000:.1f} t")
    print(f"  CoM to sprocket axle {v['com_to_sprocket_m']:.3f} m, to idler axle {v['com_to_idler_m']:.3f} m, "
          f"CoM height {v['com_height_m']:.3f} m, idler axle height {v['idler_axle_height_m']:.3f} m, "
          f"sprocket axle height {v['sprocket_axle_height_m']:.3f} m; {v['front_wheel']} in front")
    t, w = result["trench"], result["wall"]
    print(f"trench: static method {t['static_method_m']:.2f} m, Kuhner stand-in {t['kuhner_m']:.2f} m"
          + (f", simulated {t['simulated_limit_m']:.2f} m" if t["simulated_limit_m"] is not None else ""))
    print(f"wall:   stage 1 {w['stage1_m']:.2f} m (bound {w['stage1_bound_m']:.2f} m), stage 2 {w['stage2_m']:.2f} m"
          + (f", simulated {w['simulated_limit_m']:.2f} m" if w["simulated_limit_m"] is not None else ""))
    for name, text in result["formulas"].items():
        print(f"  {name}: {text}")
