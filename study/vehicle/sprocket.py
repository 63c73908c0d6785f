"""The drive sprocket (front or rear): a hub rim under the shoe pads (the idler's discs and gap) and two rings
of teeth engaging the pin ends."""
from __future__ import annotations

import math

import numpy as np

from study.vehicle.assembly import RIM_SEGMENTS, Assembly, Body, Rim
from study.vehicle.contact import TOOTH
from study.vehicle.inertia import disc_inertia, dual_width


def add_sprocket(asm: Assembly, hull: Body, position) -> Body:
    """The sprocket at world ``position`` [m] on its axle bearing, hub rim and teeth."""
    sp = asm.spec
    sprocket = asm.body(sp.sprocket.mass_kg, disc_inertia(sp.sprocket.mass_kg, sp.sprocket_pitch_radius_m,
                                                           dual_width(sp.idler)), position)
    asm.bearing(hull, sprocket, sprocket.position, sp.drive.bearing_damping_nmsprad)
    asm.rim(sprocket, Rim(asm.geo.hub_radius, sp.idler.disc_width_m, sp.idler.gap_m), RIM_SEGMENTS["hub"],
            sp.sprocket.hub_friction)
    _teeth(asm, sprocket)
    return sprocket


def _teeth(asm: Assembly, sprocket: Body) -> None:
    """Per tooth and ring: a sphere on the pitch circle between two seated pins and a smaller tip sphere
    ``tooth_tip_height_m`` outside it (tall teeth keep the pins from riding over)."""
    sp, t = asm.spec, asm.spec.track
    rp = sp.sprocket_pitch_radius_m
    rel = asm.geo.pins - asm.geo.sprocket
    on = np.abs(np.hypot(rel[:, 0], rel[:, 1]) - rp) < 1e-6
    a_pin = math.atan2(rel[on][0, 1], rel[on][0, 0])
    r_tip = sp.sprocket.tooth_tip_radius_ratio * sp.sprocket.tooth_radius_m
    for j in range(sp.sprocket.teeth):
        a = a_pin + (j + 0.5) * 2.0 * math.pi / sp.sprocket.teeth
        for y in (t.pin_lateral_m, -t.pin_lateral_m):
            asm.sphere(sprocket, [rp * math.cos(a), y, rp * math.sin(a)], sp.sprocket.tooth_radius_m, TOOTH)
            rt = rp + sp.sprocket.tooth_tip_height_m
            asm.sphere(sprocket, [rt * math.cos(a), y, rt * math.sin(a)], r_tip, TOOTH)
