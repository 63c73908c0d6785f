"""File writes: atomic (a temporary file in the same folder, then ``os.replace``, so a reader or a
study resumed after Ctrl-C never sees half a file), with the permissions of the user's umask, logs
that never follow a planted symbolic link, and output folders checked before any work."""
from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import IO, Any, Callable

from study.shared.errors import InputError, Problem


def current_umask() -> int:
    """The process's umask (read from /proc where there is one, so no thread sees it changed)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def atomic_write(path: str | os.PathLike, writer: Callable) -> None:
    """Call ``writer(binary_file)`` on a temporary file beside ``path``, then move it into place.

    The file gets mode ``0o666 & ~umask``, as ``open()`` would give it (mkstemp's 0600 would make
    a study's results unreadable to the group that shares its folder)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".tmp")
    try:
        os.fchmod(fd, 0o666 & ~current_umask())
        with os.fdopen(fd, "wb") as f:
            writer(f)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_text(path: str | os.PathLike, text: str) -> None:
    """Write a UTF-8 text file atomically."""
    atomic_write(path, lambda f: f.write(text.encode("utf-8")))


def write_json(path: str | os.PathLike, obj: Any, sort_keys: bool = True) -> None:
    """Write ``obj`` as strict JSON (no NaN), indented, with a trailing newline, atomically."""
    write_text(path, json.dumps(obj, indent=2, sort_keys=sort_keys, allow_nan=False) + "\n")


def open_no_follow(path: str | os.PathLike) -> IO[str]:
    """Open ``path`` for writing (truncated, UTF-8 text) without following a symbolic link there:
    a link planted in its place raises ``OSError`` (ELOOP) instead of overwriting its target."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | getattr(os, "O_NOFOLLOW", 0), 0o666)
    return os.fdopen(fd, "w", encoding="utf-8")


def check_output_dir(path: str | os.PathLike, argument: str = "--out") -> Path:
    """Create the output folder ``path`` if needed and check that files can be written in it;
    a path naming a file, or a folder that cannot be created or written, is an InputError
    naming ``argument``. Call it before any long computation."""
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise InputError(Problem(argument, 0, 0, argument.lstrip("-").replace("-", "_"),
                                 f"{out} exists and is not a folder"))
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=out, prefix=".write-check.")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(Problem(argument, 0, 0, argument.lstrip("-").replace("-", "_"),
                                 f"cannot write in {out}: {exc.strerror or exc}")) from None
    return out


def check_output_file(path: str | os.PathLike, argument: str = "--out") -> Path:
    """Check that the file ``path`` can be written (its folder is created if needed); a folder of
    that name, or a folder that cannot be written, is an InputError naming ``argument``."""
    target = Path(path)
    if target.is_dir():
        raise InputError(Problem(argument, 0, 0, argument.lstrip("-").replace("-", "_"),
                                 f"{target} is a folder; give a file name"))
    check_output_dir(target.parent if str(target.parent) else ".", argument)
    if target.exists() and not os.access(target, os.W_OK):
        raise InputError(Problem(argument, 0, 0, argument.lstrip("-").replace("-", "_"),
                                 f"cannot write {target}: permission denied"))
    return target
