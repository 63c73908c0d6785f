"""Export one of the workbench's roads as a Wavefront OBJ mesh that Chrono::Vehicle's RigidTerrain loads.

The road is built by the workbench itself (``study.terrain.build.build_terrain``) from a terrain block:
the ``terrain:`` of a run scenario file (``kind: run``), optionally changed with ``--set
terrain.FIELD=VALUE``, or a terrain block given as JSON. So both engines drive on the same surface,
vertex for vertex.

Frames: the workbench's road has x forward along the road, y to the left, z up (metres); Chrono's
ISO vehicle frame has the same axes (x forward, y left, z up), so the OBJ holds the workbench's
coordinates unchanged and the terrain patch is placed at the identity frame. The M113 drives along
+x on y = 0. Faces are listed counter-clockwise seen from outside the ground, so their normals point
up on the road surface (and toward the open side on a wall or trench face).

    python benchmarks/chrono_m113/export_terrain.py scenarios/checks/wall_0p9_6kmh.yaml --out ground.obj \
        --set terrain.height_m=0.6 --apron-m 30

``--boxes FILE.csv`` also writes the same road as collision boxes (:func:`ground_boxes`), the driver's
``--terrain boxes:FILE.csv``: Chrono's M113 fell through the class D road's mesh at 20 km/h, and a box
ground it cannot tunnel through stands for any road without vertical faces.

Exit codes: 0 written, 2 bad input (a message naming the file and field).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np
from pydantic import TypeAdapter, ValidationError

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from study.config.loader import load_run_file, set_dotted  # noqa: E402
from study.config.terrain import TerrainSpec  # noqa: E402
from study.shared.errors import EXIT_BAD_INPUT, EXIT_OK, InputError, Problem  # noqa: E402
from study.terrain.build import Terrain, build_terrain  # noqa: E402

#: Mesh step along the road [m]: half the M113's shoe pitch (0.154 m), as the workbench meshes for its vehicles.
M113_MAX_DX_M = 0.077
#: Road width [m]: the M113's track gauge is 2.159 m and a shoe 0.38 m wide, so 6 m leaves 1.7 m each side.
M113_ROAD_WIDTH_M = 6.0
#: Flat ground behind x = 0 [m], where the Chrono vehicle settles and gets up to speed.
DEFAULT_APRON_M = 30.0
#: Box ground (:func:`ground_boxes`): the widest row of boxes across a part of the road that varies across
#: [m] (the plane of a box leaves the twist of the road's quad: at most |change of cross slope| x width / 4,
#: 0.7 mm on the class D road at 0.6 m); the boxes' thickness below their top face [m], seventeen times the
#: 0.03 m shoe pad, so that no pad reaches a box's bottom; their overlap at each end [m], which closes the
#: seams (at a crest a box's end stands above its neighbour by the overlap times the change of slope,
#: under 0.1 mm on the class D road); flat ground beyond the road's end [m].
BOX_MAX_ROW_WIDTH_M = 0.6
BOX_THICKNESS_M = 0.5
BOX_OVERLAP_M = 0.001
BOX_BEYOND_M = 20.0
#: Header of the box file the driver reads (m113_driver.cpp, --terrain boxes:FILE).
BOX_COLUMNS = ("x_m", "y_m", "z_m", "length_m", "width_m", "thickness_m", "pitch_rad", "roll_rad")

_TERRAIN = TypeAdapter(TerrainSpec)


def parse_value(text: str):
    """A --set value: JSON if it parses (numbers, true/false, quoted strings), else the plain text."""
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def terrain_from_run_file(path: str | Path, overrides: dict[str, object] | None = None):
    """The terrain spec of run scenario ``path``, with dotted ``terrain.FIELD`` overrides applied."""
    run_file, doc = load_run_file(path)
    block = {"terrain": run_file.terrain.model_dump()}
    for dotted, value in (overrides or {}).items():
        if not dotted.startswith("terrain."):
            raise InputError(Problem(str(path), 0, 0, dotted, "only terrain.FIELD can be set here"))
        set_dotted(block, dotted, value)
    return terrain_from_block(block["terrain"], str(path))


def terrain_from_block(block: dict, source: str = "<terrain>"):
    """Validate a terrain block (a dict like a scenario's ``terrain:``); InputError naming each bad field."""
    try:
        return _TERRAIN.validate_python(block)
    except ValidationError as exc:
        raise InputError([Problem(source, 0, 0, "terrain." + ".".join(str(p) for p in err["loc"]), err["msg"])
                          for err in exc.errors()]) from None


def build_for_m113(spec, apron_m: float = DEFAULT_APRON_M, max_dx_m: float = M113_MAX_DX_M,
                   road_width_m: float = M113_ROAD_WIDTH_M) -> Terrain:
    """The workbench's road ``spec`` meshed for the M113, with ``apron_m`` of flat ground behind x = 0."""
    try:
        return build_terrain(spec, max_dx_m=max_dx_m, road_width_m=road_width_m, rear_apron_m=apron_m)
    except ValueError as exc:
        raise InputError(Problem("<terrain>", 0, 0, "terrain", str(exc))) from None


def write_obj(terrain: Terrain, path: str | Path) -> tuple[int, int]:
    """Write the pavement mesh of ``terrain`` as OBJ (``v x y z`` lines, 1-based ``f a b c`` lines);
    returns (vertices, triangles)."""
    mesh = terrain.mesh
    lines = [f"# workbench road: {terrain.length_m:g} m, width {terrain.road_width_m:g} m; x forward, y left, z up [m]"]
    lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in mesh.points]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in mesh.triangles]
    Path(path).write_text("\n".join(lines) + "\n")
    return len(mesh.points), len(mesh.triangles)


def box_rows(terrain: Terrain, max_row_width_m: float = BOX_MAX_ROW_WIDTH_M) -> list[tuple[float, float]]:
    """The box ground's rows across the road, (y_low, y_high) [m]: the strips between the columns of the
    workbench's mesh (its edges at +-road_width/2, the centre line and the track centre lines), the whole
    width of the mesh, since Chrono's path follower lets the M113 wander up to 1.1 m off y = 0 on this
    road; a strip where the road varies across split evenly into rows no wider than ``max_row_width_m``."""
    rows, y, z = [], terrain.surface.y_m, terrain.surface.z_m
    for c in range(len(y) - 1):
        y_lo, y_hi = y[c], y[c + 1]
        varies = bool(np.any(z[:, c] != z[:, c + 1]))
        pieces = math.ceil((y_hi - y_lo) / max_row_width_m - 1e-9) if varies else 1
        edges = np.linspace(y_lo, y_hi, pieces + 1)
        rows += list(zip(edges[:-1], edges[1:]))
    return [(float(a), float(b)) for a, b in rows]


def ground_boxes(terrain: Terrain, max_row_width_m: float = BOX_MAX_ROW_WIDTH_M, thickness_m: float = BOX_THICKNESS_M,
                 overlap_m: float = BOX_OVERLAP_M, beyond_m: float = BOX_BEYOND_M) -> np.ndarray:
    """The road ``terrain`` as collision boxes, (N, 8) in the columns BOX_COLUMNS (box centre, edge lengths
    along its own axes, orientation Ry(pitch) Rx(roll); metres, radians).

    Per row of :func:`box_rows` and per interval between two of the mesh's stations (0.077 m on the M113's
    mesh, half a shoe pitch) one box whose top face is the plane through the road's heights on the row's
    centre line at both stations (``terrain.height``, the workbench's own surface), tilted across to the
    mean of the row's cross slopes (edge to edge) at the two stations, ``thickness_m`` deep below it,
    ``overlap_m`` longer at each end. Where the road is the same across a row (outside the tracks, or
    everywhere on an obstacle road) the top is the road exactly; where it varies across it leaves the
    quad's twist. Runs of level intervals (the apron behind x = 0, the lead-in) merge into one box; each row
    goes on ``beyond_m`` past the road's end, level at its last heights. A road with vertical faces (a
    step, a trench) is refused: the driver's primitives stand for those."""
    if terrain.faces:
        raise InputError(Problem("<terrain>", 0, 0, "terrain", "a road with vertical faces has no box ground: "
                                 "use the primitives or the mesh"))
    x = np.asarray(terrain.surface.x_m, dtype=float)
    if beyond_m > 0:
        x = np.append(x, x[-1] + beyond_m)    # terrain.height holds the last station's heights beyond it
    boxes = []
    for y_lo, y_hi in box_rows(terrain, max_row_width_m):
        yc, w = 0.5 * (y_lo + y_hi), y_hi - y_lo
        z_lo, z_hi = terrain.height(x, y_lo), terrain.height(x, y_hi)
        z = 0.5 * (z_lo + z_hi)                            # the row's centre line: the road is linear across it
        edge_slope = (z_hi - z_lo) / w
        cross = 0.5 * (edge_slope[:-1] + edge_slope[1:])
        slope = np.diff(z) / np.diff(x)
        start = 0
        for k in range(len(slope)):
            # a run of level intervals at one height and cross slope (the apron, the lead-in) is one box
            if (k + 1 < len(slope) and slope[k] == 0 and slope[k + 1] == 0 and cross[k + 1] == cross[k]):
                continue
            boxes.append(_box(x[start], x[k + 1], z[start], z[k + 1], yc, w, cross[k], thickness_m, overlap_m))
            start = k + 1
    return np.array(boxes)


def _box(x0: float, x1: float, z0: float, z1: float, yc: float, width_m: float, cross_slope: float,
         thickness_m: float, overlap_m: float) -> tuple:
    """A box whose top face is the plane through (x0, yc, z0), (x1, yc, z1) with cross slope dz/dy =
    ``cross_slope``: (centre, lengths, pitch, roll) as one BOX_COLUMNS row."""
    zx, zy = (z1 - z0) / (x1 - x0), cross_slope
    pitch = -math.atan(zx)                          # Ry(pitch) takes the box's x axis to (1, 0, zx) / |.|
    roll = math.atan2(zy, math.sqrt(1 + zx * zx))   # then Rx(roll): its z axis is the plane's normal
    norm = math.sqrt(1 + zx * zx + zy * zy)
    normal = np.array([-zx, -zy, 1.0]) / norm
    top = np.array([0.5 * (x0 + x1), yc, 0.5 * (z0 + z1)])
    centre = top - 0.5 * thickness_m * normal
    length = math.hypot(x1 - x0, z1 - z0) + 2 * overlap_m
    width = width_m / math.cos(roll)                # the box's y axis leans by the roll: its span in y stays width_m
    return (*centre, length, width, thickness_m, pitch, roll)


def write_boxes(terrain: Terrain, path: str | Path, **options) -> int:
    """Write :func:`ground_boxes` of ``terrain`` as the driver's box CSV; returns the number of boxes."""
    boxes = ground_boxes(terrain, **options)
    np.savetxt(Path(path), boxes, delimiter=",", header=",".join(BOX_COLUMNS), comments="", fmt="%.10g")
    return len(boxes)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("scenario", nargs="?", help="run scenario YAML (kind: run) whose terrain block is exported")
    source.add_argument("--terrain-json", help="a terrain block as JSON instead of a scenario file")
    parser.add_argument("--out", required=True, help="OBJ file to write")
    parser.add_argument("--boxes", help="also write the road as the driver's collision boxes (CSV)")
    parser.add_argument("--set", action="append", default=[], metavar="terrain.FIELD=VALUE",
                        help="change a field of the scenario's terrain block (repeatable)")
    parser.add_argument("--apron-m", type=float, default=DEFAULT_APRON_M,
                        help=f"flat ground meshed behind x = 0 [m] (default {DEFAULT_APRON_M:g})")
    parser.add_argument("--max-dx-m", type=float, default=M113_MAX_DX_M,
                        help=f"longest mesh step along the road [m] (default {M113_MAX_DX_M:g})")
    parser.add_argument("--road-width-m", type=float, default=M113_ROAD_WIDTH_M,
                        help=f"mesh width centred on y = 0 [m] (default {M113_ROAD_WIDTH_M:g})")
    args = parser.parse_args(argv)
    try:
        overrides = {}
        for item in args.set:
            key, sep, value = item.partition("=")
            if not sep:
                raise InputError(Problem("--set", 0, 0, item, "expected terrain.FIELD=VALUE"))
            overrides[key] = parse_value(value)
        if args.terrain_json is not None:
            if overrides:
                raise InputError(Problem("--set", 0, 0, "--set", "--set applies to a scenario file only"))
            try:
                block = json.loads(args.terrain_json)
            except json.JSONDecodeError as exc:
                raise InputError(Problem("--terrain-json", 0, exc.colno, "terrain", f"not JSON: {exc.msg}")) from None
            spec = terrain_from_block(block, "--terrain-json")
        else:
            spec = terrain_from_run_file(args.scenario, overrides)
        terrain = build_for_m113(spec, args.apron_m, args.max_dx_m, args.road_width_m)
        boxes = write_boxes(terrain, args.boxes) if args.boxes else None
    except InputError as exc:
        for problem in exc.problems:
            print(problem, file=sys.stderr)
        return EXIT_BAD_INPUT
    vertices, triangles = write_obj(terrain, args.out)
    print(f"{args.out}: {spec.type} road, x from {-args.apron_m:g} to {terrain.length_m:g} m, "
          f"{vertices} vertices, {triangles} triangles")
    if boxes is not None:
        print(f"{args.boxes}: {boxes} collision boxes")
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
