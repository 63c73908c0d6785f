"""How ``run-study run`` shows a study's runs as they finish.

On a terminal (stdout and stderr both): a tqdm bar of finished runs / all runs on stderr, with the
failures so far and the expected finish time. Otherwise (output piped to a file, a batch job, ``|
cat``): one line per finished run on stdout, flushed at once, saying how many of all runs are done,
the run's outcome, its time in its worker and what it was::

    quick: run 3 of 11 completed in 41.2 s (training point 2: speed_kmh 27.5, gd_n0_m3 0.00021)

Runs found in the cache are counted in ``n`` from the start and get no line. Disabled (``--quiet``):
nothing.
"""
from __future__ import annotations

import sys
import time
from typing import TextIO


class StudyProgress:
    """Progress of one study's runs: ``total`` runs, ``records`` (key -> record or None while
    pending) the runs known at the start; ``enabled`` False shows nothing. ``stream`` (stdout by
    default) receives the lines; ``interactive`` (default: stdout and stderr are terminals)
    chooses the bar instead."""

    def __init__(self, name: str, total: int, records: dict[str, dict | None], enabled: bool,
                 stream: TextIO | None = None, interactive: bool | None = None):
        from tqdm import tqdm

        finished = [r for r in records.values() if r is not None]
        self.name, self.total = name, total
        self.position = len(finished)
        self.failed = sum(r["outcome"] == "failed" for r in finished)
        self.remaining = total - self.position
        self.done = 0
        self.started = time.monotonic()
        self.stream = stream or sys.stdout
        if interactive is None:
            interactive = sys.stdout.isatty() and sys.stderr.isatty()
        self.lines = enabled and not interactive
        self.bar = tqdm(total=total, initial=self.position, desc=name, unit="run", dynamic_ncols=True,
                        disable=not enabled or not interactive)
        self.bar.set_postfix(failed=self.failed)

    def update(self, record: dict, what: str = "") -> None:
        """One more run finished with ``record`` (its responses.json record); ``what`` says which
        run it was (its table, point and design values)."""
        self.done += 1
        self.position += 1
        self.remaining -= 1
        self.failed += record["outcome"] == "failed"
        if self.lines:
            print(finished_line(self.name, self.position, self.total, record, what), file=self.stream, flush=True)
            return
        left_s = (time.monotonic() - self.started) / self.done * self.remaining
        finish = time.strftime("%H:%M", time.localtime(time.time() + left_s))
        self.bar.set_postfix(failed=self.failed, finish=finish, refresh=False)
        self.bar.update(1)

    def __enter__(self) -> "StudyProgress":
        return self

    def __exit__(self, *exc) -> None:
        self.bar.close()


def finished_line(name: str, n: int, total: int, record: dict, what: str = "") -> str:
    """``quick: run 3 of 11 completed in 41.2 s (what)``; a run that did not complete adds its reason."""
    wall = record.get("wall_time_s")
    took = f" in {wall:.1f} s" if isinstance(wall, (int, float)) else ""
    reason = f": {record['reason']}" if record.get("outcome") != "completed" and record.get("reason") else ""
    return f"{name}: run {n} of {total} {record.get('outcome', '?')}{took}{reason}" + (f" ({what})" if what else "")
