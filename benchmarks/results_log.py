"""Appending a benchmark's printed figures to benchmarks/RESULTS.md under a dated, committed heading."""
from __future__ import annotations

import datetime
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def append_results(script: str, body: str) -> None:
    """Append ``## <script>, <date> commit <short hash>`` and ``body`` (markdown) to RESULTS.md."""
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True,
                            text=True).stdout.strip()
    with open(REPO / "benchmarks" / "RESULTS.md", "a") as f:
        f.write(f"\n## {script}, {datetime.date.today()} commit {commit}\n\n{body.rstrip()}\n")
