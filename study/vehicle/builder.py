"""Build the 3-D multibody tracked vehicle in Exudyn from a :class:`VehicleSpec` and a ground mesh.

Model (per side, left y > 0, right mirrored): the drive sprocket (hub rim + two rings of tall
teeth) at one end of the track and the idler at the other (rear sprocket and front idler, or front
sprocket and rear idler) on a crank or a sliding carrier held by a hydraulic tensioner, ``count`` dual
road wheels on trailing swing arms (torsion bar + rotary damper + bump stop), support rollers if any
and a closed chain of rigid shoes, its pins stretched to the static track tension while the vehicle
settles. Each subsystem is built by its own module from its block of the vehicle file
(:mod:`~study.vehicle.hull`, :mod:`~study.vehicle.sprocket`, :mod:`~study.vehicle.idler`, :mod:`~study.vehicle.suspension`,
:mod:`~study.vehicle.rollers`, :mod:`~study.vehicle.track`) into one :class:`~study.vehicle.assembly.Assembly`;
this module only wires them and adds the drive loads. Every joint is a stiff ``RigidBodySpringDamper``
bushing:

- pins: between consecutive shoes, stiff in translation and tilt, a soft rubber spring about the pin;
  the track's stretch moves the two bushing points apart (:class:`~study.vehicle.track.PinStretch`),
  never the spring's offset, which would act without its torque;
- axle bearings (wheel/arm, roller/hull, sprocket/hull): stiff except about the axle (viscous);
- arm pivots (arm/hull): the torsion bar k = pi d^4 G / (32 L) with its preload (offset = the
  installation angle) and the rotary damper about the pivot axis;
- idler mounting: on a crank (crank/hull, idler/crank: bearings) or a carrier (idler/hull: a bushing
  free along hull x); the tensioner cylinder (hull anchor to idler axle) a preloaded spring-damper
  along its length.

Contact: the subsystems declare their primitives (shoe pad spheres on the wheel rims and the ground,
guide-horn spheres between the dual discs' inner faces, pin-end spheres on the sprocket tooth spheres,
hull belly/glacis spheres on the ground, bump-stop spheres, arm on hull); the contact path of the
solver settings turns them into forces: ``vehicle`` (default), the compiled kernel of
:mod:`study.vehicle.vehicle_contact` with the laws of :mod:`study.vehicle.contact`; ``general``, Exudyn's
``GeneralContact`` (:mod:`study.vehicle.general_contact`), the reference path.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from study.config.vehicle import VehicleSpec
from study.vehicle import geometry
from study.vehicle.assembly import GRAVITY_MPS2, Assembly, Body
from study.vehicle.contact import ALL_FAMILIES
from study.vehicle.general_contact import GeneralContactForces, build_general_contact
from study.vehicle.exu import items
from study.vehicle.hull import add_hull
from study.vehicle.idler import add_idler
from study.vehicle.rollers import add_roller
from study.vehicle.sprocket import add_sprocket
from study.vehicle.suspension import add_station
from study.vehicle.track import PinStretch, add_track

__all__ = ["GRAVITY_MPS2", "Body", "Side", "VehicleModel", "build_vehicle"]


@dataclass
class Side:
    """One side's bodies and drive loads; ``y_m`` the track centreline in the hull frame [m]; ``pins``
    the track pins' connectors (pin j joins shoe j - 1 and shoe j), ``tensioner`` the idler's cylinder."""

    y_m: float
    sprocket: Body
    idler: Body
    wheels: list[Body]
    arms: list[Body]
    rollers: list[Body]
    shoes: list[Body]
    pins: list[int]
    pin_stretch: list[PinStretch]
    tensioner: int
    sprocket_load: int
    hull_load: int


@dataclass
class VehicleModel:
    """A built (and assembled) system with its handles.

    ``contact`` the contact path's forces (``system_forces()``: the generalised contact force on every
    ODE2 coordinate of the last evaluation); ``hull_origin_m`` world position of the hull CoM at build
    time (3,); ``wheel_local_m`` (count, 3) design road-wheel axle positions in the hull frame (left
    side); ``counts`` bodies, coordinates, spheres, triangles.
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
    pretension_n: float = 0.0

    def set_pretension(self, fraction: float) -> None:
        """Stretch every track pin to ``fraction`` of the static track tension :attr:`pretension_n` [N]
        at the assembled state (0 after the build; settling raises it to 1)."""
        stretch_m = fraction * self.pretension_n / self.spec.track.pin_stiffness_npm
        for side in self.sides:
            for pin in side.pin_stretch:
                for marker, local in zip(pin.markers, pin.local_positions(stretch_m)):
                    self.mbs.SetMarkerParameter(marker, "localPosition", local.tolist())


#: settling stretches the track pins to their static tension in this many equal steps ...
PRETENSION_STEPS = 10
#: ... over this time (or the whole settling time when shorter) [s]
PRETENSION_RAMP_S = 0.2


def settle_pretension(model: VehicleModel, solve, settle_s: float) -> None:
    """Settle ``model`` for ``settle_s`` [s] with ``solve(t0, t1)`` (which integrates from the initial
    configuration), raising the track's pretension from 0 to 1 in :data:`PRETENSION_STEPS` steps over
    the first :data:`PRETENSION_RAMP_S`; the state after each part becomes the next part's start."""
    from study.vehicle.probe import start_from_current

    ramp = min(PRETENSION_RAMP_S, settle_s)
    times = [ramp * (k + 1) / PRETENSION_STEPS for k in range(PRETENSION_STEPS)] + [settle_s]
    t0 = 0.0
    for k, t1 in enumerate(times):
        model.set_pretension(min(1.0, (k + 1) / PRETENSION_STEPS))
        if t1 > t0:
            solve(t0, t1)
            start_from_current(model)
        t0 = max(t0, t1)


def _side(asm: Assembly, hull: Body, sign: float) -> Side:
    """Sprocket, idler, road-wheel stations, rollers and track of the side of ``sign`` (+1 left), and
    its sprocket drive torque with the reaction on the hull (both zero until the controller sets them)."""
    geo = asm.geo
    yc = sign * 0.5 * asm.spec.track.gauge_m
    world = lambda x, z, y=0.0: asm.origin + np.array([x, yc + y, z])  # noqa: E731
    sprocket = add_sprocket(asm, hull, world(*geo.sprocket))
    idler, tensioner = add_idler(asm, hull, world(geo.idler_x, asm.spec.idler.z_m))
    stations = [add_station(asm, hull, i, world, sign) for i in range(len(geo.wheels))]
    rollers = [add_roller(asm, hull, world(xr, zr)) for xr, zr in geo.rollers]
    shoes, pins, pin_stretch = add_track(asm, yc)
    zero = [0.0, 0.0, 0.0]
    lsp = asm.mbs.AddLoad(items.LoadTorqueVector(markerNumber=sprocket.marker, loadVector=zero, bodyFixed=True))
    lhu = asm.mbs.AddLoad(items.LoadTorqueVector(markerNumber=hull.marker, loadVector=zero, bodyFixed=True))
    return Side(yc, sprocket, idler, [w for w, _ in stations], [a for _, a in stations], rollers, shoes, pins,
                pin_stretch, tensioner, lsp, lhu)


def build_vehicle(spec: VehicleSpec, ground, *, start_height_m: float = 0.0,
                  friction_regularisation_mps: float = 0.1, cell_size_m: float = 0.5,
                  x_range_m: tuple[float, float] = (-10.0, 60.0), arm_tilt_inertia_scale: float = 1.0,
                  contact_families: frozenset = ALL_FAMILIES, contact_path: str = "vehicle",
                  step_size_s: float = 1.0 / 3000.0) -> VehicleModel:
    """Build and assemble the vehicle standing at x = 0 on ground of height ``start_height_m``.

    ``ground`` the ground surface (:class:`study.terrain.mesh.SurfaceGrid`, cropped to the run's reach);
    ``x_range_m`` the x extent of the reference path's contact search box [m]; ``cell_size_m`` its cells;
    ``friction_regularisation_mps`` the slip speed below which friction is regularised [m/s];
    ``arm_tilt_inertia_scale`` the selective mass scaling of the swing arms' bushing-only rotations
    (:class:`~study.config.solver.SolverSettings`; 1 = the physical inertia); ``contact_families`` the
    contact families built (all; fewer only to measure their cost); ``contact_path`` "vehicle" (the
    compiled kernel) or "general" (Exudyn's GeneralContact); ``step_size_s`` the integration step, which
    bounds the compiled path's damping [s].
    """
    asm = Assembly(spec, start_height_m, arm_tilt_inertia_scale, contact_families)
    hull = add_hull(asm)
    sides = [_side(asm, hull, +1.0), _side(asm, hull, -1.0)]
    mesh = ground.mesh()
    if contact_path == "general":
        z_lo = float(np.min(mesh.points[:, 2])) - 1.0
        z_hi = float(np.max(mesh.points[:, 2])) + 4.0
        box = (np.array([x_range_m[0], -0.5 * spec.track.gauge_m - 2.0, z_lo]),
               np.array([x_range_m[1], 0.5 * spec.track.gauge_m + 2.0, z_hi]))
        gc, static, dynamic = build_general_contact(asm, (mesh.points, mesh.triangles, mesh.friction),
                                                    friction_regularisation_mps, box, cell_size_m)
        contact = GeneralContactForces(gc)
    elif contact_path == "vehicle":
        from study.vehicle.vehicle_contact import VehicleContact
        contact = VehicleContact(asm, ground, friction_regularisation_mps, step_size_s)
        static, dynamic = len(mesh.triangles), 0
    else:
        raise ValueError(f"contact_path must be 'vehicle' or 'general', not {contact_path!r}")
    asm.mbs.Assemble()
    for body in asm.bodies:
        body.ode2 = asm.mbs.GetNodeODE2Index(body.node)
    rw = spec.road_wheels
    wheel_local = np.column_stack([rw.x_m, np.full(rw.count, 0.5 * spec.track.gauge_m), np.full(rw.count, rw.z_m)])
    counts = {"bodies": len(asm.bodies), "coordinates": int(asm.mbs.systemData.ODE2Size()),
              "contact_spheres": len(asm.sphere_list), "static_triangles": static,
              "dynamic_triangles": dynamic, "rims": len(asm.rim_list),
              "shoes_per_track": spec.track.shoes}
    return VehicleModel(asm.SC, asm.mbs, contact, spec, asm.geo, hull, sides, asm.origin.copy(), wheel_local, counts,
                        asm.bodies, geometry.static_track_tension_n(spec, asm.geo))
