"""The compiled contact kernel (study.vehicle.contact_kernel) against physics and geometry it was not
built from: integrated impacts, brute-force closest points, planes whose force is known."""
import math

import numpy as np
import pytest

from study.terrain.mesh import SurfaceGrid
from study.vehicle import contact_kernel as ck
from study.vehicle.contact import hunt_crossley_alpha, hunt_crossley_restitution


def integrated_restitution(k: float, exponent: float, alpha: float, mass: float, v0: float) -> float:
    """A mass hitting the kernel's normal law at v0, integrated with RK4 in small steps: exit speed / v0."""
    period = math.pi * math.sqrt(mass / k) * (v0 * math.sqrt(mass / k)) ** ((1 - exponent) / (1 + exponent))
    h = period / 4000.0
    d, v = 0.0, v0   # penetration and its rate

    def acc(d_, v_):
        return -ck.normal_force(k, exponent, alpha, 1e30, d_, v_) / mass if d_ > 0 else 0.0

    d, v = 1e-15, v0
    for _ in range(40000):
        k1d, k1v = v, acc(d, v)
        k2d, k2v = v + 0.5 * h * k1v, acc(d + 0.5 * h * k1d, v + 0.5 * h * k1v)
        k3d, k3v = v + 0.5 * h * k2v, acc(d + 0.5 * h * k2d, v + 0.5 * h * k2v)
        k4d, k4v = v + h * k3v, acc(d + h * k3d, v + h * k3v)
        d_new = d + h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d)
        v_new = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        if d_new <= 0:
            return -(v + (v_new - v) * d / (d - d_new)) / v0
        d, v = d_new, v_new
    raise AssertionError("impact did not end")


@pytest.mark.parametrize("e", [0.3, 0.6, 0.8, 0.95])
def test_restitution_holds_whatever_the_mass_the_stiffness_and_the_exponent(e):
    """The point of the law: alpha from (e, v_ref) returns e at v_ref for a pad's 5 kg and for a hull's
    5 t alike, linear or Hertzian (the separation of variables behind hunt_crossley_restitution)."""
    alpha = hunt_crossley_alpha(e, 1.0)
    for mass, k, n in ((5.0, 2e7, 1.0), (5000.0, 3e6, 1.0), (5.5, 4.3e7, 1.5), (5000.0, 4.3e7, 1.5)):
        assert integrated_restitution(k, n, alpha, mass, 1.0) == pytest.approx(e, abs=2e-4), (mass, n)
    # faster impacts return less, slower more (beta = alpha v is all that counts)
    assert integrated_restitution(2e7, 1.0, alpha, 5.0, 2.0) == pytest.approx(hunt_crossley_restitution(2 * alpha),
                                                                              abs=2e-4)
    assert hunt_crossley_restitution(2 * alpha) < e < hunt_crossley_restitution(0.5 * alpha)


def test_the_normal_force_never_pulls():
    rng = np.random.default_rng(1)
    for _ in range(2000):
        depth, rate, alpha = rng.uniform(0, 0.05), rng.normal(0, 10), rng.uniform(0, 5)
        f = ck.normal_force(2e7, rng.choice([1.0, 1.5]), alpha, rng.uniform(1e3, 1e6), depth, rate)
        assert f >= 0.0
    assert ck.normal_force(1e6, 1.0, 0.5, 1e30, 0.01, -3.0) == 0.0   # separating faster than 1 / alpha
    assert ck.normal_force(1e6, 1.5, 0.0, 1e30, 0.01, 0.0) == pytest.approx(1e6 * 0.01 ** 1.5)
    # the damping coefficient stops at c_max: 1e6 * 0.05 * 2 = 1e5 N s/m asked, 2e4 allowed
    assert ck.normal_force(1e6, 1.0, 2.0, 2e4, 0.05, 1.0) == pytest.approx(5e4 + 2e4)


def test_friction_opposes_slip_regularised_and_decays_with_slip():
    # normal +z, the sphere's point slides along +x relative to the ground
    for slip, v_reg, decay, mu in ((0.01, 0.5, 0.0, 0.9), (2.0, 0.5, 0.0, 0.9), (2.0, 0.5, 0.2, 0.9)):
        fx, fy, fz, fn = ck.law_force(1e6, 1.0, 0.0, mu, decay, 1e30, v_reg, 0.01, 0.0, 0.0, 1.0, slip, 0.0, 0.0)
        assert fz == pytest.approx(fn) == pytest.approx(1e4)
        expected = mu * math.exp(-decay * slip) * fn * min(slip / v_reg, 1.0)
        assert fx == pytest.approx(-expected) and fy == 0.0
    # under a heavy load the regularised zone widens: the friction's damping mu fn / v stays at c_max
    fx, *_ = ck.law_force(1e6, 1.0, 0.0, 0.9, 0.0, 1e3, 0.5, 0.05, 0.0, 0.0, 1.0, 0.01, 0.0, 0.0)
    assert fx == pytest.approx(-1e3 * 0.01)


def brute_closest(p, a, b, c, n=200):
    u, v = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    keep = u + v <= 1
    pts = a + u[keep, None] * (b - a) + v[keep, None] * (c - a)
    return pts[np.argmin(np.linalg.norm(pts - p, axis=1))]


def test_closest_point_on_a_triangle_matches_brute_force():
    rng = np.random.default_rng(2)
    for _ in range(15):
        a, b, c, p = rng.normal(size=(4, 3))
        q = np.array(ck._closest_on_triangle(*p, *a, *b, *c))
        assert np.linalg.norm(q - p) <= np.linalg.norm(brute_closest(p, a, b, c) - p) + 1e-9
        assert np.linalg.norm(q - brute_closest(p, a, b, c)) < 0.03   # the brute grid's spacing


def _ground(x, z_rows, y=(-2.0, 0.0, 2.0), mu=0.9):
    g = SurfaceGrid(np.asarray(x, float), np.asarray(y, float), np.repeat(np.asarray(z_rows, float)[:, None], len(y), 1),
                    np.full(len(x) - 1, mu))
    return g


def _one_body_ground_force(grid, centre, radius=0.03, k=1e6, vel=(0.0, 0.0, 0.0)):
    """Generalised force (6,) on one body carrying one sphere at its centre over ``grid``."""
    laws = np.array([[k, 1.0, 0.0, 1.0, 0.0, 1e30]])
    f, stats = np.zeros(6), np.zeros(1)
    pos, rot = np.array([centre], float), np.eye(3)[None].copy()
    vel, omega = np.array([vel], float), np.zeros((1, 3))
    x0, dx = float(grid.x_m[0]), 0.25
    count = int(np.ceil((grid.x_m[-1] - x0) / dx)) + 1
    first = np.searchsorted(grid.x_m, x0 + dx * np.arange(count)).astype(np.int64)
    ck.ground_contacts(f, stats, np.array([0]), np.array([1]), np.array([radius]), np.zeros((1, 3)),
                       np.array([radius]), np.array([0]), laws, 0.5, grid.x_m, grid.y_m,
                       np.ascontiguousarray(grid.z_m), grid.friction, np.full(count, 10.0), first, x0, dx,
                       np.zeros((ck.MAX_GROUND_CONTACTS, 8)), pos, rot, vel, omega)
    return f


def test_a_sphere_on_flat_ground_feels_one_contact_wherever_it_sits_on_the_triangles():
    """Over a triangle's inside, on the quads' shared diagonal, on a station line or a column line:
    k times the penetration, straight up (coplanar neighbours and their edge are one contact)."""
    grid = _ground(np.arange(0.0, 2.01, 0.1), np.zeros(21))
    for x, y in ((0.537, 0.61), (0.55, 0.55 - 0.5 + 0.5), (0.6, 0.3), (0.55, 0.0), (0.6, 0.0)):
        f = _one_body_ground_force(grid, (x, y, 0.028))
        assert f[2] == pytest.approx(1e6 * 0.002, rel=1e-9), (x, y)
        assert abs(f[0]) < 1e-9 and abs(f[1]) < 1e-9


def test_a_step_gives_its_face_and_its_floor_but_one_contact_at_its_edge():
    # step up at x = 1.0 from z = 0 to z = 0.5 (two stations at one x: a vertical face)
    grid = _ground([0.0, 0.5, 1.0, 1.0, 1.5, 2.0], [0, 0, 0, 0.5, 0.5, 0.5])
    # in the concave corner: pressed into the face (-x normal) and onto the floor (+z)
    f = _one_body_ground_force(grid, (1.0 - 0.028, 0.3, 0.028))
    assert f[0] == pytest.approx(-1e6 * 0.002, rel=1e-9) and f[2] == pytest.approx(1e6 * 0.002, rel=1e-9)
    # on the convex edge, its centre 0.028 from it along 45 deg: one contact along that direction
    c = np.array([1.0, 0.3, 0.5]) + 0.028 * np.array([-1.0, 0.0, 1.0]) / math.sqrt(2)
    f = _one_body_ground_force(grid, tuple(c))
    assert math.hypot(f[0], f[2]) == pytest.approx(1e6 * 0.002, rel=1e-6)
    assert f[0] == pytest.approx(-f[2], rel=1e-6)


@pytest.mark.parametrize("point, depth, normal", [
    ((0.0, 0.11, -(0.33 + 0.03 - 0.002)), 0.002, (0.0, 0.0, -1.0)),          # on the rim, under the wheel
    ((0.33 + 0.029, -0.12, 0.0), 0.001, (1.0, 0.0, 0.0)),                      # the other disc, ahead
])
def test_a_pad_on_a_dual_rim(point, depth, normal):
    d, ux, uy, uz, sx, sy, sz = ck.pad_on_rim(*point, 0.03, 0.33, 0.04, 0.14)
    assert d == pytest.approx(depth, abs=1e-12)
    assert (ux, uy, uz) == pytest.approx(normal, abs=1e-12)
    assert math.hypot(sx, sz) == pytest.approx(0.33, abs=1e-12)


def test_a_pad_beyond_the_disc_touches_its_edge_and_beside_it_nothing():
    # 0.01 beyond the outer edge (y = 0.04 + 0.14), its centre 0.02 above the rim: distance 0.0224 < 0.03
    d, ux, uy, uz, *_ = ck.pad_on_rim(0.0, 0.19, 0.35, 0.03, 0.33, 0.04, 0.14)
    assert d == pytest.approx(0.03 - math.hypot(0.01, 0.02), abs=1e-12)
    assert uy > 0 and uz > 0
    assert ck.pad_on_rim(0.0, 0.19, 0.30, 0.03, 0.33, 0.04, 0.14)[0] < 0    # beside the disc, below the rim


def test_a_horn_on_the_face_it_leans_on():
    d, side, face_y = ck.horn_on_faces(0.0, 0.01, -0.29, 0.033, 0.33, 0.04, 0.1)
    assert d == pytest.approx(0.033 - 0.03, abs=1e-12) and side == 1.0 and face_y == 0.04
    assert ck.horn_on_faces(0.0, 0.0, -0.29, 0.033, 0.33, 0.04, 0.1)[0] < 0   # centred: clear of both
    assert ck.horn_on_faces(0.0, 0.03, -0.20, 0.033, 0.33, 0.04, 0.1)[0] < 0  # below the faces


def test_rotation_vector_and_moments_in_the_body_frame():
    """body_states reproduces a rotation matrix from its rotation vector; _apply puts R^T (r x F) on
    the rotation coordinates (Exudyn's Lie-group node takes body-frame moments)."""
    from scipy.spatial.transform import Rotation
    nu = np.array([0.3, -1.1, 2.0])
    q, qt = np.zeros(6), np.array([0, 0, 0, 0.1, 0.2, 0.3])
    pos, rot, vel, omega = np.zeros((1, 3)), np.zeros((1, 3, 3)), np.zeros((1, 3)), np.zeros((1, 3))
    ck.body_states(q, qt, np.zeros((1, 3)), nu[None], pos, rot, vel, omega)
    R = Rotation.from_rotvec(nu).as_matrix()
    assert rot[0] == pytest.approx(R, abs=1e-12)
    assert omega[0] == pytest.approx(R @ qt[3:], abs=1e-12)
    f = np.zeros(6)
    ck._apply(f, 0, 0.1, 0.2, 0.3, 1.0, -2.0, 0.5, pos, rot)
    assert f[:3] == pytest.approx([1.0, -2.0, 0.5])
    assert f[3:] == pytest.approx(R.T @ np.cross([0.1, 0.2, 0.3], [1.0, -2.0, 0.5]), abs=1e-12)


def test_the_free_point_mass_is_what_an_impulse_at_the_point_sees():
    """_inverse_point_mass against the impulse response of a free rigid body: an impulse P along n at
    point p changes the point's normal velocity by P / m_p (dv = P / m, dw = J^-1 R^T (r x P n))."""
    from scipy.spatial.transform import Rotation
    rng = np.random.default_rng(3)
    for _ in range(20):
        mass, inertia = rng.uniform(5, 500), rng.uniform(0.1, 20, 3)
        nu, centre, point = rng.normal(0, 1, 3), rng.normal(0, 1, 3), rng.normal(0, 1, 3)
        n = rng.normal(0, 1, 3)
        n /= np.linalg.norm(n)
        pos, rot, vel, omega = np.zeros((1, 3)), np.zeros((1, 3, 3)), np.zeros((1, 3)), np.zeros((1, 3))
        ck.body_states(np.zeros(6), np.zeros(6), centre[None], nu[None], pos, rot, vel, omega)
        R = Rotation.from_rotvec(nu).as_matrix()
        r = point - centre
        dw_body = (R.T @ np.cross(r, n)) / inertia
        dv_point = n / mass + np.cross(R @ dw_body, r)
        inverse = ck._inverse_point_mass(0, *point, *n, pos, rot, np.array([1.0 / mass]), (1.0 / inertia)[None])
        assert inverse == pytest.approx(float(dv_point @ n), rel=1e-12)
    # through the centre of mass it is the mass itself
    assert ck._inverse_point_mass(0, *centre, *n, pos, rot, np.array([0.01]), np.ones((1, 3))) == pytest.approx(0.01)


def pair_damping_nspm(inv_mass, inv_inertia, offset_m, cap_per_kg, cmax):
    """The damping coefficient [N s/m] pair_contacts applies to two spheres (radius 0.03 m, 1 mm deep)
    on bodies 0 (its sphere ``offset_m`` (3,) from its centre) and 1 (a sphere at its centre), closing
    along x: the force at 1 m/s closing minus the force at rest."""
    laws = np.array([[5e7, 1.0, 1e3, 0.0, 0.0, cmax]])      # alpha large: the caps decide
    local = np.array([offset_m, [0.0, 0.0, 0.0]], float)
    ref = np.array([[0.0, 0.0, 0.0] - np.asarray(offset_m), [0.059, 0.0, 0.0]])
    forces = []
    for closing in (0.0, 1.0):
        pos, rot, vel, omega = np.zeros((2, 3)), np.zeros((2, 3, 3)), np.zeros((2, 3)), np.zeros((2, 3))
        qt = np.zeros(12)
        qt[0] = closing    # body 0 moves towards body 1 (+x)
        ck.body_states(np.zeros(12), qt, ref, np.zeros((2, 3)), pos, rot, vel, omega)
        f, stats = np.zeros(12), np.zeros(1)
        ck.pair_contacts(f, stats, np.array([[0, 1]]), np.array([0]), np.array([0, 1]), local, np.array([0.03, 0.03]),
                         laws, 0.1, inv_mass, inv_inertia, cap_per_kg, pos, rot, vel, omega)
        forces.append(stats[0])
    return forces[1] - forces[0]


def test_a_fixed_pair_is_damped_no_more_than_its_free_point_mass_allows():
    """The bump stop's case: a sphere off a light body's centre (a swing arm's stop, 0.165 m beside its
    centre of mass) has a free point mass far below the body's; the pair's damping stops at cap_per_kg
    times that point mass (in series with the partner's), below the law's own cap."""
    h = 1.0 / 3000.0
    cap_per_kg = 0.5 / h
    inv_mass = np.array([1.0 / 110.0, 1.0 / 40000.0])
    inv_inertia = np.array([[1.0 / 1.56, 1.0 / 1.99, 1.0 / 2.85], [1e-5, 1e-5, 1e-5]])
    on_axis = pair_damping_nspm(inv_mass, inv_inertia, [0.0, 0.0, 0.0], cap_per_kg, 1e12)
    assert on_axis == pytest.approx(cap_per_kg / (inv_mass[0] + inv_mass[1]), rel=1e-9)
    beside = pair_damping_nspm(inv_mass, inv_inertia, [0.0, 0.165, 0.0], cap_per_kg, 1e12)
    point_mass = 1.0 / (inv_mass[0] + 0.165 ** 2 * inv_inertia[0, 2] + inv_mass[1])
    assert beside == pytest.approx(cap_per_kg * point_mass, rel=1e-9)
    assert point_mass < 0.5 * 110.0
    # the law's own cap still holds where it is the lower
    assert pair_damping_nspm(inv_mass, inv_inertia, [0.0, 0.165, 0.0], cap_per_kg, 1e4) == pytest.approx(1e4)


def _pad_on_rim_force(rim_mu: float, slip_mps: float = 0.3) -> np.ndarray:
    """The force on a pad sphere pressed 1 mm into the bottom of a dual rim's left disc (shoe body 0 at
    the pad, rim body 1 at the axle), sliding forward at ``slip_mps``, with the rim's friction ``rim_mu``
    (the rim pushes the pad down: fz < 0)."""
    pos = np.array([[0.0, 0.058, -0.329], [0.0, 0.0, 0.0]])
    rot = np.array([np.eye(3), np.eye(3)])
    vel = np.array([[slip_mps, 0.0, 0.0], [0.0, 0.0, 0.0]])
    omega = np.zeros((2, 3))
    laws = np.array([[1e6, 1.0, 0.0, 0.9, 0.0, 1e9]] * 2)            # pad and horn laws: mu 0.9 of their own
    rim_geom = np.array([[0.3, 0.0255, 0.065, 0.1, rim_mu, rim_mu]])
    sphere_local = np.zeros((1, 3))
    f, stats = np.zeros(12), np.zeros(2 + 1)
    ck.wheel_contacts(f, stats, np.array([0]), np.array([0]), np.array([[0]]), np.array([-1]), np.array([0.1]),
                      np.array([1]), np.array([0]), rim_geom, sphere_local, np.array([0.03]), 0, 1, laws, 0.01,
                      pos, rot, vel, omega)
    return f[:3]


def test_a_rim_s_own_friction_replaces_the_law_s():
    """A rim's friction (its rim table's columns 4-5: the sprocket hub's ``hub_friction``) is what the
    pads slide against: none on a frictionless hub, mu fn against the slip on a rubber rim."""
    free, rubber = _pad_on_rim_force(0.0), _pad_on_rim_force(0.4)
    assert free[2] == pytest.approx(-1e6 * 1e-3) and free[0] == 0.0
    assert rubber[2] == pytest.approx(free[2]) and rubber[0] == pytest.approx(0.4 * rubber[2])
