"""Where numba keeps the compiled contact kernel: the user's cache folder, not the package.

numba's ``cache=True`` writes next to the source by default, which an installed package may not
allow; ``NUMBA_CACHE_DIR`` (read when numba is first imported) moves it. The first run on a machine
compiles the kernel (measured in benchmarks/contact_cost.py); later runs load it from the cache.
"""
from __future__ import annotations

import os
from pathlib import Path


def cache_folder() -> Path:
    """``$XDG_CACHE_HOME/tracked-ride-workbench/numba`` (``~/.cache/...`` when unset)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "tracked-ride-workbench" / "numba"


def configure() -> None:
    """Point numba's cache at :func:`cache_folder` unless the user chose one (before numba is imported)."""
    if "NUMBA_CACHE_DIR" not in os.environ:
        os.environ["NUMBA_CACHE_DIR"] = str(cache_folder())
