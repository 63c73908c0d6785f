"""Why a crossing stopped: where the vehicle stands against the obstacle when a run is not passed.

Pure geometry, no Exudyn: the simulation calls :func:`stop_diagnosis` with the shoes' positions
and the hull pose when it declares a run stuck or tipped, and appends the text to the reason, e.g.
``front of the track 0.52 m down in the trench against its far wall (x = 9.75 m)`` or
``track front at the wall face (x = 7.00 m), climbed 0.61 of its 0.98 m; hull nose against the face
0.08 m below the wall edge (x = 7.00 m)``.

Thresholds (geometric, not tuned): a shoe is *down in* a depression when its pad surface is more than
:data:`DROP_M` below the lower rim; the hull *rests on* an edge when its lower outline is within
:data:`HULL_TOUCH_M` of the edge (the hull contact spheres' penetration is millimetres); the track
is *at* a face when a shoe's centre is within the pad radius plus :data:`AT_FACE_M` before it (a
shoe tilted against the face holds its centre up to about a pitch from it).
"""
from __future__ import annotations

import numpy as np

from study.config.vehicle import Hull
from study.terrain.obstacles import ObstacleInfo, VerticalFace
from study.vehicle.geometry import hull_contact_spheres

#: pad surface this far below a rim counts as down in the depression [m]
DROP_M = 0.05
#: hull outline this close to an edge counts as resting on it [m]
HULL_TOUCH_M = 0.05
#: shoe centre this close (beyond the pad radius) before a rising face counts as pressed against it [m]
AT_FACE_M = 0.15


def hull_outline_xz(hull: Hull) -> np.ndarray:
    """The hull's lower outline in the hull frame, (K, 2) [m], x increasing: the lowest points of the
    contact spheres the model gives the hull (:func:`study.vehicle.geometry.hull_contact_spheres`),
    belly from the rear to the glacis foot, then up the glacis to the nose."""
    centres = hull_contact_spheres(hull)
    xs = np.unique(centres[:, 0])
    return np.array([[x, centres[centres[:, 0] == x, 2].min() - hull.contact_sphere_radius_m] for x in xs])


def stop_diagnosis(faces: tuple[VerticalFace, ...], obstacle: ObstacleInfo | None, shoes_m: np.ndarray,
                   pad_radius_m: float, hull_pos_m: np.ndarray, hull_rot: np.ndarray,
                   hull_outline_m: np.ndarray) -> str:
    """Where the vehicle is held, as text ('' when no face is involved).

    ``faces`` the road's vertical faces (world x, z [m]); ``shoes_m`` (..., 3) shoe pin-line centres
    in world coordinates [m]; ``hull_pos_m`` (3,) hull CoM, ``hull_rot`` (3, 3) hull-to-world
    rotation; ``hull_outline_m`` (K, 2) the hull's lower outline in the hull frame (x, z) [m], x increasing.
    """
    shoes = np.asarray(shoes_m, float).reshape(-1, 3)
    local_x = (shoes - hull_pos_m) @ hull_rot[:, 0]
    notes = []
    depressions = _depressions(faces)
    for near, far in depressions:
        notes.extend(_dropped(near, far, shoes, local_x, pad_radius_m, obstacle))
    in_depression = {id(f) for pair in depressions for f in pair}
    for face in faces:
        if face.normal_x < 0 and id(face) not in in_depression:
            notes.extend(_at_face(face, shoes, pad_radius_m, obstacle))
    notes.extend(_hull_on_edges(faces, hull_pos_m, hull_rot, hull_outline_m, obstacle))
    return "; ".join(notes)


def far_wall_strike(faces: tuple[VerticalFace, ...], hull_pos_m: np.ndarray, hull_rot: np.ndarray,
                    hull_outline_m: np.ndarray) -> tuple[VerticalFace, float, str] | None:
    """The far wall of a depression (a trench) that the hull has hit below its edge: (face, how far
    below the edge [m], "front" or "rear" of the hull), or None.

    The hull's lower outline reaches over the far face lower than :data:`HULL_TOUCH_M` below its top:
    the front (or the rear) fell into the trench and hit the far wall (the paper's failure at 2.75 m,
    section 5). Arguments as in :func:`stop_diagnosis`.
    """
    wx, wz = _outline_world(hull_pos_m, hull_rot, hull_outline_m)
    for _, far in _depressions(faces):
        if wx[0] <= far.x_m <= wx[-1]:
            depth = far.z_top_m - float(np.interp(far.x_m, wx, wz))
            if depth > HULL_TOUCH_M:
                local_x = float(np.interp(far.x_m, wx, np.asarray(hull_outline_m, float)[:, 0]))
                return far, depth, "front" if local_x > 0.0 else "rear"
    return None


def far_wall_track_depth(faces: tuple[VerticalFace, ...], shoes_m: np.ndarray, pad_radius_m: float) -> float:
    """How far below its edge the track presses on a depression's far wall [m] (0 when it does not).

    A shoe whose centre (on its pin line) is within ``pad_radius_m`` + :data:`AT_FACE_M` before a
    trench's far face and below its top is on the face; the depth is the edge height minus the lowest
    such shoe centre.
    """
    shoes = np.asarray(shoes_m, float).reshape(-1, 3)
    depth = 0.0
    for _, far in _depressions(faces):
        on = _pressed_on(far, shoes, pad_radius_m)
        if np.any(on):
            depth = max(depth, far.z_top_m - float(np.min(shoes[on, 2])))
    return depth


def _outline_world(pos, rot, outline) -> tuple[np.ndarray, np.ndarray]:
    """World x and z [m] of a hull-frame outline (K, 2) in the hull's symmetry plane."""
    xz = np.asarray(outline, float)
    pts = pos + np.column_stack([xz[:, 0], np.zeros(len(xz)), xz[:, 1]]) @ rot.T
    return pts[:, 0], pts[:, 2]


def _depressions(faces) -> list[tuple[VerticalFace, VerticalFace]]:
    """Pairs (step down, next step up) along x: a trench's near and far walls."""
    return [(a, b) for a, b in zip(faces, faces[1:]) if a.normal_x > 0 and b.normal_x < 0]


def _name(face: VerticalFace, obstacle: ObstacleInfo | None) -> str:
    kind = obstacle.kind if obstacle is not None else "obstacle"
    if kind == "trench":
        return "near edge" if face.normal_x > 0 else "far edge"
    if kind == "wall":
        return "wall edge"
    return f"{kind} edge"


def _dropped(near, far, shoes, local_x, pad_r, obstacle) -> list[str]:
    rim = min(near.z_top_m, far.z_top_m)
    inside = (shoes[:, 0] > near.x_m) & (shoes[:, 0] < far.x_m)
    depth = rim - (shoes[:, 2] - pad_r)
    down = inside & (depth > DROP_M)
    if not np.any(down):
        return []
    kind = obstacle.kind if obstacle is not None else "depression"
    notes = []
    for part, sel in (("front", down & (local_x > 0)), ("rear", down & (local_x <= 0))):
        if np.any(sel):
            notes.append(f"{part} of the track {float(np.max(depth[sel])):.2f} m down in the {kind} "
                         f"against its far wall (x = {far.x_m:.2f} m)")
    return notes


def _pressed_on(face: VerticalFace, shoes: np.ndarray, pad_r: float) -> np.ndarray:
    """Mask (N,) of the shoes whose centre is within ``pad_r`` + :data:`AT_FACE_M` before ``face``, below its top."""
    x = shoes[:, 0]
    return (x <= face.x_m) & (x >= face.x_m - pad_r - AT_FACE_M) & (shoes[:, 2] < face.z_top_m)


def _at_face(face, shoes, pad_r, obstacle) -> list[str]:
    height = face.z_top_m - face.z_bottom_m
    on_face = _pressed_on(face, shoes, pad_r)
    if not np.any(on_face):
        return []
    climbed = float(np.max(shoes[on_face, 2])) - face.z_bottom_m
    name = "wall face" if obstacle is not None and obstacle.kind == "wall" else "face"
    return [f"track front at the {name} (x = {face.x_m:.2f} m), climbed {max(climbed, 0.0):.2f} of its {height:.2f} m"]


def _hull_on_edges(faces, pos, rot, outline, obstacle) -> list[str]:
    outline = np.asarray(outline, float)
    wx, wz = _outline_world(pos, rot, outline)
    notes = []
    for face in faces:
        if not (wx[0] <= face.x_m <= wx[-1]):
            continue
        z = float(np.interp(face.x_m, wx, wz))
        gap = z - face.z_top_m
        if gap < HULL_TOUCH_M:
            local_z = float(np.interp(face.x_m, wx, outline[:, 1]))
            part = "belly" if local_z <= float(outline[:, 1].min()) + 1e-9 else "nose"
            edge = f"{_name(face, obstacle)} (x = {face.x_m:.2f} m)"
            notes.append(f"hull {part} on the {edge}" if gap > -HULL_TOUCH_M
                         else f"hull {part} against the face {-gap:.2f} m below the {edge}")
    return notes
