"""A closed chain of rigid track shoes joined by pin bushings, with their contact spheres.

Per shoe: ``pads_per_lane`` pad spheres in each wheel lane (on rims and ground), a pin-end sphere at
each side engaging the sprocket teeth, and a guide-horn sphere between the dual discs. The chain is
closed unstretched at the design geometry; settling stretches its pins to the static track tension the
idler's tensioner holds (:func:`study.vehicle.geometry.static_track_tension_n`), in steps
(:func:`study.vehicle.builder.settle_pretension`): a chain closed unstretched on its 1e7 N/m pins
would need the idler 0.15 m further out to reach 30 kN, and one assembled at full tension before its
pads bear on the wheels jumps sprocket teeth in the first milliseconds (measured).
"""
from __future__ import annotations

import numpy as np

from study.vehicle import geometry
from study.vehicle.assembly import Assembly, Body, rot_y
from study.vehicle.contact import HORN, PAD, PIN


def add_track(asm: Assembly, yc: float) -> tuple[list[Body], list[int]]:
    """The shoes of one side (track centreline at hull-frame ``yc`` [m]) in loop order, pinned in a ring,
    and the pins' connector numbers (their stretch is set by :meth:`~study.vehicle.builder.VehicleModel.set_pretension`)."""
    t = asm.spec.track
    centres, angles = geometry.shoe_frames(asm.geo.pins)
    shoes = [asm.body(t.mass_kg, t.inertia_kgm2, asm.origin + np.array([cx, yc, cz]), rot_y(a))
             for (cx, cz), a in zip(centres, angles)]
    for shoe in shoes:
        _shoe_spheres(asm, shoe)
    k6 = [t.pin_stiffness_npm] * 3 + [t.pin_tilt_stiffness_nmprad] * 2 + [t.pin_bend_stiffness_nmprad]
    d6 = [t.pin_damping_nspm] * 3 + [t.pin_tilt_damping_nmsprad] * 2 + [t.pin_bend_damping_nmsprad]
    pins = asm.geo.pins
    connectors = []
    for i, shoe in enumerate(shoes):
        j = (i + 1) % len(shoes)
        connectors.append(asm.joint(shoe, shoes[j], asm.origin + np.array([pins[j, 0], yc, pins[j, 1]]), k6, d6))
    return shoes, connectors


def pin_offsets(spec, geo, tension_n: float) -> np.ndarray:
    """The spring offsets (N, 6) of the pins (pin j joins shoe j - 1 and shoe j) that hold ``tension_n``
    [N] at the assembled state: the spring is unstretched T / k back along the chord of shoe j - 1.
    The joint frame is the hull's at the build (:data:`~study.vehicle.assembly.JOINT_FRAME`: x vertical,
    y longitudinal, z the axle), so the chord (dx, dz) is (dz, dx, 0) there."""
    pins = geo.pins
    chord = (pins - np.roll(pins, 1, axis=0)) / spec.track.pitch_m   # shoe j-1's chord, ending at pin j
    stretch = tension_n / spec.track.pin_stiffness_npm
    out = np.zeros((len(pins), 6))
    out[:, 0], out[:, 1] = -stretch * chord[:, 1], -stretch * chord[:, 0]
    return out


def _shoe_spheres(asm: Assembly, shoe: Body) -> None:
    t = asm.spec.track
    xs = t.pitch_m * ((np.arange(t.pads_per_lane) + 0.5) / t.pads_per_lane - 0.5)
    for y in (t.lane_lateral_m, -t.lane_lateral_m):
        for x in xs:
            asm.sphere(shoe, [x, y, 0.0], t.pad_radius_m, PAD)
        asm.sphere(shoe, [-0.5 * t.pitch_m, y / t.lane_lateral_m * t.pin_lateral_m, 0.0],
                   t.pin_radius_m, PIN)
    asm.sphere(shoe, [0.0, 0.0, t.horn_height_m], t.horn_radius_m, HORN)
