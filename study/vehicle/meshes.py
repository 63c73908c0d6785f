"""Triangle meshes for contact (no Exudyn): dual-wheel rims and horn faces, and flat ground.

Meshes are ``(points (N, 3), triangles (M, 3) int)`` in metres; every triangle's normal
(p1 - p0) x (p2 - p0) points out of the solid, as GeneralContact requires.
"""
from __future__ import annotations

import numpy as np


def dual_wheel_mesh(radius: float, disc_width: float, gap: float, segments: int,
                    face_depth: float, face_segments: int = 12) -> tuple[np.ndarray, np.ndarray]:
    """Two coaxial discs about the local y axis, centred at y = +-(gap + disc_width) / 2.

    Each disc contributes its rim (cylinder of ``radius``) and its inner face (annulus from
    ``radius - face_depth`` to ``radius`` at y = +-gap/2, facing the gap): the rim (``segments``
    facets) carries the shoe pads, the planar faces (``face_segments`` facets, coarse: only their
    plane matters) guide the horns. Returns points (N, 3) and triangles (M, 3) [m].
    """
    phi = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    c, s = np.cos(phi), np.sin(phi)
    phi_f = np.linspace(0.0, 2.0 * np.pi, face_segments, endpoint=False)
    r_in = radius - face_depth
    points, tris = [], []

    def add(pts, faces):
        base = sum(len(p) for p in points)
        points.append(np.asarray(pts, float))
        tris.append(np.asarray(faces, int) + base)

    j = np.arange(segments)
    k = (j + 1) % segments
    for side in (+1.0, -1.0):
        y_in, y_out = side * 0.5 * gap, side * (0.5 * gap + disc_width)
        # rim: ring at y_in (0..n-1) and ring at y_out (n..2n-1); outward normal = radial
        rim = np.concatenate([np.column_stack([radius * c, np.full(segments, y_in), radius * s]),
                              np.column_stack([radius * c, np.full(segments, y_out), radius * s])])
        f = np.concatenate([np.column_stack([j, k, segments + j]), np.column_stack([k, segments + k, segments + j])])
        add(rim, _orient(rim, f, lambda p: np.array([p[0], 0.0, p[2]])))
        # inner face at y_in: outer ring (0..m-1) and inner ring (m..2m-1); normal = -side * y
        m = face_segments
        cf, sf = np.cos(phi_f), np.sin(phi_f)
        face = np.concatenate([np.column_stack([radius * cf, np.full(m, y_in), radius * sf]),
                               np.column_stack([r_in * cf, np.full(m, y_in), r_in * sf])])
        jf, kf = np.arange(m), (np.arange(m) + 1) % m
        ff = np.concatenate([np.column_stack([jf, kf, m + jf]), np.column_stack([kf, m + kf, m + jf])])
        add(face, _orient(face, ff, lambda p, sd=side: np.array([0.0, -sd, 0.0])))
    return np.concatenate(points), np.concatenate(tris)


def _orient(points: np.ndarray, faces: np.ndarray, outward) -> np.ndarray:
    """Flip triangles whose normal points against ``outward(centroid)``."""
    faces = faces.copy()
    p0, p1, p2 = points[faces[:, 0]], points[faces[:, 1]], points[faces[:, 2]]
    n = np.cross(p1 - p0, p2 - p0)
    centroid = (p0 + p1 + p2) / 3.0
    want = np.array([outward(cc) for cc in centroid])
    flip = np.einsum("ij,ij->i", n, want) < 0
    faces[flip] = faces[flip][:, [0, 2, 1]]
    return faces


def flat_ground_mesh(x_min: float, x_max: float, half_width: float, dx: float = 5.0) -> tuple[np.ndarray, np.ndarray]:
    """Level ground at z = 0 from ``x_min`` to ``x_max``, |y| <= ``half_width``, in strips of
    ``dx`` (two triangles each), normals +z. Returns points (N, 3), triangles (M, 3) [m]."""
    xs = np.linspace(x_min, x_max, max(int(np.ceil((x_max - x_min) / dx)), 1) + 1)
    n = len(xs)
    pts = np.concatenate([np.column_stack([xs, np.full(n, -half_width), np.zeros(n)]),
                          np.column_stack([xs, np.full(n, half_width), np.zeros(n)])])
    i = np.arange(n - 1)
    tris = np.concatenate([np.column_stack([i, i + 1, n + i]), np.column_stack([i + 1, n + i + 1, n + i])])
    return pts, tris
