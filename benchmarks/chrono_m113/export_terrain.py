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

Exit codes: 0 written, 2 bad input (a message naming the file and field).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("scenario", nargs="?", help="run scenario YAML (kind: run) whose terrain block is exported")
    source.add_argument("--terrain-json", help="a terrain block as JSON instead of a scenario file")
    parser.add_argument("--out", required=True, help="OBJ file to write")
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
    except InputError as exc:
        for problem in exc.problems:
            print(problem, file=sys.stderr)
        return EXIT_BAD_INPUT
    vertices, triangles = write_obj(terrain, args.out)
    print(f"{args.out}: {spec.type} road, x from {-args.apron_m:g} to {terrain.length_m:g} m, "
          f"{vertices} vertices, {triangles} triangles")
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
