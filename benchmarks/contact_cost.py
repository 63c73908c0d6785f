"""What contact costs: the full model's time per step on both contact paths side by side, each
family's share, and the floor (the same bodies and joints without contact).

Usage: python benchmarks/contact_cost.py [--steps 900] [--repeats 3] [--step-rate 3000] [--families]
       [--compile] [--append]

Timings run ``--steps`` steps of velocity Verlet from the built state on flat ground and on the class C
base road, in one process, the cases interleaved repeat by repeat, so both paths see the same machine.
Times are process CPU seconds (less sensitive to a second job than wall time), the median of
``--repeats``. Cases: the floor (no contact at all); the reference path (Exudyn's GeneralContact,
``solver.contact: general``); the compiled path (the vehicle's own kernel, ``contact: vehicle``) and,
on it, the force object with every family switched off (what Exudyn's user-function call and the list
conversion cost). ``--families`` adds the compiled path without each family (ground, wheels, teeth,
stops) and the reference path without each of its families (a build without a family is a cost
measurement, never a model). Prints microseconds per step, CPU seconds per simulated second, the
ratio to the floor and the real-time factor of one core; ``--compile`` also times the kernel's first
compilation in a fresh process with an empty numba cache.
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from study.config.loader import load_run_scenario  # noqa: E402
from study.config.scenario import RunScenario  # noqa: E402
from study.run.simulate import build_model  # noqa: E402
from study.vehicle.contact import ALL_FAMILIES, FAMILIES  # noqa: E402
from study.vehicle.solver import phase_settings, solver_type  # noqa: E402

from results_log import append_results  # noqa: E402

BASE = Path(__file__).resolve().parents[1] / "scenarios" / "paper" / "road_base.yaml"
#: the compiled path's families, as its kernel switches them (ground, wheels, teeth, fixed pairs)
KERNEL_FAMILIES = ("ground", "wheels", "teeth", "stops")


def time_steps(sc, steps: int, path: str, families=ALL_FAMILIES, contact: bool = True,
               kernel_off: str | None = None, all_off: bool = False) -> float:
    """Process CPU seconds for ``steps`` steps of the model built on contact ``path``."""
    sc = RunScenario.model_validate({**sc.model_dump(), "solver": {**sc.solver.model_dump(), "contact": path}})
    _, _, model = build_model(sc, families)
    if path == "general":
        model.contact.gc.isActive = contact
    else:
        on = {f: not all_off and f != kernel_off for f in KERNEL_FAMILIES}
        model.contact.set_active(on["ground"], on["wheels"], on["teeth"], on["stops"])
    settings = phase_settings(sc.solver, 0.0, steps)
    t0 = time.process_time()
    model.mbs.SolveDynamic(settings, solverType=solver_type(sc.solver))
    return time.process_time() - t0


def compile_time() -> float:
    """Wall seconds of a fresh process's first kernel evaluation with an empty numba cache (the
    compile), less the same process's import and build."""
    code = ("import time, numpy as np; from study.config.loader import load_run_scenario; "
            "from study.run.simulate import build_model; sc = load_run_scenario(%r); _, _, m = build_model(sc); "
            "n = 6 * len(m.contact.bodies); t = time.perf_counter(); m.contact.evaluate(np.zeros(n), np.zeros(n)); "
            "print(time.perf_counter() - t)") % str(BASE)
    with tempfile.TemporaryDirectory() as cache:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                             env={**os.environ, "NUMBA_CACHE_DIR": cache}, cwd=Path(__file__).resolve().parents[1])
    return float(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=900, help="steps per timing")
    ap.add_argument("--repeats", type=int, default=3, help="timings per case (median)")
    ap.add_argument("--step-rate", type=int, default=3000, help="1/h [Hz]")
    ap.add_argument("--families", action="store_true", help="also leave each family out in turn")
    ap.add_argument("--compile", action="store_true", help="also time the kernel's first compilation")
    ap.add_argument("--append", action="store_true", help="append the table to RESULTS.md")
    args = ap.parse_args(argv)
    base = load_run_scenario(BASE)
    sol = base.solver.model_copy(update={"step_size_s": 1.0 / args.step_rate})
    terrains = {"flat": {"type": "flat", "length_m": 60.0}, "class C": base.terrain.model_dump()}
    lines = [f"load average before: {os.getloadavg()}; {args.steps} steps of 1/{args.step_rate} s, median of "
             f"{args.repeats}, process CPU time",
             "", "| terrain | case | us per step | CPU s per simulated s | over the floor | real-time factor |",
             "|---|---|---|---|---|---|"]
    print("\n".join(lines), flush=True)
    for name, terrain in terrains.items():
        sc = RunScenario.model_validate({**base.model_dump(), "terrain": terrain, "solver": sol.model_dump()})
        cases = [("floor (no contact)", dict(path="general", contact=False)),
                 ("reference path (GeneralContact)", dict(path="general")),
                 ("compiled path (vehicle kernel)", dict(path="vehicle")),
                 ("compiled path, every family off (the call)", dict(path="vehicle", all_off=True))]
        if args.families:
            cases += [(f"compiled path without {f}", dict(path="vehicle", kernel_off=f)) for f in KERNEL_FAMILIES]
            cases += [(f"reference path without {f}", dict(path="general", families=ALL_FAMILIES - {f}))
                      for f in FAMILIES]
        times = {label: [] for label, _ in cases}
        for _ in range(args.repeats):   # interleaved: every case sees the same machine
            for label, kw in cases:
                times[label].append(time_steps(sc, args.steps, **kw))
        floor = None
        for label, _ in cases:
            us = 1e6 * statistics.median(times[label]) / args.steps
            floor = floor or us
            row = (f"| {name} | {label} | {us:.0f} | {us * args.step_rate / 1e6:.2f} | {us / floor:.2f} | "
                   f"{1e6 / (us * args.step_rate):.3f} |")
            lines.append(row)
            print(row, flush=True)
    if args.compile:
        lines.append(f"\nkernel's first compilation (empty numba cache): {compile_time():.1f} s wall")
        print(lines[-1])
    lines.append(f"\nload average after: {os.getloadavg()}")
    print(lines[-1])
    if args.append:
        append_results("contact_cost.py", "\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
