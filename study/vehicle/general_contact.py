"""The reference contact path: Exudyn's ``GeneralContact`` (solver ``contact: general``).

Every contact primitive the subsystems declared (:class:`~study.vehicle.assembly.Assembly` records
spheres and rims) goes into one ``GeneralContact``: spheres on body markers, rims as triangle meshes
on their bodies (:func:`study.vehicle.meshes.dual_wheel_mesh`), the ground as static triangles, one
friction material per primitive kind and per ground friction value. Its law is linear penalty with
damping, F = k d + c d', with the partners' stiffness in series and their damping in parallel and no
clip at zero (the damper pulls while a contact opens); the values are
:func:`study.vehicle.contact.linear_laws`' (damping from restitution against an effective mass).
Kept to check the compiled path (:mod:`study.vehicle.vehicle_contact`) against, and as the model
before it (model 0.5.0).
"""
from __future__ import annotations

import math

import numpy as np

from study.config.vehicle import Contact
from study.vehicle.contact import GROUND0, HORN, HULL, PAD, PIN, RIM, STOP, TOOTH, LinearLaws
from study.vehicle.exu import items
from study.vehicle.meshes import dual_wheel_mesh


def sphere_values(laws: LinearLaws) -> dict[tuple[int, bool], tuple[float, float]]:
    """(stiffness [N/m], damping [N s/m]) of a sphere by (material, carries the pair's damping); the
    pair's damping sits on one partner (parallel sum): pads and horns none (their rims and the ground
    carry it), pins and teeth half each, the hull spheres theirs, a bump stop's hull sphere all."""
    return {(PAD, False): (laws.pad_sphere_k, 0.0), (HORN, False): (laws.pad_sphere_k, 0.0),
            (PIN, False): (laws.tooth_sphere_k, laws.tooth_sphere_d),
            (TOOTH, False): (laws.tooth_sphere_k, laws.tooth_sphere_d),
            (HULL, False): (laws.hull_sphere_k, laws.hull_sphere_d),
            (STOP, False): (laws.stop_sphere_k, 0.0), (STOP, True): (laws.stop_sphere_k, laws.stop_sphere_d)}


def set_friction_pairings(gc, contact: Contact, ground_mu: list[float]) -> None:
    """Coulomb coefficients of every material pair (regularised by the GeneralContact); ``ground_mu``
    the ground's distinct friction values, material GROUND0 + i each."""
    n = GROUND0 + len(ground_mu)
    f = np.zeros((n, n))

    def pair(a, b, mu):
        f[a, b] = f[b, a] = mu

    pair(PAD, RIM, contact.wheel_friction)
    pair(HORN, RIM, contact.horn_friction)
    for g, mu in enumerate(ground_mu):
        for m in (PAD, HORN, PIN):
            pair(m, GROUND0 + g, mu)
        pair(TOOTH, GROUND0 + g, contact.wheel_friction)
        pair(HULL, GROUND0 + g, contact.hull_friction)
    gc.SetFrictionPairings(f)


def add_ground(mbs, gc, laws: LinearLaws, ground_mu: list[float], points: np.ndarray, triangles: np.ndarray,
               friction: np.ndarray) -> int:
    """The static ground mesh, one triangle set per friction value; returns the triangle count.

    ``points`` (N, 3) [m], ``triangles`` (M, 3) indices, ``friction`` (M,) each triangle's coefficient.
    """
    ground = mbs.AddObject(items.ObjectGround())
    marker = mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))
    count = 0
    for g, mu in enumerate(ground_mu):
        sel = triangles[friction == mu]
        used = np.unique(sel)
        remap = np.full(len(points), -1)
        remap[used] = np.arange(len(used))
        gc.AddTrianglesRigidBodyBased(
            rigidBodyMarkerIndex=marker, contactStiffness=laws.ground_triangles_k, contactDamping=laws.ground_triangles_d,
            frictionMaterialIndex=GROUND0 + g, pointList=points[used].tolist(), triangleList=remap[sel].tolist(),
            staticTriangles=True)
        count += len(sel)
    return count


def build_general_contact(asm, ground_mesh, friction_regularisation_mps: float, search_box, cell_size_m: float):
    """One ``GeneralContact`` holding the assembly's recorded primitives and the ground mesh
    (points (N, 3), triangles (M, 3), friction (M,)); returns it and the static triangle count."""
    laws = asm.linear_laws
    points, triangles, friction = ground_mesh
    gc = asm.mbs.AddGeneralContact()
    gc.frictionProportionalZone = friction_regularisation_mps
    ground_mu = list(np.unique(friction))
    set_friction_pairings(gc, asm.spec.contact, ground_mu)
    static = add_ground(asm.mbs, gc, laws, ground_mu, points, triangles, friction)
    lo, hi = search_box
    gc.SetSearchTreeBox(pMin=list(lo), pMax=list(hi))
    gc.SetSearchTreeCellSize(numberOfCells=[max(1, int(math.ceil((h - l) / cell_size_m))) for l, h in zip(lo, hi)])
    values = sphere_values(laws)
    for s in asm.sphere_list:
        k, d = values[(s.material, s.damped)]
        m = asm.mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=s.body.body, localPosition=list(map(float, s.local))))
        gc.AddSphereWithMarker(m, radius=s.radius, contactStiffness=k, contactDamping=d,
                               frictionMaterialIndex=s.material)
    dynamic = 0
    for r in asm.rim_list:
        pts, tris = dual_wheel_mesh(r.radius_m, r.disc_width_m, r.gap_m, r.segments, r.face_depth_m)
        gc.AddTrianglesRigidBodyBased(rigidBodyMarkerIndex=r.body.marker, contactStiffness=laws.rim_triangles_k,
                                      contactDamping=laws.rim_triangles_d, frictionMaterialIndex=RIM,
                                      pointList=pts.tolist(), triangleList=tris.tolist())
        dynamic += len(tris)
    gc.computeContactForces = True
    return gc, static, dynamic


class GeneralContactForces:
    """The contact forces of the last evaluation, by system ODE2 coordinate (the run's probe reads them)."""

    def __init__(self, gc):
        self.gc = gc

    def system_forces(self) -> np.ndarray:
        """Generalised contact force on every ODE2 coordinate of the system [N, N m]."""
        return self.gc.GetSystemODE2RhsContactForces(copy=False)

    def wheel_loads_z(self, bodies) -> np.ndarray:
        """The vertical contact force [N] on each of ``bodies``, upward positive: the reference path does not
        tell contacts below the axle from those above it, and its linear laws pull at separation."""
        f = self.system_forces()
        return np.array([f[b.ode2 + 2] for b in bodies])
