"""The hull (sprung mass, turret and payload included) and its belly/glacis contact spheres."""
from __future__ import annotations

from study.vehicle import geometry
from study.vehicle.assembly import Assembly, Body
from study.vehicle.contact import HULL


def add_hull(asm: Assembly) -> Body:
    """The hull body at the assembly's origin, with its contact spheres (:func:`geometry.hull_contact_spheres`)."""
    h = asm.spec.hull
    hull = asm.body(h.mass_kg, h.inertia_kgm2, asm.origin)
    for centre in geometry.hull_contact_spheres(h):
        asm.sphere(hull, centre, h.contact_sphere_radius_m, HULL)
    return hull
