"""benchmarks/stop_chatter.py's counts on signals whose answer is known: a stop pressed smoothly (a
half-sine over many steps) counts no chatter; one going on and off at every step counts each."""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

from stop_chatter import chatter_counts  # noqa: E402


def rows(depth, rate, force):
    return np.stack([depth, rate, force], axis=-1)[:, None, :]    # (steps, 1 stop, 3)


def test_a_smooth_press_is_no_chatter():
    t = np.linspace(0.0, 1.0, 300)
    depth = 0.01 * np.sin(np.pi * t)
    force = 5e7 * depth
    counts = chatter_counts(rows(depth, np.gradient(depth, t), force))
    assert counts == {"pressed_steps": int(np.sum(depth > 0)), "max_force_n": float(force.max()), "on_off_on": 0, "zigzags": 0}


def test_a_stop_on_and_off_at_every_step_counts_each_step():
    steps = 100
    depth = np.full(steps, 0.02)
    rate = np.where(np.arange(steps) % 2 == 0, 1.0, -1.0)          # the rate flips every step
    force = np.where(rate > 0, 1.5e6, 0.0)                          # pressing, then pulled apart (clipped)
    counts = chatter_counts(rows(depth, rate, force))
    assert counts["on_off_on"] == steps // 2 - 1
    assert counts["zigzags"] == steps - 2
