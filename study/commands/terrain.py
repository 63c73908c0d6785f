"""``run-study terrain SCENARIO --out DIR``: the road of a run scenario, as files.

Writes ``DIR/profile.csv`` (x_m,z_left_m,z_right_m on the uniform profile grid), ``DIR/nodes.csv``
(id,x_m,y_m,z_m) and ``DIR/triangles.csv`` (id,n1,n2,n3,nx,ny,nz,friction) of the pavement mesh
(0-based ids), and ``DIR/profile.png``. The mesh step defaults to half the vehicle's shoe pitch.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from study.config.loader import load_run_scenario
from study.shared.errors import EXIT_OK, InputError, Problem
from study.shared.files import check_output_dir
from study.terrain.build import Terrain, build_terrain


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", metavar="SCENARIO", help="run scenario YAML (kind: run)")
    parser.add_argument("--out", required=True, metavar="DIR", help="output folder")
    parser.add_argument("--max-dx-m", type=float, metavar="M",
                        help="longest mesh step along the road [m]; default: half the vehicle's shoe pitch")
    parser.add_argument("--road-width-m", type=float, default=5.0, metavar="M",
                        help="width of the meshed road, centred on the vehicle's path [m] (default 5)")


#: Bounds of the mesh options [m]: a step below 1 mm or a road wider than 100 m is a typing error.
MIN_DX_M, MAX_DX_M, MAX_ROAD_WIDTH_M = 1e-3, 10.0, 100.0


def run(args: argparse.Namespace) -> int:
    if args.max_dx_m is not None and not MIN_DX_M <= args.max_dx_m <= MAX_DX_M:  # NaN fails too
        raise InputError(Problem("--max-dx-m", 0, 0, "max_dx_m",
                                 f"must be between {MIN_DX_M:g} and {MAX_DX_M:g} m (got {args.max_dx_m})"))
    if not 0 < args.road_width_m <= MAX_ROAD_WIDTH_M:
        raise InputError(Problem("--road-width-m", 0, 0, "road_width_m",
                                 f"must be above 0 and at most {MAX_ROAD_WIDTH_M:g} m (got {args.road_width_m})"))
    out = check_output_dir(args.out)
    scenario = load_run_scenario(args.scenario)
    max_dx_m = args.max_dx_m if args.max_dx_m is not None else scenario.vehicle.track.pitch_m / 2
    try:
        terrain = build_terrain(scenario.terrain, max_dx_m=max_dx_m, road_width_m=args.road_width_m)
    except ValueError as exc:
        raise InputError(Problem(args.scenario, 0, 0, "terrain", str(exc))) from None
    terrain.write_profile_csv(out / "profile.csv")
    terrain.mesh.write_csv(out)
    plot_profile(terrain, out / "profile.png", title=f"{scenario.name}: {scenario.terrain.type}")
    mesh = terrain.mesh
    print(f"{scenario.name}: {scenario.terrain.type} road, {terrain.length_m:g} m, "
          f"{len(mesh.points)} nodes, {len(mesh.triangles)} triangles (step <= {max_dx_m:.4g} m)")
    if terrain.obstacle is not None:
        print(f"  obstacle: {terrain.obstacle.kind} at {terrain.obstacle.position_m:g} m, {terrain.obstacle.size}")
    print(f"  written: {', '.join(str(out / n) for n in ('profile.csv', 'nodes.csv', 'triangles.csv', 'profile.png'))}")
    return EXIT_OK


def plot_profile(terrain: Terrain, path: Path, title: str = "") -> None:
    """Save a figure of the left and right profiles (whole road, and a close-up of the obstacle or of
    the start of the rough road)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (whole, close) = plt.subplots(2, 1, figsize=(10, 6), constrained_layout=True)
    if terrain.obstacle is not None:
        window = (terrain.obstacle.position_m - 3.0, max(terrain.obstacle.end_m, terrain.obstacle.position_m) + 3.0)
    else:
        window = (0.0, min(terrain.length_m, 40.0))
    tracks_differ = not np.array_equal(terrain.z_left_m, terrain.z_right_m)
    for axes in (whole, close):
        axes.plot(terrain.x_m, terrain.z_left_m, lw=0.8, label="left track" if tracks_differ else "both tracks")
        if tracks_differ:
            axes.plot(terrain.x_m, terrain.z_right_m, lw=0.8, label="right track")
        axes.set_xlabel("x [m]")
        axes.set_ylabel("z [m]")
        axes.grid(True, lw=0.3)
    surface = terrain.surface
    in_window = (surface.x_m >= window[0]) & (surface.x_m <= window[1])
    close.plot(surface.x_m[in_window], surface.z_m[in_window, np.argmax(surface.y_m >= 0)], "k.-", ms=2,
               lw=0.4, label="mesh stations at y = 0")
    close.set_xlim(*window)
    whole.set_title(title)
    whole.legend(loc="best", fontsize="small")
    close.legend(loc="best", fontsize="small")
    fig.savefig(path, dpi=120)
    plt.close(fig)
