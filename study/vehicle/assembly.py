"""The Exudyn system a vehicle is built into, and the few ways a part is added to it.

:class:`Assembly` holds the system and the contact primitives the subsystem modules (hull, sprocket,
idler, suspension, rollers, track) declare through it: spheres on bodies and dual-wheel rims. The
builder then hands them to the contact path the solver settings select (the compiled kernel of
:mod:`study.vehicle.vehicle_contact`, or Exudyn's ``GeneralContact`` of
:mod:`study.vehicle.general_contact`). Every body is a rigid body on a Lie-group rotation-vector node
(for the explicit integrator); every joint is a stiff ``RigidBodySpringDamper`` bushing in the joint
frame :data:`JOINT_FRAME`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from study.config.vehicle import VehicleSpec
from study.vehicle import geometry
from study.vehicle.contact import ALL_FAMILIES, RIM, family_of, linear_laws
from study.vehicle.exu import RigidBodyInertia, exu, items

GRAVITY_MPS2 = 9.81

#: triangle segments of the rims: road wheel, idler, roller, sprocket hub
RIM_SEGMENTS = {"wheel": 48, "idler": 48, "roller": 24, "hub": 36}

#: joint frame (columns in body/hull axes): x_J = vertical, y_J = longitudinal, z_J = axle (hull y);
#: the free or sprung rotation is the last Tait-Bryan angle, so it may grow without gimbal lock.
JOINT_FRAME = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])


@dataclass
class Body:
    """One rigid body: Exudyn node, object and CoM marker numbers, ``mass_kg`` [kg], principal
    ``inertia_kgm2`` (3,) in its body frame [kg m^2]; ``ode2`` the first ODE2 index of its node
    (position 0..2, rotation vector 3..5), set after assembly."""

    node: int
    body: int
    marker: int
    position: np.ndarray
    rotation: np.ndarray
    mass_kg: float
    inertia_kgm2: np.ndarray
    ode2: int = -1


@dataclass(frozen=True)
class Sphere:
    """A contact sphere declared by a subsystem: on ``body`` at body-frame ``local`` (3,) [m], ``radius``
    [m], of friction ``material`` (:mod:`study.vehicle.contact`); ``damped``: this partner carries
    the pair's damping in the reference path (a bump stop's hull sphere)."""

    body: Body
    local: tuple
    radius: float
    material: int
    damped: bool = False


@dataclass(frozen=True)
class RimPrimitive:
    """A dual-wheel rim declared by a subsystem: two discs about ``body``'s local y axis [m];
    ``segments`` its facets in the reference path's triangle mesh; ``face_depth_m`` the radial depth
    of the discs' inner faces the guide horns run on; ``friction`` the pads' and horns' Coulomb
    coefficient on it [-] (None: the pad/wheel and horn/wheel laws' own)."""

    body: Body
    radius_m: float
    disc_width_m: float
    gap_m: float
    segments: int
    face_depth_m: float
    friction: float | None = None


@dataclass(frozen=True)
class Rim:
    """The rim dimensions :meth:`Assembly.rim` needs (a dual wheel, or the sprocket hub) [m]."""

    radius_m: float
    disc_width_m: float
    gap_m: float


def rot_y(angle_rad: float) -> np.ndarray:
    """Rotation matrix (3, 3) about y by ``angle_rad``."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


class Assembly:
    """A system being built: ``spec`` the vehicle, ``laws`` its contact laws, ``geo`` one side's
    design geometry, ``origin`` the hull CoM at build time (3,) [m]; counters of what was added.
    ``families`` the contact families built (:data:`~study.vehicle.contact.FAMILIES`; fewer only to
    measure what each costs)."""

    def __init__(self, spec: VehicleSpec, start_height_m: float, arm_tilt_inertia_scale: float,
                 families: frozenset = ALL_FAMILIES):
        self.spec = spec
        self.families = families
        self.arm_tilt_inertia_scale = arm_tilt_inertia_scale
        self.SC = exu.SystemContainer()
        self.mbs = self.SC.AddSystem()
        self.bodies: list[Body] = []
        self.sphere_list: list[Sphere] = []
        self.rim_list: list[RimPrimitive] = []
        self.geo = geometry.side_geometry(spec)
        self.linear_laws = linear_laws(spec)
        self.origin = np.array([0.0, 0.0, geometry.ground_clearance_height(spec) + start_height_m])

    def sphere(self, body: Body, local, radius: float, material: int, damped: bool = False) -> None:
        """Declare a contact sphere at ``local`` (body frame) [m] of ``radius`` [m] and friction ``material``."""
        if family_of(material) in self.families:
            self.sphere_list.append(Sphere(body, tuple(map(float, local)), float(radius), material, damped))

    def rim(self, body: Body, wheel, segments: int, friction: float | None = None) -> None:
        """Declare a dual-wheel rim on ``body`` (axle = local y): its discs carry the pads, their inner
        faces the guide horns; ``friction`` [-] replaces the laws' coefficient on this rim (None: keep)."""
        if family_of(RIM) in self.families:
            self.rim_list.append(RimPrimitive(body, wheel.radius_m, wheel.disc_width_m, wheel.gap_m, segments,
                                              min(0.1, 0.8 * wheel.radius_m), friction))

    def body(self, mass: float, inertia, position, rotation=None) -> Body:
        """A rigid body of ``mass`` [kg], principal ``inertia`` (3,) [kg m^2] at world ``position`` [m]."""
        rot = np.eye(3) if rotation is None else rotation
        d = self.mbs.CreateRigidBody(
            inertia=RigidBodyInertia(mass=mass, inertiaTensor=np.diag(inertia)),
            nodeType=exu.NodeType.RotationRotationVector,
            referencePosition=list(map(float, position)), referenceRotationMatrix=rot,
            gravity=[0.0, 0.0, -GRAVITY_MPS2], returnDict=True)
        marker = self.mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=d["bodyNumber"], localPosition=[0.0, 0.0, 0.0]))
        b = Body(d["nodeNumber"], d["bodyNumber"], marker, np.asarray(position, float), rot, float(mass),
                 np.asarray(inertia, float))
        self.bodies.append(b)
        return b

    def joint(self, a: Body, b: Body, point, k6, d6, offset6=(0.0,) * 6) -> int:
        """Bushing at world ``point`` in the joint frame (vertical, longitudinal, axle)."""
        point = np.asarray(point, float)
        ma = self.mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=a.body, localPosition=(a.rotation.T @ (point - a.position)).tolist()))
        mb = self.mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=b.body, localPosition=(b.rotation.T @ (point - b.position)).tolist()))
        return self.mbs.AddObject(items.RigidBodySpringDamper(
            markerNumbers=[ma, mb], stiffness=np.diag(k6).tolist(), damping=np.diag(d6).tolist(),
            rotationMarker0=(a.rotation.T @ JOINT_FRAME).tolist(), rotationMarker1=(b.rotation.T @ JOINT_FRAME).tolist(),
            offset=list(map(float, offset6)), visualization=items.VObjectConnectorRigidBodySpringDamper(show=False)))

    def bushing_values(self, along_y: tuple[float, float] | None = None, about_z: tuple[float, float] = (0.0, 0.0)):
        """Stiffness and damping (6,) of a bushing: stiff in translation and tilt (vehicle file), free or
        sprung about the axle (``about_z``: stiffness, damping); ``along_y`` replaces the longitudinal
        translation (a sliding joint with a spring)."""
        bu = self.spec.bushings
        kt, dt, kr, dr = (bu.translational_stiffness_npm, bu.translational_damping_nspm,
                          bu.tilt_stiffness_nmprad, bu.tilt_damping_nmsprad)
        ky, dy = along_y if along_y is not None else (kt, dt)
        return [kt, ky, kt, kr, kr, about_z[0]], [dt, dy, dt, dr, dr, about_z[1]]

    def bearing(self, a: Body, b: Body, point, axle_damping: float) -> int:
        """An axle bearing: free about the axle but for viscous ``axle_damping`` [N m s/rad]."""
        k6, d6 = self.bushing_values(about_z=(0.0, axle_damping))
        return self.joint(a, b, point, k6, d6)
