"""Drop test: the reference vehicle released level from 0.3 m onto flat pavement, beside the bounce
damping its suspension gives in free decay.

Usage: python benchmarks/drop_test.py [--height 0.3] [--contact vehicle|general] [--vehicle FILE] [--append]

Prints the hull's vertical impact and rebound speeds and their ratio against what a linear oscillator
at the bounce damping ratio of the free-decay run returns (exp(-zeta pi / sqrt(1 - zeta^2))): the
contacts add no bounce of their own when the ratio is at most that + 0.1; the time until the hull's
vertical speed stays below 0.05 m/s (aim: within 2 s); and how many of the bottom run's shoes leave
the ground after the first second. ``--append`` records the figures in RESULTS.md.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ruamel.yaml import YAML

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from study.config.solver import SolverSettings  # noqa: E402
from study.config.vehicle import VehicleSpec  # noqa: E402
from study.vehicle.free_decay import REST_SPEED_MPS, drop_test, free_decay, oscillator_restitution  # noqa: E402

from results_log import append_results  # noqa: E402

REFERENCE = Path(__file__).resolve().parents[1] / "scenarios" / "vehicles" / "reference.yaml"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--height", type=float, default=0.3, help="drop height [m]")
    ap.add_argument("--contact", default="vehicle", choices=("vehicle", "general"), help="contact path")
    ap.add_argument("--vehicle", type=Path, default=REFERENCE, help="vehicle file (default: the reference vehicle)")
    ap.add_argument("--append", action="store_true", help="append the figures to RESULTS.md")
    args = ap.parse_args(argv)
    spec = VehicleSpec.model_validate(YAML(typ="safe").load(args.vehicle.read_text()))
    sol = SolverSettings(contact=args.contact)
    t0 = time.perf_counter()
    decay = free_decay(spec, "bounce", settle_s=1.0, duration_s=3.0, solver=sol)
    drop = drop_test(spec, height_m=args.height, solver=sol)
    bound = oscillator_restitution(decay["damping_ratio"])
    lines = [f"- contact path {args.contact}; free decay (bounce): {decay['frequency_hz']:.2f} Hz, damping ratio "
             f"{decay['damping_ratio']:.3f}: an oscillator returns {bound:.3f} of its impact speed",
             f"- drop from {args.height:g} m: hull impact {drop['impact_mps']:.2f} m/s down, rebound "
             f"{drop['rebound_mps']:.2f} m/s up: ratio {drop['rebound_ratio']:.3f} (at most {bound + 0.1:.3f}: "
             f"{'met' if drop['rebound_ratio'] <= bound + 0.1 else 'NOT met'})",
             f"- at rest (vertical speed below {REST_SPEED_MPS:g} m/s for good) after "
             + (f"{drop['rest_s']:.2f} s" if drop["rest_s"] is not None else "never (within the record)")
             + f"; bottom-run shoes off the ground after the first second: at most {drop['lifted_shoes']} of "
             f"{drop['bottom_shoes']}",
             f"- wall time {time.perf_counter() - t0:.0f} s for both runs"]
    print("\n".join(lines))
    if args.append:
        append_results("drop_test.py", "\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
