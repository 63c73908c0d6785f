"""Shared test fixtures: paths of the repository's folders."""
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture
def repo() -> Path:
    return REPO


@pytest.fixture
def scenarios_copy(tmp_path: Path) -> Path:
    """A writable copy of scenarios/ (so tests can break files without touching the originals)."""
    import shutil

    dest = tmp_path / "scenarios"
    shutil.copytree(REPO / "scenarios", dest)
    return dest
