"""Bump-stop chatter: every driving step's bump-stop forces of the obstacle runs that load the stops.

Usage: python benchmarks/stop_chatter.py [--jobs 2] [--append]

The reference vehicle, obstacle face 7 m ahead (and half a shoe pitch further for the 0.8 m wall),
17 m to drive at the scenario's default step. An observer (:func:`study.run.simulate.simulate`'s
``observer``) reads, at the start of every step, each bump-stop pair's overlap and the rate at which
it closes, and its normal force (the compiled kernel's own :func:`~study.vehicle.contact_kernel.pair_contacts`
on that pair alone). Per run it prints the steps a stop was pressed, the largest stop force, and two
counts of a chatter at the step rate (which no stop's physics has: a wheel bouncing on its stop
takes many steps per bounce):

- on-off-on: a step with no force between two with more than 50 kN, the spheres still overlapping;
- zig-zags: the closing rate changing direction at each of three pressed steps by more than 0.2 m/s.

Model 0.6.1's stop (its spheres in the arm pivot's plane, its damping capped against 1,404 kg)
went on and off at every step at the 0.8 m wall; model 0.7.0 should count none.
"""
from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
from ruamel.yaml import YAML

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from results_log import append_results  # noqa: E402

REFERENCE = Path(__file__).resolve().parents[1] / "scenarios" / "vehicles" / "reference.yaml"
HALF_PITCH_M = 0.0668
#: (label, wall height [m], face position [m], speed [km/h])
CASES = [("wall 0.8 m, 14.4 km/h, face at 7 m", 0.8, 7.0, 14.4),
         (f"wall 0.8 m, 14.4 km/h, face at {7.0 + HALF_PITCH_M:g} m", 0.8, 7.0 + HALF_PITCH_M, 14.4),
         ("wall 0.4 m, 28.8 km/h", 0.4, 7.0, 28.8),
         ("wall 0.6 m, 28.8 km/h", 0.6, 7.0, 28.8)]
ON_N, ZIGZAG_MPS = 50e3, 0.2


class StopRecorder:
    """The observer: per step and bump-stop pair, (overlap [m], closing rate [m/s], normal force [N])."""

    def __init__(self):
        self.rows: list[np.ndarray] = []

    def __call__(self, t_drive_s: float, model) -> None:
        from study.vehicle import contact_kernel as ck

        c = model.contact
        a, w = c.arrays, c.work
        stops = [p for p, law in enumerate(a["pair_law"]) if c.law_names[law] == "bump stop"]
        row = np.zeros((len(stops), 3))
        f, stats = np.zeros_like(c.f), np.zeros_like(c.stats)
        for k, p in enumerate(stops):
            i, j = a["pairs"][p]
            pa = w["pos"][a["sphere_body"][i]] + w["rot"][a["sphere_body"][i]] @ a["sphere_local"][i]
            pb = w["pos"][a["sphere_body"][j]] + w["rot"][a["sphere_body"][j]] @ a["sphere_local"][j]
            d = pa - pb
            n = d / np.linalg.norm(d)
            va = w["vel"][a["sphere_body"][i]] + np.cross(w["omega"][a["sphere_body"][i]], pa - w["pos"][a["sphere_body"][i]])
            vb = w["vel"][a["sphere_body"][j]] + np.cross(w["omega"][a["sphere_body"][j]], pa - w["pos"][a["sphere_body"][j]])
            stats[:] = 0.0
            ck.pair_contacts(f, stats, a["pairs"][p:p + 1], a["pair_law"][p:p + 1], a["sphere_body"], a["sphere_local"],
                             a["sphere_radius"], a["laws"], a["v_reg"], a["inv_mass"], a["inv_inertia"], a["cap_per_kg"],
                             w["pos"], w["rot"], w["vel"], w["omega"])
            row[k] = (a["sphere_radius"][i] + a["sphere_radius"][j] - np.linalg.norm(d), -float((va - vb) @ n),
                      stats[a["pair_law"][p]])
        self.rows.append(row)


def chatter_counts(rows: np.ndarray) -> dict:
    """``rows`` (steps, stops, 3): pressed steps, largest force [N], on-off-on and zig-zag counts."""
    depth, rate, force = rows[..., 0], rows[..., 1], rows[..., 2]
    pressed = depth > 0
    on_off_on = (force[:-2] > ON_N) & (force[1:-1] == 0.0) & pressed[1:-1] & (force[2:] > ON_N)
    jump = np.diff(rate, axis=0)
    zigzag = (pressed[:-2] & pressed[1:-1] & pressed[2:] & (jump[:-1] * jump[1:] < 0)
              & (np.abs(jump[:-1]) > ZIGZAG_MPS) & (np.abs(jump[1:]) > ZIGZAG_MPS))
    return {"pressed_steps": int(pressed.any(axis=1).sum()), "max_force_n": float(force.max()),
            "on_off_on": int(on_off_on.sum()), "zigzags": int(zigzag.sum())}


def run_case(case) -> dict:
    from study.config.scenario import RunScenario
    from study.metrics.indices import ResponseSettings, compute_responses
    from study.run.simulate import simulate

    label, height, position, speed = case
    vehicle = YAML(typ="safe").load(REFERENCE.read_text())
    sc = RunScenario.model_validate({"vehicle": vehicle, "speed_kmh": speed, "distance_m": 17.0, "settle_s": 1.0,
                                     "terrain": {"type": "wall", "height_m": height, "position_m": position,
                                                 "length_m": 40.0}})
    recorder = StopRecorder()
    r = simulate(sc, observer=recorder)
    y5 = compute_responses(r.timeseries, ResponseSettings(start_s=0.0))["y5_shock_peak_mps2"] if r.timeseries else float("nan")
    counts = chatter_counts(np.array(recorder.rows)) if recorder.rows else {}
    return {"label": label, "outcome": r.outcome, "y5": y5, **counts}


def main(argv=None) -> int:
    from study import MODEL_VERSION

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time")
    ap.add_argument("--append", action="store_true", help="record the table in RESULTS.md")
    args = ap.parse_args(argv)
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(run_case, CASES))
    lines = [f"Model {MODEL_VERSION}, {args.jobs} runs at a time", "",
             "| case | outcome | y5 driver [m/s^2] | steps a stop is pressed | largest stop force [kN] | on-off-on | zig-zags |",
             "|---|---|---|---|---|---|---|"]
    for r in results:
        lines.append(f"| {r['label']} | {r['outcome']} | {r['y5']:.1f} | {r.get('pressed_steps', 0)} | "
                     f"{r.get('max_force_n', 0.0) / 1e3:.0f} | {r.get('on_off_on', 0)} | {r.get('zigzags', 0)} |")
    print("\n".join(lines))
    if args.append:
        append_results("stop_chatter.py", "\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
