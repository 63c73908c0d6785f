"""Vehicle file model (``scenarios/vehicles/*.yaml``): every parameter of the multibody model.

Frames and conventions: the hull frame has its origin at the hull's centre of mass, x forward,
y to the left, z up. Positions of axles and pivots are given in the hull frame for the static
(design) position of the vehicle standing on level ground; the left side is given, the right side
is its mirror image (y -> -y). Lengths in metres, masses in kilograms, angles in degrees (``_deg``),
stiffnesses in N/m (``_npm``) or N m/rad (``_nmprad``), damping in N s/m (``_nspm``) or
N m s/rad (``_nmsprad``).
"""
from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from study.config.base import StrictModel

# Bounds of the vehicle's parameters: far beyond any tracked vehicle, so a value outside is a typing
# error (a hull of 1e30 kg), not a design. SI units.
#: heaviest hull, turret and payload [kg] (the heaviest tank built weighed 188 t in all)
MAX_HULL_MASS_KG = 200_000.0
#: heaviest single part: a wheel pair, an arm, a sprocket, a shoe [kg]
MAX_PART_MASS_KG = 20_000.0
#: largest length or position in the hull frame [m]
MAX_DIMENSION_M = 50.0
#: stiffest spring, translational [N/m] or rotational [N m/rad], or modulus [Pa] (steel: 8e10 Pa)
MAX_STIFFNESS = 1e12
#: strongest damper [N s/m or N m s/rad]
MAX_DAMPING = 1e9
#: largest force [N] or torque [N m]
MAX_FORCE = 1e8
#: largest engine power [W]
MAX_POWER_W = 1e8
#: largest Coulomb friction coefficient [-]
MAX_FRICTION = 2.0


class Hull(StrictModel):
    """The hull (sprung mass) with everything rigidly fixed to it."""

    mass_kg: float = Field(..., gt=0, le=MAX_HULL_MASS_KG, description="Hull mass, turret and payload included [kg].")
    inertia_kgm2: tuple[float, float, float] = Field(
        ..., description="Principal moments of inertia about the hull CoM (roll x, pitch y, yaw z) [kg m^2].")
    length_m: float = Field(..., gt=0, le=MAX_DIMENSION_M,
                            description="Hull length, used for the belly/nose contact spheres [m].")
    centre_x_m: float = Field(
        0.0, ge=-MAX_DIMENSION_M, le=MAX_DIMENSION_M,
        description="x of the middle of the hull's length in the hull frame [m]: the hull spans centre_x_m -+ "
        "length_m / 2 (0: the centre of mass at mid-length).")
    width_m: float = Field(..., gt=0, le=MAX_DIMENSION_M, description="Hull width between the tracks' inner edges [m].")
    belly_z_m: float = Field(..., ge=-MAX_DIMENSION_M, le=MAX_DIMENSION_M,
                             description="Height of the hull bottom plate in the hull frame [m].")
    nose_top_z_m: float = Field(..., ge=-MAX_DIMENSION_M, le=MAX_DIMENSION_M,
                                description="Height of the top of the nose (front plate) in the hull frame [m].")
    glacis_bottom_x_m: float = Field(
        ..., ge=-MAX_DIMENSION_M, le=MAX_DIMENSION_M,
        description="Where the belly ends and the sloped lower front plate (glacis) rises to the nose top at the "
        "hull front, x in the hull frame [m]. Behind the front idler or sprocket, so the track, not the hull, meets "
        "a wall first.")
    contact_sphere_radius_m: float = Field(0.1, gt=0, le=MAX_DIMENSION_M,
                                           description="Radius of the hull/ground contact spheres [m].")
    contact_sphere_spacing_m: float = Field(0.5, gt=0, le=MAX_DIMENSION_M,
                                            description="Spacing of the hull/ground contact spheres [m].")
    glacis_sphere_spacing_m: float | None = Field(
        None, gt=0, le=MAX_DIMENSION_M,
        description="Spacing of the contact spheres up the lower glacis [m] (None: contact_sphere_spacing_m). "
        "At the sphere radius or below, the spheres overlap and an obstacle edge meets a closed plate instead of the "
        "gaps between sphere rows.")
    belly_row_spacing_m: float | None = Field(
        None, gt=0, le=MAX_DIMENSION_M,
        description="Spacing of the rows of contact spheres along the belly [m] (None: contact_sphere_spacing_m; "
        "across the belly the spacing stays contact_sphere_spacing_m). At the sphere radius or below, a wall's or a "
        "trench's edge meets a closed belly wherever it lies along the hull, not only where a row happens to be.")


class Suspension(StrictModel):
    """Torsion-bar swing arms (trailing), one per road wheel, identical on all stations but for the damper.

    The bar's stiffness is given either by the bar (``torsion_bar_diameter_m``, ``torsion_bar_length_m`` and
    ``shear_modulus_pa``) or directly (``torsion_bar_stiffness_nmprad``), not both."""

    torsion_bar_diameter_m: float | None = Field(None, gt=0, le=MAX_DIMENSION_M,
                                                 description="Equivalent torsion bar diameter d [m].")
    torsion_bar_length_m: float | None = Field(None, gt=0, le=MAX_DIMENSION_M,
                                               description="Equivalent torsion bar length L [m].")
    shear_modulus_pa: float | None = Field(None, gt=0, le=MAX_STIFFNESS,
                                           description="Shear modulus G of the bar steel [Pa].")
    torsion_bar_stiffness_nmprad: float | None = Field(
        None, gt=0, le=MAX_STIFFNESS,
        description="Torsional stiffness of the bar at the arm pivot [N m/rad], instead of d, L and G.")
    arm_length_m: float = Field(..., gt=0, le=MAX_DIMENSION_M, description="Swing arm length, pivot to wheel axle [m].")
    arm_mass_kg: float = Field(..., gt=0, description="Swing arm mass [kg].")
    static_arm_angle_deg: float = Field(
        ..., ge=-180, le=180,
        description="Design static arm angle, wheel below the pivot, measured below the horizontal [deg].")
    installation_angle_deg: float = Field(
        ..., ge=-180, le=180,
        description="Arm angle at which the bar is torque-free (initial installation angle), below horizontal [deg].")
    damper_nmsprad: list[float] = Field(
        ..., min_length=1,
        description="Rotary damper coefficient per station, front to rear (one value: all; 0: a station without "
        "a damper) [N m s/rad].")
    design_travel_m: float = Field(..., gt=0, le=MAX_DIMENSION_M,
                                   description="Design dynamic travel of the wheel from static to the bump stop [m].")
    bump_stop_stiffness_npm: float = Field(
        5e7, gt=0, le=MAX_STIFFNESS, description="Stiffness of the bump stop contact at its lever (one-sided) [N/m].")
    bump_stop_lever_m: float = Field(0.2, gt=0, le=MAX_DIMENSION_M,
                                     description="Distance of the bump stop contact point from the pivot [m].")
    bump_stop_radius_m: float = Field(0.03, gt=0, le=MAX_DIMENSION_M,
                                      description="Radius of the two bump-stop contact spheres [m].")
    arm_crank_m: float = Field(
        0.15, ge=0, le=MAX_DIMENSION_M,
        description="Lateral crank of the swing arm between the wheel's inner disc and the pivot [m].")
    bump_stop_restitution: float = Field(
        0.5, gt=0, le=1, description="Coefficient of restitution of the bump stop (elastomer) against the wheel and arm "
        "reduced to its lever [-] (study/vehicle/contact.py).")

    @model_validator(mode="after")
    def _check(self):
        bar = (self.torsion_bar_diameter_m, self.torsion_bar_length_m, self.shear_modulus_pa)
        given = self.torsion_bar_stiffness_nmprad is not None
        if given and any(v is not None for v in bar):
            raise ValueError("give either torsion_bar_stiffness_nmprad or the bar (torsion_bar_diameter_m, "
                             "torsion_bar_length_m, shear_modulus_pa), not both")
        if not given and any(v is None for v in bar):
            raise ValueError("the torsion bar needs torsion_bar_diameter_m, torsion_bar_length_m and shear_modulus_pa "
                             "(or torsion_bar_stiffness_nmprad instead of all three)")
        if any(v < 0 for v in self.damper_nmsprad):
            raise ValueError("damper_nmsprad values must be 0 or more")
        return self

    @property
    def torsion_stiffness_nmprad(self) -> float:
        """The given stiffness, or k = pi d^4 G / (32 L) of the bar [N m/rad] (paper, eq. of the torsion bar)."""
        if self.torsion_bar_stiffness_nmprad is not None:
            return self.torsion_bar_stiffness_nmprad
        return math.pi * self.torsion_bar_diameter_m ** 4 * self.shear_modulus_pa / (32.0 * self.torsion_bar_length_m)

    def damper_at(self, station: int) -> float:
        """Damper coefficient of station ``station`` (0 = front) [N m s/rad]."""
        return self.damper_nmsprad[station] if len(self.damper_nmsprad) > 1 else self.damper_nmsprad[0]


class DualWheel(StrictModel):
    """A dual wheel (two discs with a gap for the guide horns): road wheel, idler, roller or hub."""

    radius_m: float = Field(..., gt=0, le=MAX_DIMENSION_M, description="Rim radius [m].")
    mass_kg: float = Field(..., gt=0, le=MAX_PART_MASS_KG, description="Mass of the pair [kg].")
    disc_width_m: float = Field(..., gt=0, le=MAX_DIMENSION_M, description="Width of one disc [m].")
    gap_m: float = Field(..., gt=0, le=MAX_DIMENSION_M, description="Gap between the two discs (horn channel) [m].")


class RoadWheels(DualWheel):
    """Road wheels: ``count`` per side on torsion-bar arms."""

    count: int = Field(6, ge=2, le=20, description="Road wheels per side [-].")
    x_m: list[float] = Field(..., description="Static axle x positions in the hull frame, front to rear [m].")
    z_m: float = Field(..., ge=-MAX_DIMENSION_M, le=MAX_DIMENSION_M,
                       description="Static axle height in the hull frame [m].")

    @model_validator(mode="after")
    def _check(self):
        if len(self.x_m) != self.count:
            raise ValueError(f"x_m has {len(self.x_m)} entries, count is {self.count}")
        if any(a <= b for a, b in zip(self.x_m, self.x_m[1:])):
            raise ValueError("x_m must decrease from front to rear")
        return self


class Sprocket(StrictModel):
    """Drive sprocket at one end of the track (front or rear, by its x against the idler's): a hub dual wheel
    carrying the shoes plus two rings of teeth."""

    x_m: float = Field(..., ge=-MAX_DIMENSION_M, le=MAX_DIMENSION_M, description="Axle x in the hull frame [m].")
    z_m: float = Field(..., ge=-MAX_DIMENSION_M, le=MAX_DIMENSION_M, description="Axle height in the hull frame [m].")
    teeth: int = Field(..., ge=6, le=100,
                       description="Number of teeth per ring [-]; with the shoe pitch it fixes the pitch radius.")
    mass_kg: float = Field(..., gt=0, le=MAX_PART_MASS_KG, description="Sprocket mass [kg].")
    tooth_radius_m: float = Field(..., gt=0, le=MAX_DIMENSION_M,
                                  description="Radius of a tooth contact sphere at the pitch circle [m].")
    tooth_tip_height_m: float = Field(
        ..., gt=0, le=MAX_DIMENSION_M, description="Radial height of the tooth-tip sphere above the pitch circle [m].")
    hub_clearance_m: float = Field(0.003, ge=0, le=MAX_DIMENSION_M,
                                   description="Radial clearance of the hub rim under the shoe pads [m].")
    tooth_tip_radius_ratio: float = Field(
        0.8, gt=0, le=1, description="Radius of a tooth-tip sphere over the pitch-circle tooth sphere's [-].")
    hub_friction: float | None = Field(
        None, ge=0, le=MAX_FRICTION,
        description="Coulomb coefficient of the shoe pads and guide horns on the hub rim [-]; omitted: the road "
        "wheels' (contact.wheel_friction, contact.horn_friction). The hub seats the track where a real "
        "sprocket's tooth roots seat its pins; under the track's changing tension the shoes creep on it, and "
        "friction there turns that creep into heat (the compiled contact path only; GeneralContact keeps one "
        "coefficient per material pair).")


class Idler(DualWheel):
    """The idler on its mounting, at the other end of the track from the sprocket, with the tensioner
    that holds the track's tension.

    ``mount: crank`` (a high-speed vehicle's idler arm): an arm pivoted on the hull whose rotation a
    hydraulic tensioner resists. The crank runs from its pivot to the idler axle at ``crank_angle_deg``
    above the horizontal, the pivot inboard along the hull's x (behind a front idler, ahead of a rear
    one) and below the axle, so that the track's pull on the idler and an upward load on it (a nose
    landing) both stroke the tensioner. The tensioner cylinder acts on the crank at the idler axle,
    normal to the crank: its stiffness, preload and damping along the cylinder act about the pivot
    times the crank length squared.

    ``mount: carrier`` (the M113's, as Chrono models it): a carrier sliding on the hull along its x
    axis, the tensioner cylinder along x pushing the idler away from the sprocket; the idler is rigid
    vertically (study/vehicle/idler.py)."""

    x_m: float = Field(..., ge=-MAX_DIMENSION_M, le=MAX_DIMENSION_M,
                       description="Nominal axle x in the hull frame; the loop closure moves it forward/back [m].")
    z_m: float = Field(..., ge=-MAX_DIMENSION_M, le=MAX_DIMENSION_M, description="Axle height in the hull frame [m].")
    mount: Literal["crank", "carrier"] = Field(
        "crank", description="How the idler is held: 'crank' (an arm pivoted on the hull, the tensioner normal to "
        "it) or 'carrier' (sliding along the hull's x, the tensioner along x).")
    crank_length_m: float | None = Field(
        None, gt=0, le=MAX_DIMENSION_M, description="Crank length, pivot to idler axle [m] (mount 'crank' only).")
    crank_angle_deg: float | None = Field(
        None, gt=0, lt=90, description="Angle of the crank (pivot to idler axle) above the horizontal at the design "
        "position; the pivot lies below the axle and inboard of it along x [deg] (mount 'crank' only).")
    crank_mass_kg: float | None = Field(
        None, gt=0, le=MAX_PART_MASS_KG, description="Crank mass with its axle spindle [kg] (mount 'crank' only).")
    tensioner_stiffness_npm: float = Field(
        ..., gt=0, le=MAX_STIFFNESS, description="Stiffness of the tensioner along its cylinder [N/m] (a hydraulic "
        "cylinder on a gas accumulator: n p A^2 / V).")
    tensioner_preload_n: float = Field(
        ..., gt=0, le=MAX_FORCE, description="Tensioner cylinder force at the design position [N] (charge pressure "
        "times piston area); it sets the static track tension through the crank (study/vehicle/geometry.py).")
    tensioner_damping_nspm: float = Field(
        ..., ge=0, le=MAX_DAMPING, description="Damping of the tensioner along its cylinder [N s/m] (the orifice "
        "between cylinder and accumulator, linearised).")

    @model_validator(mode="after")
    def _check_mount(self):
        crank = {"crank_length_m": self.crank_length_m, "crank_angle_deg": self.crank_angle_deg,
                 "crank_mass_kg": self.crank_mass_kg}
        if self.mount == "crank":
            missing = [k for k, v in crank.items() if v is None]
            if missing:
                raise ValueError(f"an idler on a crank needs {', '.join(missing)}")
        else:
            given = [k for k, v in crank.items() if v is not None]
            if given:
                raise ValueError(f"{', '.join(given)} belong to mount 'crank', not to mount '{self.mount}'")
        return self

    @property
    def crank_mass_or_zero_kg(self) -> float:
        """The crank's mass, 0 on a carrier (whose mass is the idler body's) [kg]."""
        return self.crank_mass_kg if self.mount == "crank" else 0.0


class SupportRollers(DualWheel):
    """Support (return) rollers under the top run of the track (a vehicle without them leaves the block out)."""

    x_m: list[float] = Field(..., description="Axle x positions in the hull frame, front to rear [m] (no rollers: "
                             "leave the support_rollers block out).")
    z_m: float = Field(..., ge=-MAX_DIMENSION_M, le=MAX_DIMENSION_M, description="Axle height in the hull frame [m].")

    @model_validator(mode="after")
    def _check(self):
        if not self.x_m:
            raise ValueError("x_m lists no roller: for a vehicle without support rollers leave the support_rollers "
                             "block out")
        return self


class Track(StrictModel):
    """A closed chain of rigid shoes joined by pins (stiff bushings), one per side."""

    shoes: int = Field(..., ge=10, le=500, description="Shoes per track [-].")
    pitch_m: float = Field(..., gt=0, le=MAX_DIMENSION_M, description="Pin-to-pin distance (shoe pitch) [m].")
    width_m: float = Field(..., gt=0, le=MAX_DIMENSION_M, description="Shoe width [m].")
    mass_kg: float = Field(..., gt=0, le=MAX_PART_MASS_KG, description="Mass of one shoe with its pins [kg].")
    inertia_kgm2: tuple[float, float, float] = Field(
        ...,
        description="Principal moments of inertia of one shoe (x along the chain, y the pin axis, z normal) [kg m^2].")
    pad_radius_m: float = Field(..., gt=0, le=MAX_DIMENSION_M,
                                description="Radius of the pad contact spheres; the pad surface lies this far from the pin line [m].")
    pads_per_lane: int = Field(2, ge=1, le=10,
                               description="Pad spheres per wheel lane and shoe, spread along the shoe [-].")
    horn_radius_m: float = Field(..., gt=0, le=MAX_DIMENSION_M, description="Radius of the guide horn sphere [m].")
    horn_height_m: float = Field(..., gt=0, le=MAX_DIMENSION_M,
                                 description="Height of the horn sphere centre above the pin line (towards the wheels) [m].")
    pin_radius_m: float = Field(..., gt=0, le=MAX_DIMENSION_M,
                                description="Radius of the pin-end spheres that engage the sprocket teeth [m].")
    pin_lateral_m: float = Field(..., gt=0, le=MAX_DIMENSION_M,
                                 description="Lateral distance of the pin-end spheres from the track centreline [m].")
    lane_lateral_m: float = Field(..., gt=0, le=MAX_DIMENSION_M,
                                  description="Lateral distance of each wheel lane (disc centre) from the track centreline [m].")
    gauge_m: float = Field(..., gt=0, le=MAX_DIMENSION_M, description="Distance between the two track centrelines [m].")
    pin_stiffness_npm: float = Field(..., gt=0, le=MAX_STIFFNESS,
                                     description="Translational stiffness of a pin bushing [N/m].")
    pin_damping_nspm: float = Field(..., ge=0, le=MAX_DAMPING,
                                    description="Translational damping of a pin bushing [N s/m].")
    pin_tilt_stiffness_nmprad: float = Field(
        ..., gt=0, le=MAX_STIFFNESS,
        description="Rotational stiffness of a pin bushing about the two axes normal to the pin [N m/rad].")
    pin_tilt_damping_nmsprad: float = Field(..., ge=0, le=MAX_DAMPING,
                                            description="Rotational damping about the two axes normal to the pin [N m s/rad].")
    pin_bend_stiffness_nmprad: float = Field(
        ..., ge=0, le=MAX_STIFFNESS, description="Rotational stiffness about the pin axis (rubber bushing) [N m/rad].")
    pin_bend_damping_nmsprad: float = Field(..., ge=0, le=MAX_DAMPING,
                                            description="Rotational damping about the pin axis [N m s/rad].")


class Bushings(StrictModel):
    """Penalty joints standing in for the revolute/sliding joints (the explicit solver has no
    constraints): axle bearings of wheels, rollers, sprocket and idler, and the arm pivots."""

    translational_stiffness_npm: float = Field(..., gt=0, le=MAX_STIFFNESS,
                                               description="Stiffness of every constrained translation [N/m].")
    translational_damping_nspm: float = Field(..., ge=0, le=MAX_DAMPING,
                                              description="Damping of every constrained translation [N s/m].")
    tilt_stiffness_nmprad: float = Field(..., gt=0, le=MAX_STIFFNESS,
                                         description="Stiffness of the two constrained rotations [N m/rad].")
    tilt_damping_nmsprad: float = Field(..., ge=0, le=MAX_DAMPING,
                                        description="Damping of the two constrained rotations [N m s/rad].")


class Drive(StrictModel):
    """Engine/transmission as seen at the sprockets, and the hull speed controller."""

    engine_power_w: float = Field(..., gt=0, le=MAX_POWER_W,
                                  description="Power available at both sprockets together [W].")
    max_sprocket_torque_nm: float = Field(..., gt=0, le=MAX_FORCE,
                                          description="Torque limit of one sprocket (both signs) [N m].")
    speed_gain_nspm: float = Field(
        ..., gt=0, le=MAX_DAMPING, description="Proportional gain: total tractive force per speed error [N s/m].")
    speed_integral_gain_npm: float = Field(
        ..., ge=0, le=MAX_STIFFNESS,
        description="Integral gain: total tractive force per integrated speed error [N/m].")
    yaw_gain_nmprad: float = Field(..., ge=0, le=MAX_STIFFNESS,
                                   description="Left/right torque difference per yaw angle error [N m/rad].")
    yaw_rate_gain_nmsprad: float = Field(..., ge=0, le=MAX_DAMPING,
                                         description="Left/right torque difference per yaw rate [N m s/rad].")
    lane_gain_radpm: float = Field(
        0.02, ge=0, le=10,
        description="Heading correction per metre of lateral drift from the start line (driver) [rad/m].")
    torque_filter_s: float = Field(0.02, gt=0, le=10, description="Time constant of the first-order torque filter [s].")
    bearing_damping_nmsprad: float = Field(
        50.0, ge=0, le=MAX_DAMPING,
        description="Viscous bearing damping of every wheel, roller and sprocket about its axle [N m s/rad].")


class Contact(StrictModel):
    """Penalty contact parameters (Exudyn GeneralContact: linear spring + damper, regularised Coulomb).

    Damping is not given in N s/m: each pair's damping follows from its coefficient of restitution and
    the effective mass the contact acts on (:mod:`study.vehicle.contact`)."""

    wheel_stiffness_npm: float = Field(..., gt=0, le=MAX_STIFFNESS,
                                       description="Stiffness of one pad/wheel contact (serial sum of both sides) [N/m].")
    wheel_restitution: float = Field(
        ..., gt=0, le=1, description="Coefficient of restitution of the road-wheel tyre on a shoe [-]; with the pad's "
        "effective mass it gives the pad/wheel damping (study/vehicle/contact.py).")
    ground_stiffness_npm: float = Field(..., gt=0, le=MAX_STIFFNESS,
                                        description="Stiffness of one pad/ground contact [N/m].")
    ground_restitution: float = Field(
        ..., gt=0, le=1, description="Coefficient of restitution of a shoe pad on the ground [-] (pad/ground damping).")
    tooth_stiffness_npm: float = Field(..., gt=0, le=MAX_STIFFNESS,
                                       description="Stiffness of one pin/tooth contact [N/m].")
    tooth_restitution: float = Field(
        ..., gt=0, le=1, description="Coefficient of restitution of a track pin on a sprocket tooth (steel on steel) [-].")
    hull_stiffness_npm: float = Field(..., gt=0, le=MAX_STIFFNESS,
                                      description="Stiffness of one hull/ground contact sphere [N/m].")
    hull_restitution: float = Field(
        ..., gt=0, le=1, description="Coefficient of restitution of the steel hull on the ground or an obstacle [-]; "
        "the effective mass is the vehicle's share per sphere of a row across the hull.")
    wheel_friction: float = Field(0.3, ge=0, le=MAX_FRICTION, description="Shoe pad/wheel rim Coulomb coefficient [-].")
    horn_friction: float = Field(0.3, ge=0, le=MAX_FRICTION,
                                 description="Guide horn/wheel disc face Coulomb coefficient [-].")
    hull_friction: float = Field(0.5, ge=0, le=MAX_FRICTION, description="Hull/ground Coulomb coefficient [-].")
    ground_friction_decay_spm: float = Field(
        0.0, ge=0, le=10.0,
        description="Paper's slip law mu(v) = mu_s exp(-c v) of the pads on the ground: constant c [s/m] (its value "
        "lost in the paper). Applied by the compiled contact path (solver.contact 'vehicle'); Exudyn's GeneralContact "
        "has one Coulomb coefficient per material pair, so a run on it refuses a value other than 0.")
    wheel_contact_exponent: float = Field(
        1.5, ge=1.0, le=3.0,
        description="Exponent n of the pad/wheel law F = K d^n (compiled path): 1.5, Hertz's point contact of the "
        "pad sphere on the rubber tyre; K is set so that the tangent stiffness at a pad's static share of the "
        "wheel load is wheel_stiffness_npm [-].")
    ground_contact_exponent: float = Field(
        1.0, ge=1.0, le=3.0, description="Exponent n of the pad/ground law F = k d^n (compiled path) [-].")
    restitution_impact_speed_mps: float = Field(
        1.0, gt=0, le=20.0,
        description="Impact speed at which every pair's coefficient of restitution is stated (compiled path): a "
        "Hunt-Crossley contact returns e of that impact whatever mass it stops, and more of a slower one [m/s].")


class Seats(StrictModel):
    """Occupant seat reference points (hull frame) where accelerations are measured."""

    driver_m: tuple[float, float, float] = Field(...,
                                                 description="Driver seat position (x, y, z) in the hull frame [m].")
    gunner_m: tuple[float, float, float] = Field(...,
                                                 description="Gunner seat position (x, y, z) in the hull frame [m].")


class VehicleSpec(StrictModel):
    """A tracked vehicle: every parameter of the multibody model, units in the key names."""

    kind: Literal["vehicle"] = Field("vehicle", description="File kind marker: 'vehicle'.")
    name: str = Field(..., description="Vehicle name.")
    description: str = Field("", description="Free text.")
    hull: Hull
    suspension: Suspension
    road_wheels: RoadWheels
    sprocket: Sprocket
    idler: Idler
    support_rollers: SupportRollers | None = Field(
        None, description="Support rollers; left out (or null): none, the top run spans from sprocket to idler.")
    track: Track
    bushings: Bushings
    drive: Drive
    contact: Contact
    seats: Seats

    @model_validator(mode="after")
    def _check(self):
        n = len(self.suspension.damper_nmsprad)
        if n not in (1, self.road_wheels.count):
            raise ValueError(f"suspension.damper_nmsprad needs 1 or {self.road_wheels.count} values, not {n}")
        if not self.contact.wheel_stiffness_npm < self.contact.ground_stiffness_npm:
            raise ValueError("contact.wheel_stiffness_npm must be below ground_stiffness_npm (pad spheres are "
                             "shared: their own stiffness is the ground value, see study/vehicle/builder.py)")
        front, rear = max(self.idler.x_m, self.sprocket.x_m), min(self.idler.x_m, self.sprocket.x_m)
        if not front > self.road_wheels.x_m[0] > self.road_wheels.x_m[-1] > rear:
            raise ValueError("expected the idler and the sprocket at the two ends of the track, the road wheels "
                             f"between them in x: front {front} > road wheels {self.road_wheels.x_m[0]} .. "
                             f"{self.road_wheels.x_m[-1]} > rear {rear}")
        return self

    @property
    def sprocket_in_front(self) -> bool:
        """Whether the sprocket is the front end of the track (the idler then the rear one)."""
        return self.sprocket.x_m > self.idler.x_m

    @property
    def roller_x_m(self) -> list[float]:
        """Support roller axle x positions, front to rear [m]; empty without support rollers."""
        return [] if self.support_rollers is None else list(self.support_rollers.x_m)

    @property
    def sprocket_pitch_radius_m(self) -> float:
        """Pitch radius of the sprocket, p / (2 sin(pi / teeth)) [m]."""
        return self.track.pitch_m / (2.0 * math.sin(math.pi / self.sprocket.teeth))

    @property
    def running_gear_mass_kg(self) -> float:
        """Mass of both sides' wheels, arms, sprockets, idlers, rollers and tracks [kg]."""
        rw, s = self.road_wheels, self.suspension
        side = (rw.count * (rw.mass_kg + s.arm_mass_kg) + self.sprocket.mass_kg + self.idler.mass_kg
                + self.idler.crank_mass_or_zero_kg
                + (0.0 if self.support_rollers is None else len(self.roller_x_m) * self.support_rollers.mass_kg)
                + self.track.shoes * self.track.mass_kg)
        return 2.0 * side

    @property
    def total_mass_kg(self) -> float:
        """Vehicle mass [kg]."""
        return self.hull.mass_kg + self.running_gear_mass_kg

    @property
    def body_count(self) -> int:
        """Rigid bodies of the model: hull + per side sprocket, idler (and its crank), wheels, arms, rollers, shoes."""
        side = 2 + (self.idler.mount == "crank") + 2 * self.road_wheels.count + len(self.roller_x_m) + self.track.shoes
        return 1 + 2 * side
