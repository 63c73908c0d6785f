"""The compiled contact kernel: every contact force of the vehicle in one pass (numba, no Exudyn).

Called once per force evaluation by :mod:`study.vehicle.vehicle_contact` with the ODE2 coordinates
``q`` and velocities ``qt`` of every body (6 per body, in body order: displacement (3) and rotation
vector (3) relative to the reference; velocity (3, world) and angular velocity (3, body frame), as
Exudyn's Lie-group rigid-body nodes define them). It returns, in the same layout, the generalised
contact force: force (3, world) and moment (3, body frame) on each body.

Contact candidates come from the vehicle's topology, not from a search:

- ground: every sphere of a body whose lowest point can reach the ground (its lowest possible z
  against the highest ground within its x-reach) is tested against the triangles of the ground
  grid under it (a height field on stations x columns with vertical faces, triangulated as
  :class:`study.terrain.mesh.SurfaceGrid` does); the up-to-``MAX_GROUND_CONTACTS`` contacts of one
  sphere are the distinct surface directions it touches (contacts whose normals differ by less than
  45 deg are one contact: the deepest; coplanar neighbour triangles and their shared edge report
  the same contact, a floor and a face two);
- wheels: the shoes of a side against each rim body of that side (road wheels, idler, support
  rollers, sprocket hub) whose centres are within the rim radius plus the shoe's reach; pad
  spheres on the rims' cylinders (exact cylinders, not facets), the guide horn on the discs' inner
  faces;
- teeth: the pin-end spheres of the shoes near a sprocket against that sprocket's tooth spheres;
- fixed pairs: the bump stops (arm sphere against hull sphere) and neighbouring shoes' pads; their
  damping is also held at the explicit step's bound of the two bodies' free point mass along the
  pair's normal (:func:`pair_contacts`).

The normal law of every pair (:func:`law_force`) is Hunt and Crossley's, F = k d^n (1 + alpha d'),
with d the penetration and d' its rate, its damping coefficient alpha k d^n at most the explicit
step's bound c_max, and clipped at zero (a contact never pulls); the tangential
force is regularised Coulomb friction, mu(v) F / max(v, v_reg) along the slip, with the
slip-dependent coefficient mu(v) = mu exp(-c v) (the paper's law; c = 0 is Coulomb). The values are
:func:`study.vehicle.contact.pair_laws`'.

Performance rule of this module (measured: 1.6 ns against 85 ns a candidate): a numba function that
takes arrays and branches pays reference counting on every call, so candidate tests run inline in
the loops, helpers that take arrays are branch-free, and the law itself takes scalars only.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

#: distinct ground contacts one sphere may have at once (a floor, a face and an edge)
MAX_GROUND_CONTACTS = 4
#: two ground contacts of one sphere whose normals are closer than this cosine (45 deg) are one
MERGE_COS = math.cos(math.radians(45.0))

# law table columns (one row per law, :func:`study.vehicle.vehicle_contact.law_table`)
K, EXPONENT, ALPHA, MU, DECAY, CMAX = range(6)


@njit(cache=True, inline="always")
def _rodrigues(nx, ny, nz, out):
    """Rotation matrix of the rotation vector (nx, ny, nz) [rad] into ``out`` (3, 3)."""
    t2 = nx * nx + ny * ny + nz * nz
    t = math.sqrt(t2)
    small = t2 < 1e-24
    a = 1.0 if small else math.sin(t) / t
    b = 0.5 if small else (1.0 - math.cos(t)) / t2
    out[0, 0] = 1.0 - b * (ny * ny + nz * nz)
    out[1, 1] = 1.0 - b * (nx * nx + nz * nz)
    out[2, 2] = 1.0 - b * (nx * nx + ny * ny)
    out[0, 1] = -a * nz + b * nx * ny
    out[1, 0] = a * nz + b * nx * ny
    out[0, 2] = a * ny + b * nx * nz
    out[2, 0] = -a * ny + b * nx * nz
    out[1, 2] = -a * nx + b * ny * nz
    out[2, 1] = a * nx + b * ny * nz


@njit(cache=True)
def body_states(q, qt, ref_pos, ref_rot, pos, rot, vel, omega):
    """Positions (B, 3), rotation matrices (B, 3, 3), velocities (B, 3) and world angular velocities
    (B, 3) of the B bodies from the coordinates ``q`` and ``qt`` (6 B,) and the reference positions
    and rotation vectors (B, 3)."""
    for b in range(pos.shape[0]):
        i = 6 * b
        for j in range(3):
            pos[b, j] = q[i + j] + ref_pos[b, j]
            vel[b, j] = qt[i + j]
        _rodrigues(q[i + 3] + ref_rot[b, 0], q[i + 4] + ref_rot[b, 1], q[i + 5] + ref_rot[b, 2], rot[b])
        for j in range(3):
            omega[b, j] = rot[b, j, 0] * qt[i + 3] + rot[b, j, 1] * qt[i + 4] + rot[b, j, 2] * qt[i + 5]


# -- branch-free helpers on the body states -----------------------------------------------------------------
@njit(cache=True, inline="always")
def _world(b, lx, ly, lz, pos, rot):
    """World position of the body-frame point (lx, ly, lz) of body ``b``."""
    return (pos[b, 0] + rot[b, 0, 0] * lx + rot[b, 0, 1] * ly + rot[b, 0, 2] * lz,
            pos[b, 1] + rot[b, 1, 0] * lx + rot[b, 1, 1] * ly + rot[b, 1, 2] * lz,
            pos[b, 2] + rot[b, 2, 0] * lx + rot[b, 2, 1] * ly + rot[b, 2, 2] * lz)


@njit(cache=True, inline="always")
def _world_vector(b, ux, uy, uz, rot):
    """World components of body ``b``'s body-frame vector u."""
    return (rot[b, 0, 0] * ux + rot[b, 0, 1] * uy + rot[b, 0, 2] * uz,
            rot[b, 1, 0] * ux + rot[b, 1, 1] * uy + rot[b, 1, 2] * uz,
            rot[b, 2, 0] * ux + rot[b, 2, 1] * uy + rot[b, 2, 2] * uz)


@njit(cache=True, inline="always")
def _local(b, px, py, pz, pos, rot):
    """Body-frame coordinates of world point p in body ``b``."""
    dx, dy, dz = px - pos[b, 0], py - pos[b, 1], pz - pos[b, 2]
    return (rot[b, 0, 0] * dx + rot[b, 1, 0] * dy + rot[b, 2, 0] * dz,
            rot[b, 0, 1] * dx + rot[b, 1, 1] * dy + rot[b, 2, 1] * dz,
            rot[b, 0, 2] * dx + rot[b, 1, 2] * dy + rot[b, 2, 2] * dz)


@njit(cache=True, inline="always")
def _point_velocity(b, px, py, pz, pos, vel, omega):
    """World velocity of body ``b``'s material point at world (px, py, pz)."""
    rx, ry, rz = px - pos[b, 0], py - pos[b, 1], pz - pos[b, 2]
    return (vel[b, 0] + omega[b, 1] * rz - omega[b, 2] * ry,
            vel[b, 1] + omega[b, 2] * rx - omega[b, 0] * rz,
            vel[b, 2] + omega[b, 0] * ry - omega[b, 1] * rx)


@njit(cache=True, inline="always")
def _apply(f, b, px, py, pz, fx, fy, fz, pos, rot):
    """Add the world force (fx, fy, fz) acting at world point p to body ``b``'s generalised force:
    the force and its moment about the body's centre in the body frame."""
    i = 6 * b
    f[i] += fx
    f[i + 1] += fy
    f[i + 2] += fz
    rx, ry, rz = px - pos[b, 0], py - pos[b, 1], pz - pos[b, 2]
    tx, ty, tz = ry * fz - rz * fy, rz * fx - rx * fz, rx * fy - ry * fx
    f[i + 3] += rot[b, 0, 0] * tx + rot[b, 1, 0] * ty + rot[b, 2, 0] * tz
    f[i + 4] += rot[b, 0, 1] * tx + rot[b, 1, 1] * ty + rot[b, 2, 1] * tz
    f[i + 5] += rot[b, 0, 2] * tx + rot[b, 1, 2] * ty + rot[b, 2, 2] * tz


@njit(cache=True, inline="always")
def _law_row(laws, law):
    """The six values of law row ``law``."""
    return laws[law, K], laws[law, EXPONENT], laws[law, ALPHA], laws[law, MU], laws[law, DECAY], laws[law, CMAX]


# -- the law (scalars only) -------------------------------------------------------------------------------
@njit(cache=True, inline="always")
def normal_force(k, exponent, alpha, cmax, depth, rate):
    """Hunt-Crossley normal force k d^n + c d' [N] with c = alpha k d^n, at most ``cmax`` [N s/m] (the
    explicit step's bound), clipped at zero: ``depth`` d > 0 [m], ``rate`` d' [m/s] (positive while
    penetrating), ``alpha`` [s/m]."""
    spring = k * depth if exponent == 1.0 else k * depth ** exponent
    damping = alpha * spring
    force = spring + (damping if damping < cmax else cmax) * rate
    return force if force > 0.0 else 0.0


@njit(cache=True, inline="always")
def law_force(k, exponent, alpha, mu, decay, cmax, v_reg, depth, nx, ny, nz, vx, vy, vz):
    """Contact force (fx, fy, fz) on the partner that n points to, and its normal part fn [N]: unit
    normal n, penetration ``depth`` [m], velocity v of that partner's point relative to the other's
    [m/s]; Hunt-Crossley normal force (damping at most ``cmax``), friction mu exp(-decay slip) fn
    against the slip, regularised below ``v_reg`` [m/s] and below mu fn / cmax (the regularised
    friction is a damper mu fn / v_reg: under a heavy load it too is held to the explicit step's bound)."""
    vn = vx * nx + vy * ny + vz * nz
    fn = normal_force(k, exponent, alpha, cmax, depth, -vn)
    fx, fy, fz = fn * nx, fn * ny, fn * nz
    if fn > 0.0 and mu > 0.0:
        tx, ty, tz = vx - vn * nx, vy - vn * ny, vz - vn * nz
        slip = math.sqrt(tx * tx + ty * ty + tz * tz)
        m = mu * math.exp(-decay * slip) if decay > 0.0 else mu
        s = m * fn / max(slip, v_reg, m * fn / cmax)
        fx, fy, fz = fx - s * tx, fy - s * ty, fz - s * tz
    return fx, fy, fz, fn


# -- geometry (scalars only) ---------------------------------------------------------------------------
@njit(cache=True, inline="always")
def _closest_on_triangle(px, py, pz, ax, ay, az, bx, by, bz, cx, cy, cz):
    """Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 2005, 5.1.5)."""
    abx, aby, abz = bx - ax, by - ay, bz - az
    acx, acy, acz = cx - ax, cy - ay, cz - az
    apx, apy, apz = px - ax, py - ay, pz - az
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        return ax, ay, az
    bpx, bpy, bpz = px - bx, py - by, pz - bz
    d3 = abx * bpx + aby * bpy + abz * bpz
    d4 = acx * bpx + acy * bpy + acz * bpz
    if d3 >= 0.0 and d4 <= d3:
        return bx, by, bz
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        v = d1 / (d1 - d3)
        return ax + v * abx, ay + v * aby, az + v * abz
    cpx, cpy, cpz = px - cx, py - cy, pz - cz
    d5 = abx * cpx + aby * cpy + abz * cpz
    d6 = acx * cpx + acy * cpy + acz * cpz
    if d6 >= 0.0 and d5 <= d6:
        return cx, cy, cz
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        w = d2 / (d2 - d6)
        return ax + w * acx, ay + w * acy, az + w * acz
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return bx + w * (cx - bx), by + w * (cy - by), bz + w * (cz - bz)
    denom = 1.0 / (va + vb + vc)
    v = vb * denom
    w = vc * denom
    return ax + abx * v + acx * w, ay + aby * v + acy * w, az + abz * v + acz * w


@njit(cache=True, inline="always")
def pad_on_rim(lx, ly, lz, r, radius, half_gap, width):
    """A sphere (centre l in the rim's frame, radius r) on a dual rim: two cylinders of ``radius``
    about y, ``width`` wide each, their inner faces ``half_gap`` from the centre plane. Returns the
    penetration (<= 0: none), the unit normal u toward the sphere and the surface point s, both in
    the rim's frame: the closest point of the cylinder surface on the sphere's side, or of its edge
    circle when the sphere is beyond the disc (beside the disc below its rim: no contact)."""
    rho = math.sqrt(lx * lx + lz * lz)
    side = 1.0 if ly >= 0.0 else -1.0
    ay = side * ly
    axial = ay - half_gap if ay < half_gap else (ay - half_gap - width if ay > half_gap + width else 0.0)
    radial = rho - radius
    if rho == 0.0 or (axial != 0.0 and radial < 0.0):
        return -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    if axial == 0.0:
        depth = r - radial
        ux, uy, uz = lx / rho, 0.0, lz / rho
    else:
        d = math.sqrt(radial * radial + axial * axial)
        depth = r - d
        ux, uy, uz = radial / d * lx / rho, side * axial / d, radial / d * lz / rho
    back = r - depth
    return depth, ux, uy, uz, lx - ux * back, ly - uy * back, lz - uz * back


@njit(cache=True, inline="always")
def horn_on_faces(lx, ly, lz, r, radius, half_gap, face_depth):
    """A guide horn (sphere centre l in the rim's frame, radius r) between the discs: contact with
    the inner face it leans on (annulus radius - face_depth .. radius at y = +-half_gap). Returns the
    penetration (<= 0: none), the side (+1: the face at +half_gap) and the face point's y."""
    rho = math.sqrt(lx * lx + lz * lz)
    if rho > radius or rho < radius - face_depth:
        return -1.0, 0.0, 0.0
    side = 1.0 if ly >= 0.0 else -1.0
    return r - (half_gap - side * ly), side, side * half_gap


# -- the families --------------------------------------------------------------------------------------
@njit(cache=True)
def ground_contacts(f, stats, body_first, body_count, body_reach, sphere_local, sphere_radius, sphere_law,
                    laws, v_reg, xs, ys, zs, mu, bin_max, bin_first, bin_x0, bin_dx, buf, pos, rot, vel, omega):
    """Every ground contact. The ground spheres of body b are ``body_first[b] .. + body_count[b]``
    (body-frame centre ``sphere_local`` (G, 3), radius, law row); ``body_reach`` (B,) the largest
    distance of a body's sphere surfaces from its centre [m]: a body higher than that above the
    highest ground within its reach (``bin_max``: per bin of ``bin_dx`` from ``bin_x0``) is skipped;
    ``bin_first`` (bins,) the first station at or after each bin's start.
    The ground: stations ``xs`` (S,), columns ``ys`` (C,), heights ``zs`` (S, C), friction ``mu``
    (S-1,) of each station interval. ``buf`` (MAX_GROUND_CONTACTS, 8) scratch."""
    n_st, n_col, n_bin = xs.shape[0], ys.shape[0], bin_max.shape[0]
    for b in range(body_first.shape[0]):
        n = body_count[b]
        if n == 0:
            continue
        reach = body_reach[b]
        i0 = min(max(int(math.floor((pos[b, 0] - reach - bin_x0) / bin_dx)), 0), n_bin - 1)
        i1 = min(max(int(math.floor((pos[b, 0] + reach - bin_x0) / bin_dx)), 0), n_bin - 1)
        top = -1e30
        for i in range(i0, i1 + 1):
            top = max(top, bin_max[i])
        if pos[b, 2] - reach > top:
            continue
        for g in range(body_first[b], body_first[b] + n):
            cx, cy, cz = _world(b, sphere_local[g, 0], sphere_local[g, 1], sphere_local[g, 2], pos, rot)
            r = sphere_radius[g]
            # the quads under the sphere: stations from the bin's first one on, columns by a short scan
            st = bin_first[min(max(int(math.floor((cx - r - bin_x0) / bin_dx)), 0), n_bin - 1)]
            while st < n_st and xs[st] < cx - r:
                st += 1
            s0 = max(st - 1, 0)
            while st < n_st and xs[st] < cx + r:
                st += 1
            s1 = min(st, n_st - 2)
            co = 0
            while co < n_col and ys[co] < cy - r:
                co += 1
            c0 = max(co - 1, 0)
            while co < n_col and ys[co] < cy + r:
                co += 1
            c1 = min(co, n_col - 2)
            found = 0
            for s in range(s0, s1 + 1):
                for c in range(c0, c1 + 1):
                    z00, z10, z11, z01 = zs[s, c], zs[s + 1, c], zs[s + 1, c + 1], zs[s, c + 1]
                    if cz - r > max(max(z00, z10), max(z11, z01)):
                        continue
                    x0, x1, y0, y1 = xs[s], xs[s + 1], ys[c], ys[c + 1]
                    for tri in range(2):
                        if tri == 0:   # (s, c) (s+1, c) (s+1, c+1)
                            qx, qy, qz = _closest_on_triangle(cx, cy, cz, x0, y0, z00, x1, y0, z10, x1, y1, z11)
                        else:          # (s, c) (s+1, c+1) (s, c+1)
                            qx, qy, qz = _closest_on_triangle(cx, cy, cz, x0, y0, z00, x1, y1, z11, x0, y1, z01)
                        dx, dy, dz = cx - qx, cy - qy, cz - qz
                        d2 = dx * dx + dy * dy + dz * dz
                        if d2 >= r * r or d2 == 0.0:
                            continue
                        d = math.sqrt(d2)
                        nx, ny, nz, depth = dx / d, dy / d, dz / d, r - d
                        slot = found
                        for k in range(found):
                            if nx * buf[k, 3] + ny * buf[k, 4] + nz * buf[k, 5] > MERGE_COS:
                                slot = k if depth > buf[k, 6] else -1
                                break
                        if slot == found:
                            if found == buf.shape[0]:
                                continue
                            found += 1
                        if slot >= 0:
                            buf[slot, 0], buf[slot, 1], buf[slot, 2] = qx, qy, qz
                            buf[slot, 3], buf[slot, 4], buf[slot, 5], buf[slot, 6] = nx, ny, nz, depth
                            buf[slot, 7] = mu[s]
            law = sphere_law[g]
            k, ex, al, m, de, cm = _law_row(laws, law)
            for j in range(found):
                px, py, pz = buf[j, 0], buf[j, 1], buf[j, 2]
                vx, vy, vz = _point_velocity(b, px, py, pz, pos, vel, omega)
                fx, fy, fz, fn = law_force(k, ex, al, m * buf[j, 7], de, cm, v_reg, buf[j, 6],
                                           buf[j, 3], buf[j, 4], buf[j, 5], vx, vy, vz)
                _apply(f, b, px, py, pz, fx, fy, fz, pos, rot)
                stats[law] += fn


@njit(cache=True)
def wheel_contacts(f, stats, shoe_body, shoe_side, shoe_pads, shoe_horn, shoe_reach, rim_body, rim_side, rim_geom,
                   sphere_local, sphere_radius, pad_law, horn_law, laws, v_reg, pos, rot, vel, omega):
    """Pads and horns of every shoe on the rims of its side. ``shoe_pads`` (N, P) sphere indices
    (-1 unused), ``shoe_horn`` (N,) (-1 none), ``rim_geom`` (W, 6): radius, half gap, disc width,
    face depth [m], the pads' and the horns' Coulomb coefficient on that rim [-] (in place of the
    laws' own). ``stats[L + w]`` (L laws) sums the vertical force on rim w of its contacts above
    its axle [N] (a run of the track lying on the wheel from above: not a load the wheel carries)."""
    n_laws = laws.shape[0]
    pk, pe, pa, _, pd, pc = _law_row(laws, pad_law)     # friction: the rim's own (rim_geom)
    hk, he, ha, _, hd, hc = _law_row(laws, horn_law)
    for w in range(rim_body.shape[0]):
        rb = rim_body[w]
        radius, half_gap, width, face_depth = rim_geom[w, 0], rim_geom[w, 1], rim_geom[w, 2], rim_geom[w, 3]
        pad_mu, horn_mu = rim_geom[w, 4], rim_geom[w, 5]
        for s in range(shoe_body.shape[0]):
            if shoe_side[s] != rim_side[w]:
                continue
            sb = shoe_body[s]
            dx, dy, dz = pos[sb, 0] - pos[rb, 0], pos[sb, 1] - pos[rb, 1], pos[sb, 2] - pos[rb, 2]
            reach = radius + shoe_reach[s]
            if dx * dx + dy * dy + dz * dz > reach * reach:
                continue
            for j in range(shoe_pads.shape[1] + 1):
                g = shoe_pads[s, j] if j < shoe_pads.shape[1] else shoe_horn[s]
                if g < 0:
                    continue
                cx, cy, cz = _world(sb, sphere_local[g, 0], sphere_local[g, 1], sphere_local[g, 2], pos, rot)
                lx, ly, lz = _local(rb, cx, cy, cz, pos, rot)
                if j < shoe_pads.shape[1]:
                    depth, ux, uy, uz, sx, sy, sz = pad_on_rim(lx, ly, lz, sphere_radius[g], radius, half_gap, width)
                    if depth <= 0.0:
                        continue
                    k, ex, al, m, de, cm = pk, pe, pa, pad_mu, pd, pc
                    law = pad_law
                else:
                    depth, side, face_y = horn_on_faces(lx, ly, lz, sphere_radius[g], radius, half_gap, face_depth)
                    if depth <= 0.0:
                        continue
                    ux, uy, uz, sx, sy, sz = 0.0, -side, 0.0, lx, face_y, lz
                    k, ex, al, m, de, cm = hk, he, ha, horn_mu, hd, hc
                    law = horn_law
                px, py, pz = _world(rb, sx, sy, sz, pos, rot)
                nx, ny, nz = _world_vector(rb, ux, uy, uz, rot)
                vax, vay, vaz = _point_velocity(sb, px, py, pz, pos, vel, omega)
                vbx, vby, vbz = _point_velocity(rb, px, py, pz, pos, vel, omega)
                fx, fy, fz, fn = law_force(k, ex, al, m, de, cm, v_reg, depth, nx, ny, nz,
                                           vax - vbx, vay - vby, vaz - vbz)
                _apply(f, sb, px, py, pz, fx, fy, fz, pos, rot)
                _apply(f, rb, px, py, pz, -fx, -fy, -fz, pos, rot)
                stats[law] += fn
                if pz > pos[rb, 2]:
                    stats[n_laws + w] -= fz


@njit(cache=True, inline="always")
def _sphere_pair_geometry(ax, ay, az, ra, bx, by, bz, rb):
    """Unit normal n from sphere b to an overlapping sphere a, the penetration depth [m] and the contact
    point p, which lies between the surfaces: (nx, ny, nz, depth, px, py, pz)."""
    dx, dy, dz = ax - bx, ay - by, az - bz
    d = math.sqrt(dx * dx + dy * dy + dz * dz)
    nx, ny, nz = dx / d, dy / d, dz / d
    depth = ra + rb - d
    s = rb - 0.5 * depth
    return nx, ny, nz, depth, bx + s * nx, by + s * ny, bz + s * nz


@njit(cache=True, inline="always")
def _inverse_point_mass(b, px, py, pz, nx, ny, nz, pos, rot, inv_mass, inv_inertia):
    """1 / m_p [1/kg]: the inverse of body ``b``'s free mass at world point p along the unit normal n,
    1 / m + u^T J^-1 u with u = R^T (r x n) the moment arm in the body frame and J the principal
    inertia (``inv_inertia`` (B, 3) its inverse, ``inv_mass`` (B,) 1 / m)."""
    rx, ry, rz = px - pos[b, 0], py - pos[b, 1], pz - pos[b, 2]
    cx, cy, cz = ry * nz - rz * ny, rz * nx - rx * nz, rx * ny - ry * nx
    ux = rot[b, 0, 0] * cx + rot[b, 1, 0] * cy + rot[b, 2, 0] * cz
    uy = rot[b, 0, 1] * cx + rot[b, 1, 1] * cy + rot[b, 2, 1] * cz
    uz = rot[b, 0, 2] * cx + rot[b, 1, 2] * cy + rot[b, 2, 2] * cz
    return inv_mass[b] + inv_inertia[b, 0] * ux * ux + inv_inertia[b, 1] * uy * uy + inv_inertia[b, 2] * uz * uz


@njit(cache=True, inline="always")
def _sphere_pair_force(f, a, b, nx, ny, nz, depth, px, py, pz, k, ex, al, m, de, cm, v_reg, pos, rot, vel, omega):
    """Force of sphere b (on body b) on an overlapping sphere a (on body a) along the unit normal n from
    b to a, at penetration ``depth`` [m] and contact point p (:func:`_sphere_pair_geometry`), applied
    to both. Returns the normal force [N]. Branch-free: call it only for spheres that overlap."""
    vax, vay, vaz = _point_velocity(a, px, py, pz, pos, vel, omega)
    vbx, vby, vbz = _point_velocity(b, px, py, pz, pos, vel, omega)
    fx, fy, fz, fn = law_force(k, ex, al, m, de, cm, v_reg, depth, nx, ny, nz, vax - vbx, vay - vby, vaz - vbz)
    _apply(f, a, px, py, pz, fx, fy, fz, pos, rot)
    _apply(f, b, px, py, pz, -fx, -fy, -fz, pos, rot)
    return fn


@njit(cache=True)
def tooth_contacts(f, stats, shoe_body, shoe_side, shoe_pins, shoe_reach, sprocket_body, sprocket_side,
                   sprocket_reach, tooth_first, tooth_count, sphere_local, sphere_radius, law, laws, v_reg,
                   pos, rot, vel, omega):
    """Pin-end spheres (``shoe_pins`` (N, 2)) of the shoes near each sprocket against its tooth spheres
    (``tooth_first[w] .. + tooth_count[w]`` of the sphere arrays, on ``sprocket_body[w]``)."""
    k, ex, al, m, de, cm = _law_row(laws, law)
    for w in range(sprocket_body.shape[0]):
        kb = sprocket_body[w]
        for s in range(shoe_body.shape[0]):
            if shoe_side[s] != sprocket_side[w]:
                continue
            sb = shoe_body[s]
            dx, dy, dz = pos[sb, 0] - pos[kb, 0], pos[sb, 1] - pos[kb, 1], pos[sb, 2] - pos[kb, 2]
            reach = sprocket_reach[w] + shoe_reach[s]
            if dx * dx + dy * dy + dz * dz > reach * reach:
                continue
            for j in range(shoe_pins.shape[1]):
                g = shoe_pins[s, j]
                if g < 0:
                    continue
                px, py, pz = _world(sb, sphere_local[g, 0], sphere_local[g, 1], sphere_local[g, 2], pos, rot)
                rp = sphere_radius[g]
                for t in range(tooth_first[w], tooth_first[w] + tooth_count[w]):
                    tx, ty, tz = _world(kb, sphere_local[t, 0], sphere_local[t, 1], sphere_local[t, 2], pos, rot)
                    rr = rp + sphere_radius[t]
                    ddx, ddy, ddz = px - tx, py - ty, pz - tz
                    if ddx * ddx + ddy * ddy + ddz * ddz >= rr * rr:
                        continue
                    nx, ny, nz, depth, cx, cy, cz = _sphere_pair_geometry(px, py, pz, rp, tx, ty, tz, sphere_radius[t])
                    stats[law] += _sphere_pair_force(f, sb, kb, nx, ny, nz, depth, cx, cy, cz,
                                                     k, ex, al, m, de, cm, v_reg, pos, rot, vel, omega)


@njit(cache=True)
def pair_contacts(f, stats, pairs, pair_law, sphere_body, sphere_local, sphere_radius, laws, v_reg,
                  inv_mass, inv_inertia, cap_per_kg, pos, rot, vel, omega):
    """Fixed sphere pairs (``pairs`` (P, 2) sphere indices: the bump stops, neighbouring pads). A pair's
    damping is also held at ``cap_per_kg`` [N s/m per kg] times the pair's free point mass along its
    normal (the two bodies' :func:`_inverse_point_mass` in series): a bump stop's sphere sits on a
    swing arm whose free point mass there, its rotation about its own centre included, is a third of
    the arm's mass, which no mass share sees (:func:`study.vehicle.contact.linear_laws`)."""
    for p in range(pairs.shape[0]):
        i, j = pairs[p, 0], pairs[p, 1]
        a, b = sphere_body[i], sphere_body[j]
        ax, ay, az = _world(a, sphere_local[i, 0], sphere_local[i, 1], sphere_local[i, 2], pos, rot)
        bx, by, bz = _world(b, sphere_local[j, 0], sphere_local[j, 1], sphere_local[j, 2], pos, rot)
        rr = sphere_radius[i] + sphere_radius[j]
        dx, dy, dz = ax - bx, ay - by, az - bz
        if dx * dx + dy * dy + dz * dz >= rr * rr:
            continue
        k, ex, al, m, de, cm = _law_row(laws, pair_law[p])
        nx, ny, nz, depth, px, py, pz = _sphere_pair_geometry(ax, ay, az, sphere_radius[i], bx, by, bz, sphere_radius[j])
        inverse = (_inverse_point_mass(a, px, py, pz, nx, ny, nz, pos, rot, inv_mass, inv_inertia)
                   + _inverse_point_mass(b, px, py, pz, nx, ny, nz, pos, rot, inv_mass, inv_inertia))
        cm = min(cm, cap_per_kg / inverse)
        stats[pair_law[p]] += _sphere_pair_force(f, a, b, nx, ny, nz, depth, px, py, pz,
                                                 k, ex, al, m, de, cm, v_reg, pos, rot, vel, omega)


@njit(cache=True)
def evaluate(q, qt, f, stats, ref_pos, ref_rot, pos, rot, vel, omega, buf, laws, v_reg, active,
             g_body_first, g_body_count, g_body_reach, g_local, g_radius, g_law, xs, ys, zs, mu,
             bin_max, bin_first, bin_x0, bin_dx, sphere_body, sphere_local, sphere_radius,
             shoe_body, shoe_side, shoe_pads, shoe_horn, shoe_pins, shoe_reach,
             rim_body, rim_side, rim_geom, pad_law, horn_law,
             sprocket_body, sprocket_side, sprocket_reach, tooth_first, tooth_count, tooth_law,
             pairs, pair_law, inv_mass, inv_inertia, cap_per_kg):
    """Every contact force for the coordinates ``q``, ``qt`` into ``f`` (zeroed first); ``stats`` (L + W,)
    the summed normal force of each law [N], then each rim's vertical force from above its axle [N]
    (:func:`wheel_contacts`); ``active`` (4,) switches ground, wheels, teeth and fixed
    pairs on (1) or off (0; only to measure what a family costs); ``inv_mass`` (B,) [1/kg],
    ``inv_inertia`` (B, 3) [1/(kg m^2)] and ``cap_per_kg`` [N s/(m kg)] bound the fixed pairs' damping
    (:func:`pair_contacts`)."""
    f[:] = 0.0
    stats[:] = 0.0
    body_states(q, qt, ref_pos, ref_rot, pos, rot, vel, omega)
    if active[0]:
        ground_contacts(f, stats, g_body_first, g_body_count, g_body_reach, g_local, g_radius, g_law,
                        laws, v_reg, xs, ys, zs, mu, bin_max, bin_first, bin_x0, bin_dx, buf, pos, rot, vel, omega)
    if active[1]:
        wheel_contacts(f, stats, shoe_body, shoe_side, shoe_pads, shoe_horn, shoe_reach, rim_body, rim_side, rim_geom,
                       sphere_local, sphere_radius, pad_law, horn_law, laws, v_reg, pos, rot, vel, omega)
    if active[2]:
        tooth_contacts(f, stats, shoe_body, shoe_side, shoe_pins, shoe_reach, sprocket_body, sprocket_side,
                       sprocket_reach, tooth_first, tooth_count, sphere_local, sphere_radius, tooth_law, laws, v_reg,
                       pos, rot, vel, omega)
    if active[3]:
        pair_contacts(f, stats, pairs, pair_law, sphere_body, sphere_local, sphere_radius, laws, v_reg,
                      inv_mass, inv_inertia, cap_per_kg, pos, rot, vel, omega)


def empty_work(bodies: int) -> dict:
    """Scratch arrays of one kernel (allocated once per model): body states and the ground buffer."""
    return {"pos": np.zeros((bodies, 3)), "rot": np.zeros((bodies, 3, 3)), "vel": np.zeros((bodies, 3)),
            "omega": np.zeros((bodies, 3)), "buf": np.zeros((MAX_GROUND_CONTACTS, 8))}
