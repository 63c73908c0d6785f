"""The idler on its tensioner: a grease cylinder along the hull's x axis, preloaded away from the sprocket
(forward for a front idler, backward for a rear one)."""
from __future__ import annotations

from study.vehicle.assembly import RIM_SEGMENTS, Assembly, Body
from study.vehicle.inertia import disc_inertia, dual_width


def add_idler(asm: Assembly, hull: Body, position) -> Body:
    """The idler at world ``position`` [m]: a bushing stiff except along hull x, where the tensioner acts
    (stiffness and preload from the vehicle file, damping from its damping ratio: study/vehicle/contact.py)."""
    idl = asm.spec.idler
    idler = asm.body(idl.mass_kg, disc_inertia(idl.mass_kg, idl.radius_m, dual_width(idl)), position)
    k6, d6 = asm.bushing_values(along_y=(idl.tensioner_stiffness_npm, asm.laws.tensioner_d),
                                about_z=(0.0, asm.spec.drive.bearing_damping_nmsprad))
    # along hull x (joint y): preloaded spring pushing the idler away from the sprocket (a positive offset
    # pushes it forward: tests/unit/test_vehicle_build.py)
    away = tensioner_direction(asm.spec)
    asm.joint(hull, idler, idler.position, k6, d6,
              [0.0, away * idl.tensioner_preload_n / idl.tensioner_stiffness_npm, 0.0, 0.0, 0.0, 0.0])
    asm.rim(idler, idl, RIM_SEGMENTS["idler"])
    return idler


def tensioner_direction(spec) -> float:
    """+1 when the tensioner pushes the idler forward (a front idler), -1 backward (a rear idler) [-]."""
    return -1.0 if spec.sprocket_in_front else 1.0
