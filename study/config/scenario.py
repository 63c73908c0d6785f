"""Run scenario: one simulation of one vehicle on one terrain at one speed.

Two forms share every field but ``vehicle``:

- :class:`RunScenarioFile` is what the YAML file holds (``vehicle`` is a path, relative to the
  scenario file);
- :class:`RunScenario` is the resolved run that the simulation takes (``vehicle`` is the
  loaded :class:`~study.config.vehicle.VehicleSpec`). It is plain data: picklable, and its
  canonical JSON is the run's cache key.
"""
from __future__ import annotations

from typing import Literal, Optional

from pydantic import Field, model_validator

from study.config.base import StrictModel
from study.config.solver import SolverSettings
from study.config.terrain import MAX_ROAD_M, TerrainSpec
from study.config.vehicle import VehicleSpec


#: Longest simulated driving time [s] (the model runs 6-7 wall seconds per simulated second), given
#: as ``duration_s`` or implied by ``distance_m / speed``.
MAX_DRIVE_S = 3600.0
#: Fewest samples a run's driving records (a record with a time step: a rate, a spectrum, a report).
MIN_DRIVE_SAMPLES = 2
#: Most solver steps of a run's settling and nominal drive: 4.6 simulated hours at the default
#: 1/3000 s step, above the longest run (an hour at 1/6000 s is 22 million); more is a typing error
#: such as ``step_size_s: 1e-9``.
MAX_STEPS = 50_000_000
#: Most samples of a run's nominal drive (2 million rows of every channel: about 2 GB while the run
#: holds them; an hour at the default 500 Hz is 1.8 million, an obstacle run held at its time limit
#: twice its nominal drive).
MAX_SAMPLES = 2_000_000
#: Shortest and longest settling at standstill [s]: settle_s = 0 gives no static state to start from
#: (an IndexError); 0.01 s is 5 steps at the largest step_size_s (2e-3 s), 30 at the default.
MIN_SETTLE_S, MAX_SETTLE_S = 0.01, 60.0


class _RunFields(StrictModel):
    kind: Literal["run"] = Field("run", description="File kind marker: 'run'.")
    name: str = Field("run", description="Short name of the run (used in reports and folder names).")
    description: str = Field("", description="Free text.")
    terrain: TerrainSpec = Field(..., description="Ground the vehicle drives on (see the terrain types).")
    speed_kmh: float = Field(..., gt=0, le=120, description="Target hull forward speed [km/h].")
    duration_s: Optional[float] = Field(
        None, gt=0, le=MAX_DRIVE_S, description="Simulated driving time after settling [s]. Give this or distance_m.")
    distance_m: Optional[float] = Field(
        None, gt=0, le=MAX_ROAD_M,
        description="Driving distance after settling [s = distance_m / speed]. Give this or duration_s.")
    settle_s: float = Field(
        1.0, ge=MIN_SETTLE_S, le=MAX_SETTLE_S,
        description="Settling time at standstill before driving [s]: long enough for the static state the runs "
        "start from to be measured (at least 0.01 s; 1 s lets the suspension settle).")
    sample_rate_hz: float = Field(500.0, ge=250, le=2000, description="Output sample rate of the signals [Hz].")
    solver: SolverSettings = Field(default_factory=SolverSettings, description="Solver settings (overrides).")

    @model_validator(mode="after")
    def _duration_or_distance(self):
        if self.duration_s is None and self.distance_m is None:
            raise ValueError("give duration_s or distance_m")
        if self.duration_s is not None and self.distance_m is not None:
            raise ValueError("give duration_s or distance_m, not both")
        return self

    @property
    def drive_time_s(self) -> float:
        """Simulated driving time after settling [s]."""
        if self.duration_s is not None:
            return float(self.duration_s)
        return float(self.distance_m) / (self.speed_kmh / 3.6)

    @property
    def speed_mps(self) -> float:
        """Target speed [m/s]."""
        return self.speed_kmh / 3.6


#: Length a run needs beyond the distance the hull centre of mass drives: the vehicle's front half
#: (about 4 m for a 40 t vehicle) plus a stopping margin [m].
ROAD_MARGIN_M = 10.0


def semantic_problems(run: _RunFields) -> list[tuple[str, str]]:
    """Checks across fields, as (dotted field, message): e.g. a road shorter than the run, a drive
    too short to record or too long to run, an obstacle under the vehicle at the start
    (:mod:`study.config.stance`). A road too large to mesh is refused by
    :func:`study.terrain.build.build_terrain` before it allocates (:mod:`study.terrain.size`)."""
    problems = _size_problems(run)
    if problems:
        return problems  # the checks below would work on sizes no run can have
    needed = run.speed_mps * run.drive_time_s + ROAD_MARGIN_M
    if run.terrain.length_m < needed:
        problems.append(("terrain.length_m",
                         f"road of {run.terrain.length_m:g} m is shorter than the run needs: "
                         f"{run.speed_kmh:g} km/h for {run.drive_time_s:g} s is "
                         f"{run.speed_mps * run.drive_time_s:.1f} m, plus {ROAD_MARGIN_M:g} m margin"))
    steps = 1.0 / (run.sample_rate_hz * run.solver.step_size_s)
    if abs(steps - round(steps)) > 1e-6 * steps or round(steps) < 1:
        rate = 1.0 / run.solver.step_size_s
        divisions = [rate / k for k in range(1, int(rate // 250) + 1) if rate / k <= 2000.0]
        choices = ", ".join(f"{r:g}" for r in ([r for r in divisions if abs(r - round(r)) < 1e-9] or divisions))
        problems.append(("sample_rate_hz",
                         f"{run.sample_rate_hz:g} Hz is not the solver rate {rate:g} Hz (step "
                         f"{run.solver.step_size_s:.6g} s) divided by a whole number: signals are taken at "
                         f"steps; choose one of {choices} Hz"))
    position = getattr(run.terrain, "position_m", None)
    if position is not None and position >= run.terrain.length_m:
        problems.append(("terrain.position_m",
                         f"obstacle at {position:g} m lies beyond the end of the road ({run.terrain.length_m:g} m)"))
    vehicle = run.vehicle
    if not isinstance(vehicle, VehicleSpec):
        return problems
    from study.config.stance import obstacle_problems

    problems += obstacle_problems(run)
    if run.solver.contact == "general" and vehicle.contact.ground_friction_decay_spm:
        problems.append(("solver.contact",
                         f"the vehicle's contact.ground_friction_decay_spm is {vehicle.contact.ground_friction_decay_spm:g} "
                         "s/m, which Exudyn's GeneralContact cannot apply (one Coulomb coefficient per material pair): "
                         "use contact 'vehicle' or a vehicle file with 0"))
    return problems


def _size_problems(run: _RunFields) -> list[tuple[str, str]]:
    """The drive's length in time, samples and solver steps against :data:`MIN_DRIVE_SAMPLES`,
    :data:`MAX_DRIVE_S`, :data:`MAX_SAMPLES` and :data:`MAX_STEPS`, counted over the nominal drive (an
    obstacle run that has not crossed may drive on to twice that plus its stuck time)."""
    field = "duration_s" if run.duration_s is not None else "distance_m"
    drive_s, sample_s = run.drive_time_s, 1.0 / run.sample_rate_hz
    given = (f"a drive of {drive_s:.4g} s" if run.duration_s is not None
             else f"{run.distance_m:g} m at {run.speed_kmh:g} km/h is a drive of {drive_s:.4g} s")
    if drive_s > MAX_DRIVE_S:
        return [(field, f"{given}, longer than the {MAX_DRIVE_S:g} s a run may last")]
    if drive_s < MIN_DRIVE_SAMPLES * sample_s:
        return [(field, f"{given}, shorter than the {MIN_DRIVE_SAMPLES} samples a run must record "
                        f"({MIN_DRIVE_SAMPLES * sample_s:g} s at {run.sample_rate_hz:g} Hz)")]
    samples = drive_s * run.sample_rate_hz
    if samples > MAX_SAMPLES:
        return [(field, f"{given}: at {run.sample_rate_hz:g} Hz {samples:,.0f} samples, more than the "
                        f"{MAX_SAMPLES:,} a run may hold")]
    steps = (run.settle_s + drive_s) / run.solver.step_size_s
    if steps > MAX_STEPS:
        return [("solver.step_size_s", f"a step of {run.solver.step_size_s:g} s over {run.settle_s + drive_s:.4g} s "
                                       f"(settling and driving) is {steps:,.0f} steps, more than the {MAX_STEPS:,} "
                                       f"a run may take")]
    return []


class RunScenarioFile(_RunFields):
    """A run scenario YAML file (``kind: run``)."""

    vehicle: str = Field(..., description="Path of the vehicle file, relative to this file.")


class RunScenario(_RunFields):
    """A resolved run: the vehicle file loaded. What :func:`study.run.simulate.simulate` takes."""

    vehicle: VehicleSpec
