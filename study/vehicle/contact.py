"""Contact laws of the vehicle model: every pair's stiffness, exponent, dissipation and friction, each
from a physical property in the vehicle file.

**The compiled path** (solver ``contact: vehicle``, the default; :func:`pair_laws`, applied by
:mod:`study.vehicle.contact_kernel`). Every pair's normal force is Hunt and Crossley's (1975, Trans.
ASME J. Appl. Mech. 42, 440-445), as the paper's Hertz-type contact with damping,

    F = k d^n (1 + alpha d'),   clipped at zero,

d the penetration and d' its rate. Its damping grows with the penetration, so the force starts at
zero when a contact closes and ends at zero when it opens: it never pulls. And its dissipation does
not depend on the mass behind the contact: m v dv/dd = -k d^n (1 + alpha v) separates and its right
side integrates to zero over an impact, so the coefficient of restitution e of an impact at speed v
solves beta - ln(1 + beta) = -beta e - ln(1 - beta e), beta = alpha v, whatever the mass, stiffness
and exponent (:func:`hunt_crossley_restitution`). That is the point of it here: a linear
spring-damper's restitution holds only for the mass its damping was derived against, and a pad's
damping derived against the pad's 5 kg left the 5 t a pad stops in a nose landing at 1 % of
critical (model 0.5.0: the front idler landed at a restitution of 0.87). With Hunt-Crossley, each
pair's alpha follows from its materials' restitution e at an impact speed v_ref
(``contact.restitution_impact_speed_mps``, 1 m/s: the hull-scale landings of the obstacle runs are
1-2.5 m/s), :func:`hunt_crossley_alpha`, and a pad's slap and a hull landing on the same pads both
return e of their impact speed (e falls as the impact gets faster, as rubber's does). The
vehicle-scale dissipation of a landing is then where a vehicle has it: the road-wheel dampers, the
idler's crank on its hydraulic tensioner (:mod:`study.vehicle.idler`), the track's pin bushings.

- pad/wheel (road wheels, idler, rollers, sprocket hub): n = ``wheel_contact_exponent`` (1.5, Hertz's
  point contact of the pad sphere on the rubber tyre; Johnson 1985, Contact Mechanics, 4.2), k such
  that the tangent stiffness at a pad's static share of a wheel's load (:func:`static_pad_load_n`) is
  ``wheel_stiffness_npm`` (:func:`hertz_coefficient`), e ``wheel_restitution``, Coulomb
  ``wheel_friction`` (on the sprocket hub ``sprocket.hub_friction`` when the vehicle file gives it: the
  hub seats the track where tooth roots seat the pins, and the shoes creep on it as the tension
  changes round the sprocket); the rims are exact cylinders (the reference path's 48 facets are not);
- horn/wheel: linear, ``wheel_stiffness_npm``, e and friction of the rubber on the discs' faces (on the
  hub its ``hub_friction`` too);
- pad/ground: n = ``ground_contact_exponent`` (1: the paper's linear track/pavement law),
  ``ground_stiffness_npm``, e ``ground_restitution``, friction the ground's own coefficient with the
  paper's slip dependence mu(v) = mu_s exp(-c v), c = ``ground_friction_decay_spm``;
- pin/tooth: linear, ``tooth_stiffness_npm``, e ``tooth_restitution``, no friction;
- hull/ground: linear, ``hull_stiffness_npm``, e ``hull_restitution``, Coulomb ``hull_friction``;
- bump stop: linear, ``bump_stop_stiffness_npm``, e ``bump_stop_restitution``; its damping is also held
  at the explicit step's bound of the arm's free point mass at the stop (106 kg for the reference arm,
  :func:`study.vehicle.contact_kernel.pair_contacts`): 158 kN s/m at h = 1/3000 s, reached 2.2 mm into
  the stop, so a wheel's strike returns more than e (model 0.6.1's cap on the wheel and arm reduced to
  the lever, 1,404 kg, was h c / m = 6.6 on that point mass: the stop went on and off at every step);
- pins and horns on the ground (rare: an obstacle's edge): the pin sphere's own stiffness
  (2 ``tooth_stiffness_npm``) and restitution, the horn the pad's ground law;
- the sprocket's teeth never touch the ground: a sprocket meets the ground only through the track
  wrapped round it. Sphere teeth fill the gap between two pins only by reaching beyond the shoes'
  ground face (the M113's to 0.346 m from the axle, its shoes' face 0.279 m; the reference vehicle's
  0.379 against 0.330 m), so with a tooth/ground pair (model 0.6.0) the teeth struck through the track:
  0.51 MN on the M113's front sprocket as it pitched 0.17 rad over a 0.2 m half-round at 5 km/h (y5 of
  127.6 m/s^2 at the driver, 31.8 without the pair; Chrono's M113, whose teeth end at 0.2605 m, 11.2),
  0.7 MN on the reference vehicle's rear sprocket at the 0.8 m wall. The reference path still has them
  (GeneralContact cannot part the teeth's ground contact from their pin contact).
Friction is regularised below ``solver.friction_regularisation_mps`` (F = mu N v / v_reg there).

**The reference path** (``contact: general``, Exudyn's ``GeneralContact``; :func:`linear_laws`,
applied by :mod:`study.vehicle.general_contact`) is model 0.5.0's: a linear penalty law per contact
point, F = k d + c d', with the stiffness of the two partners in series and their damping in
parallel, unclipped (the damper pulls while a contact opens: wheel loads went to -7 kN). A linear
spring-damper of stiffness k acting on a mass m with damping c = 2 zeta sqrt(k m) returns

    e = exp(-zeta pi / sqrt(1 - zeta^2))   <=>   zeta = -ln e / sqrt(pi^2 + ln^2 e)

of the impact speed, so each pair's damping there follows from its restitution and the *effective
mass* it acts on, m = m1 m2 / (m1 + m2), a body's share being its mass over the contact points that
carry it together (:func:`linear_laws`): n contacts in parallel, each damped for its share M / n,
damp M at the same ratio (zeta_M = sqrt(n) c / (2 sqrt(k M)) = zeta). Who carries the damping (the
parallel sum puts it on one partner): pad/ground the ground triangles; pad/rim and horn/rim the rim
triangles; pin/tooth half on each sphere; hull/ground the hull spheres less the ground triangles'
value; bump stop the hull-side stop sphere. GeneralContact has one Coulomb coefficient per material
pair: a vehicle file with a slip-dependent ground friction is refused on it.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from study.config.vehicle import Contact, VehicleSpec
from study.vehicle.geometry import hull_contact_spheres
from study.vehicle.inertia import crank_inertia

#: friction materials of the GeneralContact: shoe pads, wheel rims, guide horns, pin ends, sprocket
#: teeth, hull spheres, bump stops; the ground's materials follow from GROUND0, one per friction value
PAD, RIM, HORN, PIN, TOOTH, HULL, STOP, GROUND0 = range(8)

#: contact families: the primitives of one kind of contact, by the friction material that marks them
#: (a family left out of a build is a cost measurement, never a model: benchmarks/contact_cost.py)
FAMILIES = {"pads": (PAD,), "rims": (RIM,), "horns": (HORN,), "pins and teeth": (PIN, TOOTH), "hull": (HULL,),
            "bump stops": (STOP,)}
ALL_FAMILIES = frozenset(FAMILIES)


def family_of(material: int) -> str:
    """The contact family of primitives of friction ``material``."""
    return next(name for name, materials in FAMILIES.items() if material in materials)


#: ground triangles' stiffness over the pad stiffness: pad/ground is essentially the pad sphere
GROUND_TRIANGLE_STIFFNESS_FACTOR = 100.0


def damping_ratio(restitution: float) -> float:
    """Damping ratio zeta of a linear spring-damper contact with coefficient of restitution ``e`` (0 < e <= 1)."""
    if not 0.0 < restitution <= 1.0:
        raise ValueError(f"coefficient of restitution {restitution} outside (0, 1]")
    log_e = math.log(restitution)
    return -log_e / math.sqrt(math.pi ** 2 + log_e ** 2)


def restitution(zeta: float) -> float:
    """Coefficient of restitution of a linear spring-damper with damping ratio ``zeta`` < 1 (the inverse)."""
    return math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta ** 2))


def damping_nspm(stiffness_npm: float, mass_kg: float, zeta: float) -> float:
    """c = 2 zeta sqrt(k m) [N s/m]."""
    return 2.0 * zeta * math.sqrt(stiffness_npm * mass_kg)


def reduced_mass_kg(m1: float, m2: float = math.inf) -> float:
    """m1 m2 / (m1 + m2) [kg]; m2 = inf (the ground): m1."""
    return m1 if math.isinf(m2) else m1 * m2 / (m1 + m2)


@dataclass(frozen=True)
class LinearLaws:
    """Stiffness [N/m] and damping [N s/m] of every contact primitive, and the effective masses [kg] used.

    ``*_sphere_*`` values go on the sphere markers, ``*_triangles_*`` on the triangle meshes; the pair's
    stiffness is the series value, its damping the sum (see the module docstring).
    """

    ground_triangles_k: float
    ground_triangles_d: float
    pad_sphere_k: float
    rim_triangles_k: float
    rim_triangles_d: float
    tooth_sphere_k: float
    tooth_sphere_d: float
    hull_sphere_k: float
    hull_sphere_d: float
    stop_sphere_k: float
    stop_sphere_d: float
    effective_mass_kg: dict

    def table(self) -> list[dict]:
        """One row per pair: name, stiffness [N/m], damping [N s/m], effective mass [kg], damping ratio."""
        rows = []
        for name, k, d in (("pad/ground", self.pad_sphere_k_series, self.ground_triangles_d),
                           ("pad/wheel", self.rim_series_k, self.rim_triangles_d),
                           ("pin/tooth", 0.5 * self.tooth_sphere_k, 2.0 * self.tooth_sphere_d),
                           ("hull/ground", self.hull_series_k, self.hull_sphere_d + self.ground_triangles_d),
                           ("bump stop", 0.5 * self.stop_sphere_k, self.stop_sphere_d)):
            m = self.effective_mass_kg[name]
            rows.append({"pair": name, "stiffness_npm": k, "damping_nspm": d, "effective_mass_kg": m,
                         "damping_ratio": d / (2.0 * math.sqrt(k * m))})
        return rows

    @property
    def pad_sphere_k_series(self) -> float:
        return _series(self.pad_sphere_k, self.ground_triangles_k)

    @property
    def rim_series_k(self) -> float:
        return _series(self.pad_sphere_k, self.rim_triangles_k)

    @property
    def hull_series_k(self) -> float:
        return _series(self.hull_sphere_k, self.ground_triangles_k)


def _series(k1: float, k2: float) -> float:
    return k1 * k2 / (k1 + k2)


def _in_series_giving(effective: float, other: float) -> float:
    """Stiffness that, in series with ``other``, gives ``effective`` [N/m]."""
    return effective * other / (other - effective)


def hull_contacts_per_row(spec: VehicleSpec) -> int:
    """Hull contact spheres side by side at one station (a row across the hull) [-]."""
    centres = hull_contact_spheres(spec.hull)
    return int(np.sum(np.isclose(centres[:, 0], centres[0, 0])))


def linear_laws(spec: VehicleSpec) -> LinearLaws:
    """Every contact primitive's stiffness and damping for ``spec`` (see the module docstring).

    Effective masses (each body's share, m1 m2 / (m1 + m2) for two bodies):

    - pad/ground: a shoe's share per pad, shoe mass / (2 lanes x pads per lane), on the rigid ground;
    - pad/wheel: that pad share against a road wheel's share per pad under it (wheel mass / (2 lanes x
      2 shoes x pads per lane));
    - pin/tooth: half a shoe (two pin ends) against the sprocket;
    - hull/ground: the vehicle's mass over the spheres of one row across the hull (a nose or belly
      strike loads a row);
    - bump stop: the road wheel and arm reduced to the stop's lever, on the hull.
    """
    c, t, su, rw = spec.contact, spec.track, spec.suspension, spec.road_wheels
    k_ground_trig = GROUND_TRIANGLE_STIFFNESS_FACTOR * c.ground_stiffness_npm
    k_pad = _in_series_giving(c.ground_stiffness_npm, k_ground_trig)
    k_rim = _in_series_giving(c.wheel_stiffness_npm, k_pad)
    pads_per_shoe = 2 * t.pads_per_lane
    m_pad = t.mass_kg / pads_per_shoe
    m_wheel_per_pad = rw.mass_kg / (2 * 2 * t.pads_per_lane)
    m_pin = 0.5 * t.mass_kg
    m_hull = spec.total_mass_kg / hull_contacts_per_row(spec)
    lever = su.bump_stop_lever_m
    arm_pivot_inertia = crank_inertia(su.arm_mass_kg, su.arm_length_m, 0.0)[1] + 0.25 * su.arm_mass_kg * su.arm_length_m ** 2
    m_stop = (rw.mass_kg * su.arm_length_m ** 2 + arm_pivot_inertia) / lever ** 2
    masses = {"pad/ground": reduced_mass_kg(m_pad), "pad/wheel": reduced_mass_kg(m_pad, m_wheel_per_pad),
              "pin/tooth": reduced_mass_kg(m_pin), "hull/ground": reduced_mass_kg(m_hull),
              "bump stop": reduced_mass_kg(m_stop)}
    d_ground = damping_nspm(c.ground_stiffness_npm, masses["pad/ground"], damping_ratio(c.ground_restitution))
    d_rim = damping_nspm(c.wheel_stiffness_npm, masses["pad/wheel"], damping_ratio(c.wheel_restitution))
    k_tooth = 2.0 * c.tooth_stiffness_npm  # each of the pin and tooth spheres: the pair is tooth_stiffness_npm
    d_tooth = damping_nspm(c.tooth_stiffness_npm, masses["pin/tooth"], damping_ratio(c.tooth_restitution))
    k_hull = _in_series_giving(c.hull_stiffness_npm, k_ground_trig)
    d_hull = damping_nspm(c.hull_stiffness_npm, masses["hull/ground"], damping_ratio(c.hull_restitution))
    k_stop = 2.0 * su.bump_stop_stiffness_npm
    d_stop = damping_nspm(su.bump_stop_stiffness_npm, masses["bump stop"], damping_ratio(su.bump_stop_restitution))
    return LinearLaws(
        ground_triangles_k=k_ground_trig, ground_triangles_d=d_ground, pad_sphere_k=k_pad,
        rim_triangles_k=k_rim, rim_triangles_d=d_rim, tooth_sphere_k=k_tooth, tooth_sphere_d=0.5 * d_tooth,
        hull_sphere_k=k_hull, hull_sphere_d=max(d_hull - d_ground, 0.0), stop_sphere_k=k_stop, stop_sphere_d=d_stop,
        effective_mass_kg=masses)


# -- the compiled path's laws: Hunt-Crossley normal force, regularised Coulomb friction ---------------------
def hunt_crossley_restitution(beta: float) -> float:
    """Coefficient of restitution e of a Hunt-Crossley contact F = k d^n (1 + alpha d') hit at speed v,
    as a function of beta = alpha v alone: whatever the mass it stops, the stiffness and the exponent.

    m v dv/dd = -k d^n (1 + alpha v) separates, m v dv / (1 + alpha v) = -k d^n dd, and the right side
    integrates to zero over the impact (d from 0 back to 0), so e solves
    beta - ln(1 + beta) = -beta e - ln(1 - beta e) (Hunt and Crossley 1975, Trans. ASME J. Appl. Mech.
    42; the rebound speed stays below 1 / alpha, so the force never reaches its clip at zero)."""
    if beta <= 0.0:
        return 1.0
    lhs = beta - math.log1p(beta)
    return brentq(lambda e: -beta * e - math.log1p(-beta * e) - lhs, 0.0, (1.0 - 1e-15) / beta, xtol=1e-14)


@functools.lru_cache(maxsize=64)
def hunt_crossley_alpha(restitution_at_speed: float, impact_speed_mps: float) -> float:
    """The damping factor alpha [s/m] of a Hunt-Crossley contact that returns ``restitution_at_speed``
    (0 < e <= 1) of an impact at ``impact_speed_mps``: beta = alpha v solves the relation of
    :func:`hunt_crossley_restitution` for e."""
    e = restitution_at_speed
    if not 0.0 < e <= 1.0:
        raise ValueError(f"coefficient of restitution {e} outside (0, 1]")
    if e == 1.0:
        return 0.0
    beta = brentq(lambda b: b - math.log1p(b) + b * e + math.log1p(-b * e), 1e-12, (1.0 - 1e-15) / e, xtol=1e-14)
    return beta / impact_speed_mps


def static_pad_load_n(spec: VehicleSpec) -> float:
    """A pad's share of a road wheel's static load [N]: the weight over the wheels of both sides, over
    the pads of the two shoes a dual wheel stands on (2 lanes x pads_per_lane each)."""
    wheel_load = spec.total_mass_kg * 9.81 / (2 * spec.road_wheels.count)
    return wheel_load / (2 * 2 * spec.track.pads_per_lane)


def hertz_coefficient(tangent_stiffness_npm: float, load_n: float, exponent: float) -> float:
    """K [N/m^n] of F = K d^n whose tangent stiffness dF/dd at ``load_n`` is ``tangent_stiffness_npm``:
    d = n F / k there, K = F / d^n (n = 1: K = k)."""
    depth = exponent * load_n / tangent_stiffness_npm
    return load_n / depth ** exponent


#: the explicit step holds a damper c on a mass m while h c / m stays below 2 (velocity Verlet, pure
#: damping); the compiled path's damping coefficient of a pair, and its regularised friction's, stop
#: growing at this h c / m of the lightest body share it acts on: a pad between a rim and the ground
#: bears two of each, at most 1 in all (numerical, named in the report's assumptions; at 1 each a
#: pad squeezed between the idler and a wall's edge chattered at half the step rate)
DAMPING_STEP_LIMIT = 0.5


@dataclass(frozen=True)
class PairLaw:
    """One pair's law in the compiled path: F = k d^n + min(alpha k d^n, c_max) d', clipped at zero;
    friction mu(v) = mu exp(-decay v) (times the ground's own coefficient when ``ground_mu``). Units:
    k [N/m^n], alpha [s/m], decay [s/m]; ``light_mass_kg`` the lightest body share the pair acts on
    [kg], which sets c_max (:meth:`damping_cap_nspm`)."""

    k: float
    exponent: float
    alpha: float
    mu: float
    decay_spm: float = 0.0
    ground_mu: bool = False
    light_mass_kg: float = math.inf

    def damping_cap_nspm(self, step_s: float) -> float:
        """c_max = DAMPING_STEP_LIMIT m / h [N s/m]: Hunt-Crossley's damping alpha F and the regularised
        friction's mu F / v_reg grow with the load, and a pad squeezed by a wall strike (100s of kN)
        would need more than the explicit step holds."""
        return DAMPING_STEP_LIMIT * self.light_mass_kg / step_s


def pair_laws(spec: VehicleSpec) -> dict[str, PairLaw]:
    """The compiled path's law of every pair (see the module docstring): name -> :class:`PairLaw`."""
    c, su = spec.contact, spec.suspension
    v = c.restitution_impact_speed_mps

    def alpha(e: float) -> float:
        return hunt_crossley_alpha(e, v)

    n_w, n_g = c.wheel_contact_exponent, c.ground_contact_exponent
    k_wheel = hertz_coefficient(c.wheel_stiffness_npm, static_pad_load_n(spec), n_w)
    steel_k = 2.0 * c.tooth_stiffness_npm  # a pin or tooth sphere on the (far stiffer) ground
    m = linear_laws(spec).effective_mass_kg   # the lightest shares: a pad's, half a shoe, the stop's
    pad, rim, pin = m["pad/ground"], m["pad/wheel"], m["pin/tooth"]
    return {
        "pad/ground": PairLaw(c.ground_stiffness_npm, n_g, alpha(c.ground_restitution), 1.0,
                              c.ground_friction_decay_spm, True, pad),
        "pad/wheel": PairLaw(k_wheel, n_w, alpha(c.wheel_restitution), c.wheel_friction, light_mass_kg=rim),
        "horn/wheel": PairLaw(c.wheel_stiffness_npm, 1.0, alpha(c.wheel_restitution), c.horn_friction,
                              light_mass_kg=rim),
        "pin/tooth": PairLaw(c.tooth_stiffness_npm, 1.0, alpha(c.tooth_restitution), 0.0, light_mass_kg=pin),
        "hull/ground": PairLaw(c.hull_stiffness_npm, 1.0, alpha(c.hull_restitution), c.hull_friction,
                               light_mass_kg=m["hull/ground"]),
        "bump stop": PairLaw(su.bump_stop_stiffness_npm, 1.0, alpha(su.bump_stop_restitution), 0.0,
                             light_mass_kg=m["bump stop"]),
        "horn/ground": PairLaw(c.ground_stiffness_npm, n_g, alpha(c.ground_restitution), 1.0,
                               c.ground_friction_decay_spm, True, pad),
        "pin/ground": PairLaw(steel_k, 1.0, alpha(c.tooth_restitution), 1.0, c.ground_friction_decay_spm, True, pin),
        "pad/pad": PairLaw(c.ground_stiffness_npm, 1.0, alpha(c.ground_restitution), 0.0, light_mass_kg=pad),
    }
