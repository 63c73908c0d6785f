"""One road-wheel station: trailing swing arm, torsion bar with its preload, rotary damper, bump stop."""
from __future__ import annotations

import math

import numpy as np

from study.vehicle import geometry
from study.vehicle.assembly import RIM_SEGMENTS, Assembly, Body
from study.vehicle.contact import STOP
from study.vehicle.inertia import crank_inertia, disc_inertia, dual_width


def add_station(asm: Assembly, hull: Body, station: int, world, sign: float) -> tuple[Body, Body]:
    """Road wheel and arm of ``station`` (0 = front) on the side of ``sign`` (+1 left, -1 right);
    ``world(x, z, y=0)`` maps the side's hull-frame x-z (and a lateral offset) to world [m]."""
    sp, geo = asm.spec, asm.geo
    su, rw = sp.suspension, sp.road_wheels
    (xw, zw), (xp, zp) = geo.wheels[station], geo.pivots[station]
    y_arm = -sign * geometry.arm_offset_m(sp)  # inboard of the wheel, towards the hull
    wheel = asm.body(rw.mass_kg, disc_inertia(rw.mass_kg, rw.radius_m, dual_width(rw)), world(xw, zw))
    ix, iy, iz = crank_inertia(su.arm_mass_kg, su.arm_length_m, abs(y_arm))
    tilt = asm.arm_tilt_inertia_scale  # selective mass scaling of the bushing-only rotations
    arm = asm.body(su.arm_mass_kg, (tilt * ix, iy, tilt * iz), world(0.5 * (xw + xp), 0.5 * (zw + zp), 0.5 * y_arm))
    asm.bearing(arm, wheel, wheel.position, sp.drive.bearing_damping_nmsprad)
    pivot = world(xp, zp, y_arm)
    preload = math.radians(su.installation_angle_deg - su.static_arm_angle_deg)
    k6, d6 = asm.bushing_values(about_z=(su.torsion_stiffness_nmprad, su.damper_at(station)))
    asm.joint(hull, arm, pivot, k6, d6, [0.0, 0.0, 0.0, 0.0, 0.0, -preload])
    asm.rim(wheel, rw, RIM_SEGMENTS["wheel"])
    _bump_stop(asm, hull, arm, pivot)
    return wheel, arm


def _bump_stop(asm: Assembly, hull: Body, arm: Body, pivot: np.ndarray) -> None:
    """A sphere on the arm at ``bump_stop_lever_m`` from the pivot and one on the hull where it arrives
    when the wheel has risen ``design_travel_m`` above its static position: a one-sided stiff spring.

    Both spheres lie in the lateral plane of the arm's centre of mass, so the stop's force has no
    moment about the arm's long axis: at the pivot's plane (0.165 m beside the centre of the reference
    arm, model 0.6.1) it drove the arm's tilt in its bushings, the model's top mode, and the arm's free
    point mass there was 33 kg, a third of its mass (:func:`study.vehicle.contact_kernel.pair_contacts`)."""
    su = asm.spec.suspension
    lever, stop_r = su.bump_stop_lever_m, su.bump_stop_radius_m
    a0 = math.radians(su.static_arm_angle_deg)
    beta = math.asin(math.sin(a0) - su.design_travel_m / su.arm_length_m)  # arm angle below horizontal at the stop
    u0 = np.array([-math.cos(a0), 0.0, -math.sin(a0)])
    plane = pivot + np.array([0.0, arm.position[1] - pivot[1], 0.0])
    p_arm = plane + lever * u0
    p_stop = plane + lever * np.array([-math.cos(beta), 0.0, -math.sin(beta)])
    tangent = np.array([-math.sin(beta), 0.0, math.cos(beta)])
    asm.sphere(arm, p_arm - arm.position, stop_r, STOP)
    asm.sphere(hull, p_stop + 2.0 * stop_r * tangent - hull.position, stop_r, STOP, damped=True)
