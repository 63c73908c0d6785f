"""The compiled contact path (solver ``contact: vehicle``): the vehicle's own contact, in one Exudyn
``ObjectGenericODE2`` over every body's node whose force function calls
:func:`study.vehicle.contact_kernel.evaluate`.

The primitives the subsystems declared (:class:`~study.vehicle.assembly.Assembly`) become the
kernel's arrays once, at build time, with the candidate structure the topology gives: the spheres
that can touch the ground grouped by body, each shoe's pads, horn and pin ends, the rims of each
side, each sprocket's teeth, the bump-stop pairs; the ground is the run's
:class:`~study.terrain.mesh.SurfaceGrid` itself. The laws are :func:`study.vehicle.contact.pair_laws`'.

Exudyn hands the force function the object's coordinates and velocities as Python lists (6 per
body, in body order) and takes the generalised forces back; the conversion is most of what the
path costs beyond the kernel. The kernel is compiled by numba on first use and cached in the user's
cache folder (:func:`study.vehicle.numba_cache.configure`).
"""
from __future__ import annotations

import numpy as np

from study.vehicle.contact import DAMPING_STEP_LIMIT, HORN, HULL, PAD, PIN, STOP, TOOTH, pair_laws
from study.vehicle.exu import exu, items

#: the kernel's law rows, in order (:func:`study.vehicle.contact.pair_laws` names)
LAW_NAMES = ("pad/ground", "pad/wheel", "horn/wheel", "pin/tooth", "hull/ground", "bump stop", "horn/ground",
             "pin/ground", "pad/pad")
#: the law a sphere of each material has on the ground (materials not listed never touch it: the sprocket's
#: teeth meet the ground only through the track, study.vehicle.contact)
GROUND_LAW = {PAD: "pad/ground", HORN: "horn/ground", PIN: "pin/ground", HULL: "hull/ground"}
#: length of the ground's bins [m]: the highest ground in each (a body above it skips the ground
#: test) and the first station at or after its start (where a sphere's station scan begins)
GROUND_BIN_M = 0.25
#: columns of the kernel's rim table: radius, half gap, disc width, face depth [m], pad and horn friction [-]
RIM_COLUMNS = 6
#: the kernel's switches: ground, wheels, teeth, fixed pairs (all on; off only to measure their cost)
ALL_ON = np.ones(4, dtype=np.int64)


def law_table(laws: dict, step_s: float) -> np.ndarray:
    """(L, 6) rows k, exponent, alpha, mu, decay, c_max in :data:`LAW_NAMES` order for the step
    ``step_s`` [s]; a law that takes the ground's own friction has mu = 1 (the ground's coefficient
    multiplies it)."""
    return np.array([[laws[n].k, laws[n].exponent, laws[n].alpha, laws[n].mu if not laws[n].ground_mu else 1.0,
                      laws[n].decay_spm, laws[n].damping_cap_nspm(step_s)] for n in LAW_NAMES], float)


def ground_bins(ground, bin_m: float = GROUND_BIN_M) -> tuple[np.ndarray, np.ndarray, float]:
    """Per ``bin_m`` bin along x: the highest ground height (every quad that overlaps the bin counts)
    and the first station at or after the bin's start; the first bin's start [m]."""
    x, z = ground.x_m, ground.z_m
    x0 = float(x[0])
    count = int(np.ceil((x[-1] - x0) / bin_m)) + 1
    top = np.full(count, -np.inf)
    quad_top = np.maximum(z[:-1].max(axis=1), z[1:].max(axis=1))
    first = np.floor((x[:-1] - x0) / bin_m).astype(int)
    last = np.floor((x[1:] - x0) / bin_m).astype(int)
    for q in range(len(quad_top)):
        top[first[q]:last[q] + 1] = np.maximum(top[first[q]:last[q] + 1], quad_top[q])
    starts = np.searchsorted(x, x0 + bin_m * np.arange(count), side="left").astype(np.int64)
    return top, starts, x0


class VehicleContact:
    """The compiled contact of one built vehicle: its arrays, the Exudyn object and the last forces.

    ``asm`` the assembly (bodies and declared primitives), ``ground`` the run's SurfaceGrid,
    ``friction_regularisation_mps`` the slip speed below which friction is regularised [m/s],
    ``step_s`` the integration step (it bounds the damping, :class:`study.vehicle.contact.PairLaw`) [s]."""

    def __init__(self, asm, ground, friction_regularisation_mps: float, step_s: float):
        from study.vehicle import numba_cache

        numba_cache.configure()
        from study.vehicle import contact_kernel

        self._evaluate = contact_kernel.evaluate
        self.bodies = list(asm.bodies)
        index = {id(b): i for i, b in enumerate(self.bodies)}
        self.law_names = LAW_NAMES
        self.laws = pair_laws(asm.spec)
        law = {n: i for i, n in enumerate(LAW_NAMES)}
        spheres = asm.sphere_list
        nb = len(self.bodies)
        a = {}
        a["laws"] = law_table(self.laws, step_s)
        a["v_reg"] = float(friction_regularisation_mps)
        a["active"] = ALL_ON.copy()
        a["sphere_body"] = np.array([index[id(s.body)] for s in spheres], np.int64)
        a["sphere_local"] = np.array([s.local for s in spheres], float).reshape(-1, 3)
        a["sphere_radius"] = np.array([s.radius for s in spheres], float)
        # ground: spheres that can touch it, grouped by body
        on_ground = [i for i, s in enumerate(spheres) if s.material in GROUND_LAW]
        on_ground.sort(key=lambda i: a["sphere_body"][i])
        g_body = a["sphere_body"][on_ground]
        a["g_local"] = a["sphere_local"][on_ground].copy()
        a["g_radius"] = a["sphere_radius"][on_ground].copy()
        a["g_law"] = np.array([law[GROUND_LAW[spheres[i].material]] for i in on_ground], np.int64)
        a["g_body_count"] = np.bincount(g_body, minlength=nb).astype(np.int64)
        a["g_body_first"] = np.concatenate([[0], np.cumsum(a["g_body_count"])[:-1]]).astype(np.int64)
        reach = np.linalg.norm(a["g_local"], axis=1) + a["g_radius"]
        a["g_body_reach"] = np.zeros(nb)
        np.maximum.at(a["g_body_reach"], g_body, reach)
        a["xs"], a["ys"] = np.asarray(ground.x_m, float), np.asarray(ground.y_m, float)
        a["zs"], a["mu"] = np.ascontiguousarray(ground.z_m, float), np.asarray(ground.friction, float)
        a["bin_max"], a["bin_first"], a["bin_x0"] = ground_bins(ground)
        a["bin_dx"] = GROUND_BIN_M
        # shoes: pads, horn, pin ends; sides by the sign of their y at build time
        self._shoes(a, asm, index, spheres)
        # rims
        rims = asm.rim_list
        self._row = index                                         # body id -> its row in the force vector
        self._rim_of = {id(r.body): w for w, r in enumerate(rims)}  # body id -> its rim
        a["rim_body"] = np.array([index[id(r.body)] for r in rims], np.int64)
        a["rim_side"] = np.array([self._side(r.body, asm) for r in rims], np.int64)
        pad_mu, horn_mu = self.laws["pad/wheel"].mu, self.laws["horn/wheel"].mu
        a["rim_geom"] = np.array([[r.radius_m, 0.5 * r.gap_m, r.disc_width_m, r.face_depth_m,
                                   pad_mu if r.friction is None else r.friction,
                                   horn_mu if r.friction is None else r.friction] for r in rims],
                                 float).reshape(-1, RIM_COLUMNS)
        a["pad_law"], a["horn_law"] = law["pad/wheel"], law["horn/wheel"]
        # sprockets: each sprocket's tooth spheres, declared together (contiguous in the sphere arrays)
        teeth = np.array([i for i, s in enumerate(spheres) if s.material == TOOTH], np.int64)
        tooth_body = a["sphere_body"][teeth]
        sprockets = list(dict.fromkeys(tooth_body.tolist()))
        a["sprocket_body"] = np.array(sprockets, np.int64)
        a["sprocket_side"] = np.array([self._side(self.bodies[b], asm) for b in sprockets], np.int64)
        a["tooth_first"] = np.array([teeth[tooth_body == b][0] for b in sprockets], np.int64)
        a["tooth_count"] = np.array([np.sum(tooth_body == b) for b in sprockets], np.int64)
        for b, first, count in zip(sprockets, a["tooth_first"], a["tooth_count"]):
            if not np.all(a["sphere_body"][first:first + count] == b):
                raise ValueError("the tooth spheres of a sprocket must be declared together")
        a["sprocket_reach"] = np.array([np.max(np.linalg.norm(a["sphere_local"][f:f + n], axis=1)
                                               + a["sphere_radius"][f:f + n])
                                        for f, n in zip(a["tooth_first"], a["tooth_count"])])
        a["tooth_law"] = law["pin/tooth"]
        # bump stops: consecutive pairs (arm sphere, hull sphere)
        stops = np.array([i for i, s in enumerate(spheres) if s.material == STOP], np.int64).reshape(-1, 2)
        neighbours = self._neighbour_pads(asm, index, spheres)
        a["pairs"] = np.concatenate([stops, neighbours]).astype(np.int64).reshape(-1, 2)
        a["pair_law"] = np.array([law["bump stop"]] * len(stops) + [law["pad/pad"]] * len(neighbours), np.int64)
        a["inv_mass"] = np.array([1.0 / b.mass_kg for b in self.bodies], float)
        a["inv_inertia"] = np.array([1.0 / np.asarray(b.inertia_kgm2, float) for b in self.bodies], float).reshape(-1, 3)
        a["cap_per_kg"] = DAMPING_STEP_LIMIT / step_s
        self.arrays = a
        ref = np.array([asm.mbs.GetNodeParameter(b.node, "referenceCoordinates") for b in self.bodies], float)
        self.ref_pos, self.ref_rot = ref[:, :3].copy(), ref[:, 3:].copy()
        self.work = contact_kernel.empty_work(nb)
        self.f = np.zeros(6 * nb)
        self.stats = np.zeros(len(LAW_NAMES) + len(a["rim_body"]))
        self._system_index = None
        self.object = asm.mbs.AddObject(items.ObjectGenericODE2(
            nodeNumbers=[b.node for b in self.bodies], massMatrix=_empty_matrix(6 * nb),
            forceUserFunction=self._force, visualization=items.VObjectGenericODE2(show=False)))
        self._args = self._argument_tuple()

    # -- build helpers --------------------------------------------------------------------------------
    @staticmethod
    def _side(body, asm) -> int:
        """0 for a body left of the hull's centre plane at build time, 1 for one right of it."""
        return 0 if body.position[1] >= asm.origin[1] else 1

    def _shoes(self, a: dict, asm, index: dict, spheres) -> None:
        shoes = sorted({index[id(s.body)] for s in spheres if s.material in (PAD, PIN, HORN)})
        row = {b: k for k, b in enumerate(shoes)}
        pads = [[] for _ in shoes]
        pins = [[] for _ in shoes]
        horn = np.full(len(shoes), -1, np.int64)
        for i, s in enumerate(spheres):
            b = index[id(s.body)]
            if b not in row:
                continue
            if s.material == PAD:
                pads[row[b]].append(i)
            elif s.material == PIN:
                pins[row[b]].append(i)
            elif s.material == HORN:
                horn[row[b]] = i
        width = max([1] + [len(p) for p in pads])
        a["shoe_body"] = np.array(shoes, np.int64)
        a["shoe_side"] = np.array([self._side(self.bodies[b], asm) for b in shoes], np.int64)
        a["shoe_pads"] = np.array([p + [-1] * (width - len(p)) for p in pads], np.int64)
        pin_width = max([1] + [len(p) for p in pins])
        a["shoe_pins"] = np.array([p + [-1] * (pin_width - len(p)) for p in pins], np.int64)
        a["shoe_horn"] = horn
        local, radius = a["sphere_local"], a["sphere_radius"]
        a["shoe_reach"] = np.array([max(np.linalg.norm(local[i]) + radius[i] for i in pads[k] + pins[k]
                                        + ([int(horn[k])] if horn[k] >= 0 else [])) for k in range(len(shoes))], float)

    @staticmethod
    def _neighbour_pads(asm, index: dict, spheres) -> np.ndarray:
        """Pairs (P, 2) of sphere indices: in each wheel lane, a shoe's front pad and the next shoe's rear
        pad (the shoes meet there when the chain bends far about a pin: 52 deg for the reference shoe)."""
        by_body: dict[int, list[int]] = {}
        for i, s in enumerate(spheres):
            if s.material == PAD:
                by_body.setdefault(index[id(s.body)], []).append(i)
        shoes = [index[id(b)] for b in asm.bodies if index[id(b)] in by_body]   # in loop order, side by side
        pairs = []
        for side in (0, 1):
            loop = [b for b in shoes if (asm.bodies[b].position[1] >= asm.origin[1]) == (side == 0)]
            for k, b in enumerate(loop):
                nxt = loop[(k + 1) % len(loop)]
                for lane in (+1.0, -1.0):
                    front = max((i for i in by_body[b] if spheres[i].local[1] * lane > 0), key=lambda i: spheres[i].local[0])
                    rear = min((i for i in by_body[nxt] if spheres[i].local[1] * lane > 0), key=lambda i: spheres[i].local[0])
                    pairs.append((front, rear))
        return np.array(pairs, np.int64).reshape(-1, 2)

    def _argument_tuple(self) -> tuple:
        a, w = self.arrays, self.work
        return (self.f, self.stats, self.ref_pos, self.ref_rot, w["pos"], w["rot"], w["vel"], w["omega"], w["buf"],
                a["laws"], a["v_reg"], a["active"], a["g_body_first"], a["g_body_count"], a["g_body_reach"],
                a["g_local"], a["g_radius"], a["g_law"], a["xs"], a["ys"], a["zs"], a["mu"], a["bin_max"],
                a["bin_first"], a["bin_x0"], a["bin_dx"], a["sphere_body"], a["sphere_local"], a["sphere_radius"],
                a["shoe_body"], a["shoe_side"], a["shoe_pads"], a["shoe_horn"], a["shoe_pins"], a["shoe_reach"],
                a["rim_body"], a["rim_side"], a["rim_geom"], a["pad_law"], a["horn_law"],
                a["sprocket_body"], a["sprocket_side"], a["sprocket_reach"], a["tooth_first"], a["tooth_count"],
                a["tooth_law"], a["pairs"], a["pair_law"], a["inv_mass"], a["inv_inertia"], a["cap_per_kg"])

    # -- every force evaluation -------------------------------------------------------------------------
    def _force(self, mbs, t, item, q, qt):
        self._evaluate(np.asarray(q, float), np.asarray(qt, float), *self._args)
        return self.f

    def evaluate(self, q: np.ndarray, qt: np.ndarray) -> np.ndarray:
        """The generalised contact forces (6 B,) for object coordinates ``q``, ``qt`` (6 B,) [N, N m]."""
        self._evaluate(np.asarray(q, float), np.asarray(qt, float), *self._args)
        return self.f

    def set_active(self, ground: bool = True, wheels: bool = True, teeth: bool = True, pairs: bool = True) -> None:
        """Switch contact families off (only to measure what they cost: a vehicle without them falls)."""
        self.arrays["active"][:] = [ground, wheels, teeth, pairs]

    def system_forces(self) -> np.ndarray:
        """Generalised contact force on every ODE2 coordinate of the system, of the last evaluation [N, N m]."""
        if self._system_index is None:
            self._system_index = np.concatenate([b.ode2 + np.arange(6) for b in self.bodies])
            self._system_size = int(self._system_index.max()) + 1
        out = np.zeros(self._system_size)
        out[self._system_index] = self.f
        return out

    def wheel_loads_z(self, bodies) -> np.ndarray:
        """The vertical load [N] each of ``bodies`` (rimmed wheels) carries from its contacts below its
        axle, of the last evaluation: its vertical contact force less that of contacts above its axle (a
        slack run of the track lying on it). Upward positive; the laws never pull, so never below zero."""
        above = self.stats[len(self.law_names):]
        return np.array([self.f[6 * self._row[id(b)] + 2] - above[self._rim_of[id(b)]] for b in bodies])

    def normal_force_by_law(self) -> dict[str, float]:
        """Summed normal force of each pair law in the last evaluation [N]."""
        return dict(zip(self.law_names, map(float, self.stats)))


def _empty_matrix(n: int):
    """An empty sparse n x n mass matrix (the contact object adds forces, no mass)."""
    m = exu.MatrixContainer()
    m.SetWithSparseMatrixCSR(n, n, np.zeros((0, 3)), useDenseMatrix=False)
    return m
