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

from dataclasses import dataclass

import numpy as np

from study.vehicle import geometry
from study.vehicle.assembly import Assembly, Body, rot_y
from study.vehicle.contact import HORN, PAD, PIN


@dataclass(frozen=True)
class PinStretch:
    """Where one pin's two bushing points sit as the track is pretensioned (pin j joins shoe j - 1 and
    shoe j): ``markers`` (on shoe j - 1, on shoe j), their body-frame positions unstretched (2, 3) [m]
    and each shoe's unit chord in its own frame (2, 3), pointing from its rear pin to its front pin.
    At stretch s [m] the point on shoe j - 1 sits s / 2 back along its chord and the one on shoe j
    s / 2 forward along its chord: the bushing, a zero-length isotropic spring between two points
    fixed in the shoes, holds k s at the assembled state and stays conservative however the shoes
    turn. (Model 0.7.0 held the stretch as the spring's offset in shoe j - 1's frame: a force with no
    matching torque, which took 24 kW from the M113's tracks at 3 m/s; see the module docstring.)"""

    markers: tuple[int, int]
    base_local_m: np.ndarray
    chord_local: np.ndarray

    def local_positions(self, stretch_m: float) -> np.ndarray:
        """The two bushing points' body-frame positions (2, 3) [m] at ``stretch_m``."""
        return self.base_local_m + 0.5 * stretch_m * np.array([-1.0, 1.0])[:, None] * self.chord_local


def add_track(asm: Assembly, yc: float) -> tuple[list[Body], list[int], list[PinStretch]]:
    """The shoes of one side (track centreline at hull-frame ``yc`` [m]) in loop order, pinned in a ring,
    the pins' connector numbers (connector i is pin i + 1) and where their bushing points go as the
    track is stretched (:meth:`~study.vehicle.builder.VehicleModel.set_pretension`)."""
    t = asm.spec.track
    centres, angles = geometry.shoe_frames(asm.geo.pins)
    shoes = [asm.body(t.mass_kg, t.inertia_kgm2, asm.origin + np.array([cx, yc, cz]), rot_y(a))
             for (cx, cz), a in zip(centres, angles)]
    for shoe in shoes:
        _shoe_spheres(asm, shoe)
    k6 = [t.pin_stiffness_npm] * 3 + [t.pin_tilt_stiffness_nmprad] * 2 + [t.pin_bend_stiffness_nmprad]
    d6 = [t.pin_damping_nspm] * 3 + [t.pin_tilt_damping_nmsprad] * 2 + [t.pin_bend_damping_nmsprad]
    pins = asm.geo.pins
    n = len(shoes)
    chords = np.roll(pins, -1, axis=0) - pins                        # shoe i's chord: pin i -> pin i + 1
    chords = np.column_stack([chords[:, 0], np.zeros(n), chords[:, 1]]) / np.linalg.norm(chords, axis=1)[:, None]
    connectors, stretches = [], []
    for i, shoe in enumerate(shoes):
        j = (i + 1) % n
        pin = asm.joint(shoe, shoes[j], asm.origin + np.array([pins[j, 0], yc, pins[j, 1]]), k6, d6)
        markers = tuple(asm.mbs.GetObject(pin)["markerNumbers"])
        base = np.array([asm.mbs.GetMarkerParameter(m, "localPosition") for m in markers], float)
        chord_local = np.array([shoe.rotation.T @ chords[i], shoes[j].rotation.T @ chords[j]])
        connectors.append(pin)
        stretches.append(PinStretch(markers, base, chord_local))
    return shoes, connectors, stretches


def _shoe_spheres(asm: Assembly, shoe: Body) -> None:
    t = asm.spec.track
    xs = t.pitch_m * ((np.arange(t.pads_per_lane) + 0.5) / t.pads_per_lane - 0.5)
    for y in (t.lane_lateral_m, -t.lane_lateral_m):
        for x in xs:
            asm.sphere(shoe, [x, y, 0.0], t.pad_radius_m, PAD)
        asm.sphere(shoe, [-0.5 * t.pitch_m, y / t.lane_lateral_m * t.pin_lateral_m, 0.0],
                   t.pin_radius_m, PIN)
    asm.sphere(shoe, [0.0, 0.0, t.horn_height_m], t.horn_radius_m, HORN)
