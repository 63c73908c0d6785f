"""How faithful a study is: what its runs were (length, step, seeds) and how many points it has,
and whether it is a smoke test rather than a result.

Read from the runs' ``scenario.json`` (the run as simulated) and the tables. A study is a smoke
test when any of :func:`smoke_reasons` holds; the reasons are the workbench's own measurements
(benchmarks/RESULTS.md): road runs shorter than :data:`ROAD_RUN_S` leave y1, y2 more than 1.5 %
and y3 up to 15 % from a 10 s window; fewer than :data:`MIN_TEST_POINTS` test points make R² a
number of little weight (not for an adaptive design: its answer is the threshold with the band of
its Gaussian process, study.design.adaptive, and the paper's adaptive studies have no test points); a
quadratic response surface of two variables has 6 coefficients, and fewer than
:data:`MIN_TRAINING_POINTS` training points leave it (and its Q²) barely determined; a step above
the default 1/3000 s or a scaled arm inertia lowers the seat indices by 3-5 %.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from study.report.inputs import StudyData

#: Driven length of a road run below which its ride indices are not converged [s] (the paper: 7 s evaluated).
ROAD_RUN_S = 7.0
#: Test points below which the R² and relative RMSE of the surrogates carry little weight (the paper: 10-15).
MIN_TEST_POINTS = 10
#: Training points below which the 6-coefficient quadratic response surface is barely determined (twice 6).
MIN_TRAINING_POINTS = 12
#: The default and tested step [s] (study.config.solver).
DEFAULT_STEP_S = 1.0 / 3000.0


@dataclass
class Fidelity:
    """What the runs of a study were. Sets hold every distinct value found over the runs'
    scenario.json files (empty when none was found)."""

    driven_s: set = field(default_factory=set)
    settle_s: set = field(default_factory=set)
    step_s: set = field(default_factory=set)
    integrators: set = field(default_factory=set)
    arm_inertia_scale: set = field(default_factory=set)
    road_seeds: set = field(default_factory=set)
    sample_rate_hz: set = field(default_factory=set)
    evaluation_start_s: float | None = None
    training: int = 0
    test: int = 0
    completed: int = 0
    scenarios: int = 0
    ride_study: bool = False
    adaptive: bool = False

    def smoke_reasons(self) -> list[str]:
        """Why the study is a smoke test, one sentence each; empty when it is not one."""
        reasons = []
        if self.ride_study and self.driven_s and min(self.driven_s) < ROAD_RUN_S:
            reasons.append(f"road runs of {_values(self.driven_s)} s driven (ride indices need about {ROAD_RUN_S:g} s: "
                           "shorter runs leave y1, y2 more than 1.5 % and y3 up to 15 % from a 10 s window)")
        if self.test < MIN_TEST_POINTS and not self.adaptive:
            reasons.append(f"{self.test} test point{'s' if self.test != 1 else ''} (R² and relative RMSE need "
                           f"at least {MIN_TEST_POINTS} to mean much; the paper used 10-15)")
        if self.training < MIN_TRAINING_POINTS:
            reasons.append(f"{self.training} training points for a 6-coefficient quadratic response surface "
                           f"(at least {MIN_TRAINING_POINTS} wanted; the paper used 40-64)")
        if self.step_s and max(self.step_s) > DEFAULT_STEP_S * 1.001:
            reasons.append(f"a step of {_values(self.step_s, 1e3, '.3g')} ms, above the tested 1/3000 s "
                           "(seat indices 3-5 % low)")
        if self.arm_inertia_scale and max(self.arm_inertia_scale) != 1.0:
            reasons.append(f"swing-arm tilt inertia scaled by {_values(self.arm_inertia_scale)} (not physical)")
        return reasons


def study_fidelity(data: StudyData) -> Fidelity:
    """The fidelity of a study from its runs' scenario.json and its tables."""
    f = Fidelity(training=len(data.train), test=len(data.test), ride_study=data.kind.ride,
                 completed=sum(r.completed for r in [*data.train, *data.test]),
                 adaptive=(data.meta.get("design") or {}).get("method") == "adaptive")
    evaluation = data.meta.get("evaluation")
    start = evaluation.get("start_s") if isinstance(evaluation, dict) else None
    f.evaluation_start_s = start if isinstance(start, (int, float)) else None
    for scenario in data.scenarios.values():
        if not isinstance(scenario, dict):
            continue
        f.scenarios += 1
        solver, terrain = scenario.get("solver") or {}, scenario.get("terrain") or {}
        driven = scenario.get("duration_s")
        if driven is None and scenario.get("distance_m") and scenario.get("speed_kmh"):
            driven = round(scenario["distance_m"] / (scenario["speed_kmh"] / 3.6), 3)
        for target, value in ((f.driven_s, driven), (f.settle_s, scenario.get("settle_s")),
                              (f.step_s, solver.get("step_size_s")), (f.integrators, solver.get("integrator")),
                              (f.arm_inertia_scale, solver.get("arm_tilt_inertia_scale")),
                              (f.sample_rate_hz, scenario.get("sample_rate_hz"))):
            if value is not None:
                target.add(value)
        if terrain.get("type") == "iso8608" and terrain.get("seed") is not None:
            f.road_seeds.add(terrain["seed"])
    return f


def _values(values: set, factor: float = 1.0, fmt: str = "g") -> str:
    """``1.5`` or ``1.5-8`` (the range of the distinct values)."""
    numbers = sorted(v * factor for v in values)
    low, high = format(numbers[0], fmt), format(numbers[-1], fmt)
    return low if low == high else f"{low}-{high}"


def values_text(values: set, factor: float = 1.0, fmt: str = "g", unit: str = "") -> str:
    """A set of run values as printed, or "not recorded"."""
    if not values:
        return "not recorded (no runs/<key>/scenario.json)"
    if all(isinstance(v, (int, float)) for v in values):
        return f"{_values(values, factor, fmt)} {unit}".rstrip()
    return ", ".join(sorted(map(str, values)))
