"""Build the 3-D multibody tracked vehicle in Exudyn from a :class:`VehicleSpec` and a ground mesh.

Model (per side, left y > 0, right mirrored): the drive sprocket (hub rim + two rings of tall
teeth) at one end of the track and the idler on a preloaded tensioner at the other (rear sprocket and
front idler, or front sprocket and rear idler), ``count`` dual road wheels on trailing swing arms
(torsion bar + rotary damper + bump stop), support rollers if any and a closed chain of rigid shoes. Each
subsystem is built by its own module from its block of the vehicle file (:mod:`~study.vehicle.hull`,
:mod:`~study.vehicle.sprocket`, :mod:`~study.vehicle.idler`, :mod:`~study.vehicle.suspension`,
:mod:`~study.vehicle.rollers`, :mod:`~study.vehicle.track`) into one :class:`~study.vehicle.assembly.Assembly`;
this module only wires them and adds the drive loads. Every joint is a stiff ``RigidBodySpringDamper``
bushing:

- pins: between consecutive shoes, stiff in translation and tilt, a soft rubber spring about the pin;
- axle bearings (wheel/arm, roller/hull, sprocket/hull): stiff except about the axle (viscous);
- arm pivots (arm/hull): the torsion bar k = pi d^4 G / (32 L) with its preload (offset = the
  installation angle) and the rotary damper about the pivot axis;
- tensioner (idler/hull): stiff except along hull x, where a spring-damper preloaded away from the
  sprocket acts.

Contact is one Exudyn ``GeneralContact`` whose laws, materials and ground mesh are
:mod:`study.vehicle.contact`'s: shoe pad spheres on wheel rims (triangle meshes on the wheel bodies)
and on the ground (static triangles), guide-horn spheres between the dual discs' inner faces, pin-end
spheres on the sprocket tooth spheres, hull belly/glacis spheres on the ground, bump-stop spheres
(arm on hull).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from study.config.vehicle import VehicleSpec
from study.vehicle import geometry
from study.vehicle.assembly import GRAVITY_MPS2, Assembly, Body
from study.vehicle.contact import ALL_FAMILIES
from study.vehicle.exu import items
from study.vehicle.hull import add_hull
from study.vehicle.idler import add_idler
from study.vehicle.rollers import add_roller
from study.vehicle.sprocket import add_sprocket
from study.vehicle.suspension import add_station
from study.vehicle.track import add_track

__all__ = ["GRAVITY_MPS2", "Body", "Side", "VehicleModel", "build_vehicle"]


@dataclass
class Side:
    """One side's bodies and drive loads; ``y_m`` the track centreline in the hull frame [m]."""

    y_m: float
    sprocket: Body
    idler: Body
    wheels: list[Body]
    arms: list[Body]
    rollers: list[Body]
    shoes: list[Body]
    sprocket_load: int
    hull_load: int


@dataclass
class VehicleModel:
    """A built (and assembled) system with its handles.

    ``hull_origin_m`` world position of the hull CoM at build time (3,); ``wheel_local_m``
    (count, 3) design road-wheel axle positions in the hull frame (left side); ``counts`` bodies,
    coordinates, spheres, triangles.
    """

    SC: object
    mbs: object
    contact: object
    spec: VehicleSpec
    geo: geometry.SideGeometry
    hull: Body
    sides: list[Side]
    hull_origin_m: np.ndarray
    wheel_local_m: np.ndarray
    counts: dict = field(default_factory=dict)
    bodies: list[Body] = field(default_factory=list)


def _side(asm: Assembly, hull: Body, sign: float) -> Side:
    """Sprocket, idler, road-wheel stations, rollers and track of the side of ``sign`` (+1 left), and
    its sprocket drive torque with the reaction on the hull (both zero until the controller sets them)."""
    geo = asm.geo
    yc = sign * 0.5 * asm.spec.track.gauge_m
    world = lambda x, z, y=0.0: asm.origin + np.array([x, yc + y, z])  # noqa: E731
    sprocket = add_sprocket(asm, hull, world(*geo.sprocket))
    idler = add_idler(asm, hull, world(geo.idler_x, asm.spec.idler.z_m))
    stations = [add_station(asm, hull, i, world, sign) for i in range(len(geo.wheels))]
    rollers = [add_roller(asm, hull, world(xr, zr)) for xr, zr in geo.rollers]
    shoes = add_track(asm, yc)
    zero = [0.0, 0.0, 0.0]
    lsp = asm.mbs.AddLoad(items.LoadTorqueVector(markerNumber=sprocket.marker, loadVector=zero, bodyFixed=True))
    lhu = asm.mbs.AddLoad(items.LoadTorqueVector(markerNumber=hull.marker, loadVector=zero, bodyFixed=True))
    return Side(yc, sprocket, idler, [w for w, _ in stations], [a for _, a in stations], rollers, shoes, lsp, lhu)


def build_vehicle(spec: VehicleSpec, ground_points: np.ndarray, ground_triangles: np.ndarray,
                  ground_friction: np.ndarray, *, start_height_m: float = 0.0,
                  friction_regularisation_mps: float = 0.1, cell_size_m: float = 0.5,
                  x_range_m: tuple[float, float] = (-10.0, 60.0), arm_tilt_inertia_scale: float = 1.0,
                  contact_families: frozenset = ALL_FAMILIES) -> VehicleModel:
    """Build and assemble the vehicle standing at x = 0 on ground of height ``start_height_m``.

    ``ground_points`` (N, 3), ``ground_triangles`` (M, 3), ``ground_friction`` (M,) [m, -]: static
    ground mesh; ``x_range_m`` the x extent of the contact search box [m];
    ``arm_tilt_inertia_scale`` the selective mass scaling of the swing arms' bushing-only rotations
    (:class:`~study.config.solver.SolverSettings`; 1 = the physical inertia); ``contact_families`` the
    contact families built (all; fewer only to measure their cost).
    """
    z_lo = float(np.min(ground_points[:, 2])) - 1.0
    z_hi = float(np.max(ground_points[:, 2])) + 4.0
    box = (np.array([x_range_m[0], -0.5 * spec.track.gauge_m - 2.0, z_lo]),
           np.array([x_range_m[1], 0.5 * spec.track.gauge_m + 2.0, z_hi]))
    asm = Assembly(spec, np.asarray(ground_points, float), np.asarray(ground_triangles, int),
                   np.asarray(ground_friction, float), start_height_m, friction_regularisation_mps, box, cell_size_m,
                   arm_tilt_inertia_scale, contact_families)
    hull = add_hull(asm)
    sides = [_side(asm, hull, +1.0), _side(asm, hull, -1.0)]
    asm.mbs.Assemble()
    for body in asm.bodies:
        body.ode2 = asm.mbs.GetNodeODE2Index(body.node)
    rw = spec.road_wheels
    wheel_local = np.column_stack([rw.x_m, np.full(rw.count, 0.5 * spec.track.gauge_m), np.full(rw.count, rw.z_m)])
    counts = {"bodies": len(asm.bodies), "coordinates": int(asm.mbs.systemData.ODE2Size()),
              "contact_spheres": asm.spheres, "static_triangles": asm.static_triangles,
              "dynamic_triangles": asm.dynamic_triangles,
              "shoes_per_track": spec.track.shoes}
    return VehicleModel(asm.SC, asm.mbs, asm.gc, spec, asm.geo, hull, sides, asm.origin.copy(), wheel_local, counts,
                        asm.bodies)
