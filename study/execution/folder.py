"""A study folder owned by one process at a time, holding one study, with no stale derived files.

- :class:`FolderLock`: ``<study>/study.lock`` holds the owner's ``pid``, ``host``, process start
  time, ``started_utc`` and ``command`` (JSON). It is created with ``O_CREAT | O_EXCL``, so only
  one process can own the folder; a second :class:`FolderLock` on it raises
  :class:`~study.shared.errors.InputError` (exit code 2) naming the owner. A lock whose owner is gone
  (its pid no longer runs on this host, or runs a process started at another time: a reused pid)
  is stale and taken over; a lock held from another host is never taken over (delete the file by
  hand once that process is gone). The lock is re-entrant within one process and removed on
  release.
- :func:`check_same_study`: a folder whose ``study.json`` names another study is refused unless
  ``force``.
- :func:`remove_stale_derived`: what is derived from the tables (``fit.json``,
  ``thresholds.json``, the report) is removed when the tables change, and ``passability.json``
  when it was computed for another vehicle, so a second study never shows the surfaces, speeds
  or limits of the first.
"""
from __future__ import annotations

import json
import math
import os
import shutil
import socket
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

from study.shared.errors import InputError, Problem

LOCK_FILE = "study.lock"
STUDY_JSON = "study.json"
#: Files rebuilt from table.csv / test.csv by study.answers.pipeline.after_study and the report.
TABLE_DERIVED = ("fit.json", "thresholds.json", "report.html", "report.xlsx")
TABLE_DERIVED_DIRS = ("tables",)
PASSABILITY_FILE = "passability.json"

_held: dict[Path, "FolderLock"] = {}  # locks this process owns, by resolved folder


def _process_start(pid: int) -> str | None:
    """Start time of process ``pid`` in clock ticks since boot (``/proc/<pid>/stat`` field 22), or
    None where there is no /proc."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return stat[stat.rindex(")") + 2:].split()[19]


def _alive(owner: dict) -> bool:
    """Whether the owner recorded in a lock still runs (on this host)."""
    pid = owner.get("pid")
    if not isinstance(pid, int) or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass  # runs, as another user
    started = owner.get("process_start")
    return started is None or _process_start(pid) in (None, started)


def _describe(owner: dict) -> str:
    command = " ".join(owner.get("command") or [])[:200]
    return (f"pid {owner.get('pid')} on host {owner.get('host')} since {owner.get('started_utc')}"
            + (f" ({command})" if command else ""))


class FolderLock:
    """Exclusive ownership of a study folder (see the module docstring); a context manager."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        self.path = self.folder / LOCK_FILE
        self.depth = 0
        self._outer: FolderLock | None = None  # the lock this process already held on the folder

    def acquire(self) -> "FolderLock":
        key = self.folder.resolve()
        held = _held.get(key)
        if held is not None:
            held.depth += 1
            self._outer = held
            return held
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(Problem(str(self.folder), 0, 0, "--out",
                                     f"cannot use as a study folder: {exc.strerror or exc}")) from None
        me = {"pid": os.getpid(), "host": socket.gethostname(), "process_start": _process_start(os.getpid()),
              "started_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"), "command": sys.argv}
        text = json.dumps(me, indent=1).encode("utf-8")
        for _ in range(20):
            try:
                fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o644)
            except FileExistsError:
                owner = self._owner()
                if owner is None:  # being written right now: look again
                    time.sleep(0.05)
                    continue
                if not owner:  # released meanwhile: try again at once
                    continue
                if owner.get("host") == me["host"] and not _alive(owner):
                    self._remove_stale(owner)
                    continue
                raise InputError(Problem(str(self.folder), 0, 0, "--out",
                                         f"the study folder is in use by {_describe(owner)}; wait for that "
                                         f"run to end or choose another --out (if no such process runs any more, "
                                         f"delete {self.path})")) from None
            try:
                os.write(fd, text)
            finally:
                os.close(fd)
            self.depth = 1
            _held[key] = self
            return self
        raise InputError(Problem(str(self.path), 0, 0, "--out", "could not take the study folder's lock"))

    def _owner(self) -> dict | None:
        try:
            owner = json.loads(self.path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            return {}
        except (OSError, ValueError):
            if time.time() - self._mtime() > 10.0:  # a lock left half-written long ago
                return {"pid": None, "host": socket.gethostname()}
            return None
        return owner if isinstance(owner, dict) else {"pid": None, "host": socket.gethostname()}

    def _mtime(self) -> float:
        try:
            return self.path.stat().st_mtime
        except OSError:
            return time.time()

    def _remove_stale(self, owner: dict) -> None:
        """Remove a dead owner's lock, unless another process replaced it meanwhile."""
        aside = self.path.with_name(f"{LOCK_FILE}.stale.{os.getpid()}")
        try:
            os.rename(self.path, aside)
        except FileNotFoundError:
            return
        try:
            moved = json.loads(aside.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            moved = None
        if moved is not None and moved != owner and _alive(moved):  # a live owner's lock: give it back
            try:
                os.link(aside, self.path)
            except FileExistsError:
                pass
        else:
            print(f"{self.folder}: took over the stale lock of {_describe(owner)} (that process is gone)",
                  file=sys.stderr)
        aside.unlink(missing_ok=True)

    def release(self) -> None:
        if self._outer is not None:
            self._outer, outer = None, self._outer
            outer.release()
            return
        self.depth -= 1
        if self.depth > 0:
            return
        _held.pop(self.folder.resolve(), None)
        try:
            owner = json.loads(self.path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return
        if owner.get("pid") == os.getpid() and owner.get("host") == socket.gethostname():
            self.path.unlink(missing_ok=True)

    def __enter__(self) -> "FolderLock":
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()


def check_same_study(folder: str | Path, name: str, force: bool = False) -> None:
    """Refuse a folder whose study.json belongs to a study of another name, unless ``force``."""
    path = Path(folder) / STUDY_JSON
    if force or not path.is_file():
        return
    try:
        held = json.loads(path.read_text(encoding="utf-8")).get("name")
    except (OSError, ValueError, AttributeError):
        held = None
    if held is None:
        raise InputError(Problem(str(path), 0, 0, "--out", "the folder holds an unreadable study.json: choose "
                                                           "another --out, or --force to rerun it"))
    if held != name:
        raise InputError(Problem(str(path), 0, 0, "--out",
                                 f"the folder holds another study ({held!r}, not {name!r}): choose another "
                                 f"--out, or give --force to replace it"))


def remove_stale_derived(folder: str | Path, tables_changed: bool, vehicle=None) -> list[str]:
    """Remove the derived files whose inputs changed; return their names.

    ``tables_changed``: table.csv or test.csv now differ from the ones the derived files were
    built from. ``vehicle``: the study's :class:`~study.config.vehicle.VehicleSpec`, to check
    ``passability.json`` against (None: left as it is)."""
    out = Path(folder)
    removed = []
    if tables_changed:
        for name in TABLE_DERIVED:
            if (out / name).is_file() or (out / name).is_symlink():
                (out / name).unlink()
                removed.append(name)
        for name in TABLE_DERIVED_DIRS:
            if (out / name).is_dir() and not (out / name).is_symlink():
                shutil.rmtree(out / name)
                removed.append(name)
    if vehicle is not None and (out / PASSABILITY_FILE).is_file() and not passability_matches(out / PASSABILITY_FILE,
                                                                                              vehicle):
        (out / PASSABILITY_FILE).unlink()
        removed.append(PASSABILITY_FILE)
    return removed


def passability_matches(path: Path, vehicle) -> bool:
    """Whether ``passability.json`` was computed for this vehicle: its ``vehicle`` block (name and
    every dimension the formulas use) equals the one computed now, at the friction it records."""
    from study.answers.passability import passability

    try:
        stored = json.loads(path.read_text(encoding="utf-8"))["vehicle"]
        now = passability(vehicle, float(stored["ground_friction"]))["vehicle"]
    except (OSError, ValueError, KeyError, TypeError):
        return False
    if set(stored) != set(now):
        return False
    for key, value in now.items():
        other = stored[key]
        if isinstance(value, float) and isinstance(other, (int, float)):
            if not math.isclose(value, other, rel_tol=1e-9, abs_tol=1e-12):
                return False
        elif value != other:
            return False
    return True
