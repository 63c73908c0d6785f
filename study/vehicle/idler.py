"""The idler on its mounting, with the hydraulic tensioner that holds the track's tension.

On a crank (``idler.mount: crank``), the crank is an arm pivoted on the hull (a bushing stiff but about the hull y axis); the idler turns
on a bearing at its end. The tensioner is a cylinder from an anchor on the hull to the idler axle,
normal to the crank at the design position (an Exudyn ``SpringDamper``: its stiffness, damping and
compressive preload act along it, so about the pivot they act times the crank length, and its
damping acts on the idler's mass, not on the light crank alone, which the explicit step could not
hold: h c / I = 2.1 for the orifice on the crank's own inertia). The preload holds the track's static tension (:func:`study.vehicle.geometry.static_track_tension_n`;
the track's pins are assembled stretched by it, study/vehicle/track.py), so the vehicle stands with
the crank at its design angle. An upward load on the idler (a nose landing) strokes the tensioner
like the track's pull does: the idler yields on its crank against the cylinder and its orifice, as a
road wheel yields against its torsion bar and damper. Sources: idler arm and hydraulic tensioner
of a high-speed tracked vehicle (Wang, Rui, Yu and Li 2020, J. Vib. Control 26(11-12), 989-1000);
a tensioning cylinder on a gas accumulator that lets the idler recoil under shock (US patent
4,514,014). On a carrier (``idler.mount: carrier``, the M113's as Chrono models it: its
``ChTranslationalIdler``), the idler slides on the hull along x, a bushing stiff but along x and about
its axle, and the cylinder lies along x, pushing it away from the sprocket. The values are the vehicle
file's (``idler:`` block).
"""
from __future__ import annotations

import math

import numpy as np

from study.vehicle import geometry
from study.vehicle.assembly import RIM_SEGMENTS, Assembly, Body, rot_y
from study.vehicle.exu import items
from study.vehicle.inertia import crank_inertia, disc_inertia, dual_width

#: lateral extent of the crank with the idler's axle spindle, for its inertia [m] [assumed]
CRANK_SPINDLE_M = 0.3
#: length of the tensioner cylinder between its hull anchor and the idler axle [m] [assumed]
CYLINDER_LENGTH_M = 0.5


def add_idler(asm: Assembly, hull: Body, position) -> tuple[Body, int]:
    """The idler at world ``position`` [m] on its mounting (crank or carrier, tensioner from the vehicle
    file), and the tensioner's connector number."""
    idl = asm.spec.idler
    axle = np.asarray(position, float)
    idler = asm.body(idl.mass_kg, disc_inertia(idl.mass_kg, idl.radius_m, dual_width(idl)), axle)
    if idl.mount == "crank":
        push = _crank(asm, hull, idler, axle)
    else:
        push = _carrier(asm, hull, idler, axle)
    anchor = axle - CYLINDER_LENGTH_M * push
    m_hull = asm.mbs.AddMarker(items.MarkerBodyPosition(bodyNumber=hull.body, localPosition=list(anchor - hull.position)))
    m_idler = asm.mbs.AddMarker(items.MarkerBodyPosition(bodyNumber=idler.body, localPosition=[0.0, 0.0, 0.0]))
    tensioner = asm.mbs.AddObject(items.SpringDamper(
        markerNumbers=[m_hull, m_idler], referenceLength=CYLINDER_LENGTH_M, stiffness=idl.tensioner_stiffness_npm,
        damping=idl.tensioner_damping_nspm, force=-idl.tensioner_preload_n,
        visualization=items.VSpringDamper(show=False)))
    asm.rim(idler, idl, RIM_SEGMENTS["idler"])
    return idler, tensioner


def _crank(asm: Assembly, hull: Body, idler: Body, axle: np.ndarray) -> np.ndarray:
    """The crank body and its two bearings; the unit vector (3,) along which the cylinder pushes the
    idler: the crank's tangent, outboard and down (tensioning)."""
    idl = asm.spec.idler
    crank_geo = geometry.idler_crank(asm.spec, asm.geo)
    along = np.array([crank_geo.along[0], 0.0, crank_geo.along[1]])
    pivot = axle - crank_geo.length_m * along
    pitch = math.atan2(along[2], along[0])   # the crank's axis above hull x (a rotation about -y)
    crank = asm.body(idl.crank_mass_kg, crank_inertia(idl.crank_mass_kg, crank_geo.length_m, CRANK_SPINDLE_M),
                     0.5 * (pivot + axle), rot_y(-pitch))
    asm.bearing(crank, idler, axle, asm.spec.drive.bearing_damping_nmsprad)
    asm.bearing(hull, crank, pivot, asm.spec.drive.bearing_damping_nmsprad)
    return math.copysign(1.0, along[0]) * np.array([along[2], 0.0, -along[0]])


def _carrier(asm: Assembly, hull: Body, idler: Body, axle: np.ndarray) -> np.ndarray:
    """The sliding carrier: a bushing stiff but along hull x (joint y) and about the axle; the unit vector
    (3,) along which the cylinder pushes the idler: along x, away from the sprocket."""
    k6, d6 = asm.bushing_values(along_y=(0.0, 0.0), about_z=(0.0, asm.spec.drive.bearing_damping_nmsprad))
    asm.joint(hull, idler, axle, k6, d6)
    return np.array([math.copysign(1.0, asm.geo.idler_x - asm.geo.sprocket[0]), 0.0, 0.0])
