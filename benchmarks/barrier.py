"""Barrier test of the full model: the reference vehicle driven into an impassable wall.

Usage: python benchmarks/barrier.py [--speed 28.8] [--height 1.6] [--append]

The vehicle starts 7 m before a wall (default 1.6 m: well above the 1.28 m second stage, nothing
climbs it) at the paper's top wall speed. Prints the run's outcome and reason; for the whole vehicle
(its centre of mass, every body's momentum over the total mass: the whole-vehicle restitution) and
for the hull alone (which rebounds further while the running gear, a quarter of the mass on
compliant bushings, still moves against it): the impact speed, the rebound peak and the speed at
separation with their ratios to the impact speed (see :func:`impact`); the peak hull deceleration
(raw and 30 Hz low-passed as the shock index is); and where the kinetic energy went: the vehicle's
translational kinetic energy at impact and at separation (total mass x centre-of-mass speed^2 / 2;
the bodies' motion relative to the centre of mass left out) and the work the drive did over that
interval (tractive force ~ sprocket torques / pitch radius times speed: an estimate, slip
neglected). What is neither returned nor still stored at separation was dissipated by the contacts
and dampers.
``--append`` records the figures in RESULTS.md.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from ruamel.yaml import YAML

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from study.config.scenario import RunScenario  # noqa: E402
from study.config.vehicle import VehicleSpec  # noqa: E402
from study.metrics.shock import shock_filtered  # noqa: E402
from study.run.simulate import simulate  # noqa: E402

from results_log import append_results  # noqa: E402

REFERENCE = Path(__file__).resolve().parents[1] / "scenarios" / "vehicles" / "reference.yaml"


def impact(t: np.ndarray, v: np.ndarray) -> dict:
    """The impact in a forward-speed signal ``v`` (n,) [m/s] at times ``t`` (n,) [s].

    Onset: the last sample before the deceleration passes a tenth of its peak (within 0.3 s before
    the peak). Rebound peak: the most negative speed after it. Separation: the wall's pull ends: after
    the largest forward acceleration within as long after the rebound peak as the onset was before it
    (the unloading of a spring-damper is the shorter half of its contact), the first sample at which
    the forward acceleration is below a tenth of the peak deceleration. Exudyn's penalty contact
    F = k d + c d' has no clip at zero: while the penetration d returns to 0 the damper pulls (F < 0), so the speed peaks
    during contact above the speed the body leaves with; a coefficient of restitution is the speed at
    separation over the impact speed (``restitution``), the peak gives ``peak_ratio`` (above it).
    """
    ax = np.gradient(v, t)
    i_peak = int(np.argmin(ax))
    a_peak = float(-ax[i_peak])
    before = (t >= t[i_peak] - 0.3) & (t <= t[i_peak])
    onset = np.flatnonzero(before & (ax < -0.1 * a_peak))
    i_imp = max(int(onset[0]) - 1, 0)
    after = np.arange(len(t)) > i_imp
    i_min = int(np.flatnonzero(after)[np.argmin(v[after])])
    i_pull = i_min + int(np.argmax(ax[i_min:i_min + (i_min - i_imp) + 1]))
    released = np.flatnonzero((np.arange(len(t)) > i_pull) & (ax <= 0.1 * a_peak))
    i_sep = int(released[0]) if len(released) else len(t) - 1
    v_imp, v_min, v_sep = float(v[i_imp]), float(v[i_min]), float(v[i_sep])
    ratio = (lambda u: -u / v_imp if v_imp > 0 else float("nan"))
    return {"i_impact": i_imp, "i_separation": i_sep, "impact_speed_mps": v_imp, "impact_t_s": float(t[i_imp]),
            "rebound_peak_mps": v_min, "rebound_peak_t_s": float(t[i_min]), "peak_ratio": ratio(v_min),
            "separation_speed_mps": v_sep, "separation_t_s": float(t[i_sep]), "restitution": ratio(v_sep),
            "acceleration": ax}


def barrier_figures(ts: dict, spec: VehicleSpec) -> dict:
    """Impact/rebound figures of a barrier run's timeseries (see the module docstring): the whole
    vehicle's (centre-of-mass speed ``vehicle_speed_mps``: its restitution and kinetic energies) and,
    beside them, the hull's (``speed_mps``: its rebound and deceleration, what the crew feel)."""
    t = ts["time_s"]
    fs = 1.0 / float(np.median(np.diff(t)))
    vehicle, hull = impact(t, ts["vehicle_speed_mps"]), impact(t, ts["speed_mps"])
    ax = hull.pop("acceleration")
    vehicle.pop("acceleration")
    v_imp, v_reb = vehicle["impact_speed_mps"], vehicle["separation_speed_mps"]
    mass = spec.total_mass_kg
    force = (ts["sprocket_torque_left_nm"] + ts["sprocket_torque_right_nm"]) / spec.sprocket_pitch_radius_m
    span = slice(vehicle["i_impact"], vehicle["i_separation"] + 1)
    v = ts["vehicle_speed_mps"]
    drive_work = float(np.trapezoid(force[span] * v[span], t[span]))
    ke_imp, ke_reb = 0.5 * mass * v_imp ** 2, 0.5 * mass * v_reb ** 2
    return {**{k: val for k, val in vehicle.items() if not k.startswith("i_")},
            "hull": {k: val for k, val in hull.items() if not k.startswith("i_")},
            "peak_decel_mps2": float(-np.min(ax)), "peak_decel_30hz_mps2": float(-np.min(shock_filtered(ax, fs))),
            "ke_impact_j": ke_imp, "ke_rebound_j": ke_reb, "drive_work_j": drive_work,
            "not_returned_j": ke_imp + drive_work - ke_reb,
            "peak_hull_az_mps2": float(np.max(np.abs(ts["hull_az_mps2"]))),
            "final_x_m": float(ts["x_m"][-1])}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speed", type=float, default=28.8, help="approach speed [km/h]")
    ap.add_argument("--height", type=float, default=1.6, help="wall height [m]")
    ap.add_argument("--position", type=float, default=7.0, help="wall face x [m] (hull CoM starts at 0)")
    ap.add_argument("--append", action="store_true", help="record the figures in RESULTS.md")
    args = ap.parse_args(argv)
    vehicle = YAML(typ="safe").load(REFERENCE.read_text())
    sc = RunScenario.model_validate(dict(
        name="barrier", vehicle=vehicle, speed_kmh=args.speed, distance_m=17.0, settle_s=1.0,
        terrain={"type": "wall", "height_m": args.height, "position_m": args.position, "length_m": 40.0}))
    r = simulate(sc, progress=False)
    lines = [f"wall {args.height:g} m at {args.position:g} m, {args.speed:g} km/h, model {r.summary['model_version']}",
             f"outcome {r.outcome}: {r.reason}",
             f"wall time {r.summary['wall_time_s']:.1f} s for {r.summary['simulated_time_s']:.2f} s simulated"]
    if r.timeseries:
        f = barrier_figures(r.timeseries, sc.vehicle)
        lines += [
            *(f"{name}: impact {g['impact_speed_mps']:.2f} m/s at t = {g['impact_t_s']:.3f} s; separation "
              f"{g['separation_speed_mps']:.2f} m/s at t = {g['separation_t_s']:.3f} s: ratio {g['restitution']:.3f} "
              f"(rebound peak {g['rebound_peak_mps']:.2f} m/s at t = {g['rebound_peak_t_s']:.3f} s: {g['peak_ratio']:.3f})"
              for name, g in (("vehicle (centre of mass)", f), ("hull", f["hull"]))),
            f"peak hull deceleration {f['peak_decel_mps2']:.1f} m/s^2 (30 Hz low pass {f['peak_decel_30hz_mps2']:.1f}); "
            f"peak hull vertical {f['peak_hull_az_mps2']:.1f} m/s^2",
            f"kinetic energy at impact {f['ke_impact_j'] / 1e3:.0f} kJ, at separation {f['ke_rebound_j'] / 1e3:.0f} kJ "
            f"({f['ke_rebound_j'] / f['ke_impact_j']:.1%}); drive work over the impact {f['drive_work_j'] / 1e3:.0f} kJ; "
            f"dissipated or still stored {f['not_returned_j'] / 1e3:.0f} kJ",
            f"hull CoM ends at x = {f['final_x_m']:.2f} m"]
    print("\n".join(lines))
    if args.append:
        append_results("barrier.py", "\n".join(f"- {line}" for line in lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
