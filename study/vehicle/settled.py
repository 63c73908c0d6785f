"""Settled states shared by the runs of a study (no Exudyn): settle once, drive many times.

Every run of a study starts with the same vehicle standing on the same flat lead-in, so the
``settle_s`` seconds at standstill end in the same state. :class:`SettledStore` keeps that state
(``.npz``: the ODE2 coordinates at the end of settling, the speed controller's state and the
static figures) in a folder under a key of everything the settling depends on:

- the resolved vehicle and solver settings, ``settle_s``, the model version, the Exudyn version;
- the ground triangles under the vehicle's footprint (every triangle with a corner at
  |x| <= 5 m, corners rounded to 1 nm, with their friction), so a road starting with a bump, or
  the same flat lead-in meshed differently (a flat terrain's long strips vs a road's pavement
  grid), is a different key.

A run that finds its key loads the state and goes straight to driving; one that does not settles
and stores it (atomically: two workers settling the same key at once both write the same file).
Measured: a run driving from a stored state is bitwise identical to the run that settled it
(``tests/integration/test_vehicle_runs.py::test_settled_state_reuse``); the same flat lead-in
meshed as strips or as pavement settles to states that differ at round-off level, and
contact-rich driving amplifies that to a 2 % pointwise difference in seat acceleration after
0.4 s, hence the mesh, not only the heights, in the key.
"""
from __future__ import annotations

import hashlib
import io
import json
from pathlib import Path

import numpy as np

from study.shared.files import atomic_write

#: half length of the footprint whose ground triangles enter the key [m] (the vehicle is about 7 m long)
FOOTPRINT_HALF_LENGTH_M = 5.0


def settle_key(scenario, points: np.ndarray, triangles: np.ndarray, friction: np.ndarray,
               exudyn_version: str, model_version: str) -> str:
    """sha256 hex of what the settled state depends on (see the module docstring).

    ``points`` (N, 3) [m], ``triangles`` (M, 3), ``friction`` (M,) [-]: the ground mesh the run builds."""
    corners = np.asarray(points, float)[np.asarray(triangles, int)]  # (M, 3, 3)
    near = np.any(np.abs(corners[..., 0]) <= FOOTPRINT_HALF_LENGTH_M, axis=1)
    footprint = np.round(corners[near].reshape(-1, 9) * 1e9).astype(np.int64)
    mu = np.round(np.asarray(friction, float)[near] * 1e9).astype(np.int64)
    payload = {
        "vehicle": scenario.vehicle.model_dump(mode="json"),
        "solver": scenario.solver.model_dump(mode="json"),
        "settle_s": float(scenario.settle_s),
        "model_version": model_version,
        "exudyn": exudyn_version,
        "footprint_triangles_nm": footprint.tolist(),
        "footprint_friction": mu.tolist(),
    }
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


class SettledStore:
    """Folder of settled states, one ``<key16>.npz`` per key."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)

    def path(self, key: str) -> Path:
        return self.folder / f"{key[:16]}.npz"

    def load(self, key: str) -> dict | None:
        """The stored state of ``key`` (``q`` (n,) ODE2 coordinates [m, rad], ``controller`` dict,
        ``static`` dict), or None when there is none or the file is unreadable or of another key."""
        p = self.path(key)
        if not p.is_file():
            return None
        try:
            with np.load(p, allow_pickle=False) as data:
                meta = json.loads(str(data["meta"]))
                if meta.get("key") != key:
                    return None
                return {"q": np.array(data["q"], float), "controller": meta["controller"], "static": meta["static"]}
        except (OSError, ValueError, KeyError):
            return None

    def save(self, key: str, q: np.ndarray, controller: dict, static: dict) -> None:
        """Store a settled state atomically."""
        meta = json.dumps({"key": key, "controller": controller, "static": static}, allow_nan=False)

        def write(f):
            buf = io.BytesIO()
            np.savez(buf, q=np.asarray(q, float), meta=np.array(meta))
            f.write(buf.getvalue())

        atomic_write(self.path(key), write)
