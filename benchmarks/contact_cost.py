"""What each contact family costs: the full model's time per step with every family, without each
one, without GeneralContact's sphere/sphere search, and without contact at all (the floor: the same
bodies and joints).

Usage: python benchmarks/contact_cost.py [--steps 900] [--repeats 3] [--step-rate 3000]

Exudyn's own timers are not compiled into the released wheels (its CPU-time statistics print "not
measured"), so each family's share is measured by leaving it out of the build (study.vehicle.contact
FAMILIES) and timing ``--steps`` steps of velocity Verlet from the built state on flat ground and on
the class C base road. A build without a family is a cost measurement, never a model: the vehicle
without pads falls through the track. Times are process CPU seconds (less sensitive to a second job
on the machine than wall time), the median of ``--repeats``; prints per case microseconds per step,
CPU seconds per simulated second and the ratio to the floor, and the machine load.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from study.config.loader import load_run_scenario  # noqa: E402
from study.config.scenario import RunScenario  # noqa: E402
from study.run.simulate import build_model  # noqa: E402
from study.vehicle.contact import ALL_FAMILIES, FAMILIES  # noqa: E402
from study.vehicle.solver import phase_settings, solver_type  # noqa: E402

BASE = Path(__file__).resolve().parents[1] / "scenarios" / "paper" / "road_base.yaml"


def time_steps(sc, families, steps: int, contact: bool = True, sphere_sphere: bool = True) -> float:
    """Process CPU seconds for ``steps`` steps of the model built with ``families``; ``sphere_sphere``
    False switches off GeneralContact's sphere/sphere search (pins on teeth and the bump stops go with it)."""
    _, _, model = build_model(sc, families)
    model.contact.isActive = contact
    model.contact.sphereSphereContact = sphere_sphere
    settings = phase_settings(sc.solver, 0.0, steps)
    t0 = time.process_time()
    model.mbs.SolveDynamic(settings, solverType=solver_type(sc.solver))
    return time.process_time() - t0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=900, help="steps per timing")
    ap.add_argument("--repeats", type=int, default=3, help="timings per case (median)")
    ap.add_argument("--step-rate", type=int, default=3000, help="1/h [Hz]")
    args = ap.parse_args(argv)
    base = load_run_scenario(BASE)
    sol = base.solver.model_copy(update={"step_size_s": 1.0 / args.step_rate})
    terrains = {"flat": {"type": "flat", "length_m": 60.0}, "class C": base.terrain.model_dump()}
    print(f"load average before: {os.getloadavg()}; {args.steps} steps of 1/{args.step_rate} s, median of {args.repeats}")
    print("| terrain | case | us per step | CPU s per simulated s | over the floor |")
    print("|---|---|---|---|---|")
    for name, terrain in terrains.items():
        sc = RunScenario.model_validate({**base.model_dump(), "terrain": terrain, "solver": sol.model_dump()})
        cases = [("floor (no contact)", ALL_FAMILIES, False, True), ("all families", ALL_FAMILIES, True, True)]
        cases += [(f"without {f}", ALL_FAMILIES - {f}, True, True) for f in FAMILIES]
        cases += [("without the sphere/sphere search", ALL_FAMILIES, True, False)]
        floor = None
        for label, families, contact, sphere_sphere in cases:
            cpu = statistics.median(time_steps(sc, families, args.steps, contact, sphere_sphere)
                                    for _ in range(args.repeats))
            us = 1e6 * cpu / args.steps
            floor = floor or us
            print(f"| {name} | {label} | {us:.0f} | {us * args.step_rate / 1e6:.2f} | {us / floor:.2f} |", flush=True)
    print(f"load average after: {os.getloadavg()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
