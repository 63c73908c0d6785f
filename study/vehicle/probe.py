"""Read the vehicle state from a running Exudyn system: hull motion, seat accelerations, wheel loads,
sprocket speeds, shoe positions; and impose a forward speed on the settled vehicle.

Angles (ISO 8855, x forward, y left, z up): roll about x (positive: right side down), pitch
about y (positive: nose down), yaw about z (positive: heading to the left) [rad]. "Hull frame" vectors
are world vectors rotated by R^T of the hull.
"""
from __future__ import annotations

import math

import numpy as np

from study.shared.channels import SEATS
from study.vehicle import geometry
from study.vehicle.builder import GRAVITY_MPS2, Body, VehicleModel
from study.vehicle.exu import exu

OVT = exu.OutputVariableType


class Probe:
    """Fast state access for one built model (reads the ODE2 vectors and a few outputs)."""

    def __init__(self, model: VehicleModel):
        self.m = model
        self.mbs = model.mbs
        sp = model.spec
        self.seats = [list(getattr(sp.seats, f"{seat}_m")) for seat in SEATS]
        self.shoe_idx = np.array([[b.ode2 for b in side.shoes] for side in model.sides])  # (2, N)
        self.shoe_ref = np.array([[b.position for b in side.shoes] for side in model.sides])  # (2, N, 3)
        self.pad_radius = sp.track.pad_radius_m
        self.rp = sp.sprocket_pitch_radius_m
        self.body_masses = np.array([b.mass_kg for b in model.bodies])  # (n,) [kg]
        self.body_velocity_idx = np.array([b.ode2 for b in model.bodies])[:, None] + np.arange(3)  # (n, 3)

    # -- hull -------------------------------------------------------------------------------------------
    def hull(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Hull CoM position (3,), velocity (3,) [m, m/s], rotation matrix (3, 3), angular velocity (3,) [rad/s], world."""
        n = self.m.hull.node
        g = self.mbs.GetNodeOutput
        return (np.asarray(g(n, OVT.Position)), np.asarray(g(n, OVT.Velocity)),
                np.asarray(g(n, OVT.RotationMatrix)).reshape(3, 3), np.asarray(g(n, OVT.AngularVelocity)))

    def vehicle_velocity(self) -> np.ndarray:
        """Velocity of the whole vehicle's centre of mass, world (3,) [m/s]: the momentum of every body
        over the total mass (the hull's own velocity differs while the running gear moves against it)."""
        v = np.asarray(self.mbs.systemData.GetODE2Coordinates_t())[self.body_velocity_idx]
        return self.body_masses @ v / self.body_masses.sum()

    @staticmethod
    def angles(rot: np.ndarray) -> tuple[float, float, float]:
        """(roll, pitch, yaw) [rad] of a hull rotation matrix (z-y-x Tait-Bryan)."""
        return (math.atan2(rot[2, 1], rot[2, 2]), math.asin(max(-1.0, min(1.0, -rot[2, 0]))),
                math.atan2(rot[1, 0], rot[0, 0]))

    def seat_accelerations(self, rot: np.ndarray) -> list[np.ndarray]:
        """Seat accelerations (one (3,) per seat of study.shared.channels.SEATS) in the hull frame, gravity excluded [m/s^2]."""
        out = []
        for p in self.seats:
            a = np.asarray(self.mbs.GetObjectOutputBody(self.m.hull.body, OVT.Acceleration, localPosition=p))
            out.append(rot.T @ a)
        return out

    def hull_acceleration(self) -> np.ndarray:
        """Hull CoM acceleration, world [m/s^2] (gravity excluded)."""
        return np.asarray(self.mbs.GetNodeOutput(self.m.hull.node, OVT.Acceleration))

    # -- running gear -----------------------------------------------------------------------------------
    def sprocket_omegas(self, rot: np.ndarray, omega_hull: np.ndarray) -> tuple[float, float]:
        """Left and right sprocket speeds relative to the hull about the axle [rad/s]."""
        y = rot[:, 1]
        return tuple(float(np.dot(np.asarray(self.mbs.GetNodeOutput(s.sprocket.node, OVT.AngularVelocity)) - omega_hull, y))
                     for s in self.m.sides)

    def wheel_loads(self) -> np.ndarray:
        """The vertical load each road wheel carries (2, count), left first, front first [N] (upward positive):
        its contact force from below its axle (the compiled path leaves out a slack top run lying on the
        wheel, which is no load on the suspension; the reference path gives the net vertical contact force)."""
        return np.array([self.m.contact.wheel_loads_z(side.wheels) for side in self.m.sides])

    def body_velocity(self, body: Body) -> np.ndarray:
        """World velocity of a body's node [m/s]."""
        return np.asarray(self.mbs.GetNodeOutput(body.node, OVT.Velocity))

    def wheel_position(self, body: Body) -> np.ndarray:
        """World position of a body's node [m]."""
        return np.asarray(self.mbs.GetNodeOutput(body.node, OVT.Position))

    def track_tensions(self) -> np.ndarray:
        """Tension of every track pin along the chain (2, N) [N] (pin j joins shoes j - 1 and j; its
        joint frame is the hull's at the build, so the chord (dx, dz) of shoe j - 1 is (dz, dx, 0) there)."""
        pins = self.m.geo.pins
        chord = (pins - np.roll(pins, 1, axis=0)) / self.m.spec.track.pitch_m
        out = []
        for side in self.m.sides:
            f = np.array([self.mbs.GetObjectOutput(c, OVT.ForceLocal) for c in side.pins])   # pin j+1 at row j
            ch = np.roll(chord, -1, axis=0)
            out.append(f[:, 0] * ch[:, 1] + f[:, 1] * ch[:, 0])
        return np.array(out)

    def tensioner_forces(self) -> list[float]:
        """Compressive force of each side's tensioner cylinder [N]."""
        return [-float(self.mbs.GetObjectOutput(s.tensioner, OVT.ForceLocal)) for s in self.m.sides]

    def ground_reaction_over_weight(self) -> float:
        """The vertical contact force on all bodies over the vehicle's weight [-], of the last evaluation."""
        f = self.m.contact.system_forces()
        return float(sum(f[b.ode2 + 2] for b in self.m.bodies) / (self.m.spec.total_mass_kg * GRAVITY_MPS2))

    def static_state(self) -> dict:
        """Equilibrium figures (JSON-able): road-wheel loads [N] (left, right; front first), their sum
        and the total ground reaction over the vehicle weight [-], the vertical contact force on every
        body but the shoes over those bodies' weight [-] (1 at rest whatever the track's tension, which
        adds to the road-wheel loads where the track bends round the end wheels), arm angles below
        horizontal [deg], hull CoM height [m] and pitch [rad], each side's median track tension and
        tensioner cylinder force [N]."""
        m = self.m
        pos, _, rot, _ = self.hull()
        loads = self.wheel_loads()
        f = m.contact.system_forces()
        weight = m.spec.total_mass_kg * GRAVITY_MPS2
        shoes = {b.body for side in m.sides for b in side.shoes}
        off_track = [b for b in m.bodies if b.body not in shoes]
        off_track_contact = sum(f[b.ode2 + 2] for b in off_track) / (sum(b.mass_kg for b in off_track) * GRAVITY_MPS2)
        angles = []
        for side in m.sides:
            row = []
            for w, (xp, zp) in zip(side.wheels, m.geo.pivots):
                d = rot.T @ (self.wheel_position(w) - pos)
                row.append(math.degrees(math.atan2(zp - d[2], xp - d[0])))
            angles.append(row)
        return {"wheel_loads_n": loads.tolist(), "wheel_load_sum_over_weight": float(loads.sum() / weight),
                "ground_reaction_over_weight": self.ground_reaction_over_weight(),
                "off_track_contact_over_weight": float(off_track_contact), "arm_angles_deg": angles,
                "hull_height_m": float(pos[2]), "pitch_rad": self.angles(rot)[1], "weight_n": weight,
                "track_tension_n": np.median(self.track_tensions(), axis=1).tolist(),
                "tensioner_force_n": self.tensioner_forces()}

    def shoe_positions(self) -> np.ndarray:
        """Shoe centres (2, N, 3), world [m]."""
        q = self.mbs.systemData.GetODE2Coordinates()
        idx = self.shoe_idx[..., None] + np.arange(3)
        return self.shoe_ref + q[idx]


def impose_forward_speed(model: VehicleModel, speed_mps: float) -> None:
    """Set the current state as initial state with every body moving as in steady driving at
    ``speed_mps`` along the hull's x: every body translates with the hull (hull, arms, the idler's
    crank), wheels roll, the track circulates (each shoe moves towards its predecessor's place:
    relative speed ``speed_mps`` along the loop)."""
    mbs, sp = model.mbs, model.spec
    q = np.asarray(mbs.systemData.GetODE2Coordinates())
    v = np.zeros_like(q)
    rot_h = np.asarray(mbs.GetNodeOutput(model.hull.node, OVT.RotationMatrix)).reshape(3, 3)
    vx = speed_mps * rot_h[:, 0]
    y_h = rot_h[:, 1]

    def set_body(b: Body, vel: np.ndarray, omega_world: np.ndarray):
        r = np.asarray(mbs.GetNodeOutput(b.node, OVT.RotationMatrix)).reshape(3, 3)
        v[b.ode2:b.ode2 + 3] = vel
        v[b.ode2 + 3:b.ode2 + 6] = r.T @ omega_world

    for body in model.bodies:
        set_body(body, vx, np.zeros(3))
    p = sp.track.pitch_m
    idler_wrap = geometry.wrap_radius(sp.idler.radius_m, sp.track.pad_radius_m, p)
    for side in model.sides:
        set_body(side.sprocket, vx, y_h * speed_mps / sp.sprocket_pitch_radius_m)
        set_body(side.idler, vx, y_h * speed_mps / idler_wrap)
        for w in side.wheels:
            set_body(w, vx, y_h * speed_mps / sp.road_wheels.radius_m)
        for r in side.rollers:
            set_body(r, vx, y_h * speed_mps / sp.support_rollers.radius_m)
        pos = np.array([mbs.GetNodeOutput(s.node, OVT.Position) for s in side.shoes])
        rots = [np.asarray(mbs.GetNodeOutput(s.node, OVT.RotationMatrix)).reshape(3, 3) for s in side.shoes]
        ang = np.unwrap([math.atan2(r[0, 2], r[0, 0]) for r in rots])
        n = len(side.shoes)
        for i, s in enumerate(side.shoes):
            prev, nxt = (i - 1) % n, (i + 1) % n
            dv = speed_mps * (pos[prev] - pos[nxt]) / (2.0 * p)
            da = math.remainder(ang[prev] - ang[nxt], 2.0 * math.pi)
            set_body(s, vx + dv, y_h * speed_mps * da / (2.0 * p))
    mbs.systemData.SetODE2Coordinates(q, configuration=exu.ConfigurationType.Initial)
    mbs.systemData.SetODE2Coordinates_t(v, configuration=exu.ConfigurationType.Initial)


def set_drive_torques(model: VehicleModel, left_nm: float, right_nm: float) -> None:
    """Sprocket drive torques [N m] (positive drives forward), reacted on the hull."""
    mbs = model.mbs
    for side, tq in zip(model.sides, (left_nm, right_nm)):
        mbs.SetLoadParameter(side.sprocket_load, "loadVector", [0.0, tq, 0.0])
        mbs.SetLoadParameter(side.hull_load, "loadVector", [0.0, -tq, 0.0])


def start_from_current(model: VehicleModel) -> None:
    """Make the current state the initial one (Exudyn's solver starts every call from the initial
    configuration)."""
    sd = model.mbs.systemData
    sd.SetODE2Coordinates(sd.GetODE2Coordinates(), configuration=exu.ConfigurationType.Initial)
    sd.SetODE2Coordinates_t(sd.GetODE2Coordinates_t(), configuration=exu.ConfigurationType.Initial)


def set_coordinates(model: VehicleModel, q: np.ndarray) -> bool:
    """Start the system from the ODE2 coordinates ``q`` (a stored settled state); False if they do not fit."""
    mbs = model.mbs
    if len(q) != mbs.systemData.ODE2Size():
        return False
    for config in (exu.ConfigurationType.Initial, exu.ConfigurationType.Current):
        mbs.systemData.SetODE2Coordinates(q, configuration=config)
    return True
