"""The responses a study can fit: the paper's y1..y5 and the driver's absorbed power, one row each.

A response is a column of the study tables, its unit in its name (``y1_driver_av_mps2``). Each row
says how the report prints it (label, short label, unit, and another unit to show it in where one
reads better), its limit in the paper (section 1), and what it limits:

- ``ride``: a ride index; on a road its limit gives a threshold speed per roughness, and the
  lowest of them is the ride-limited speed;
- ``shock``: the obstacle shock index; its limit gives the rated speed per obstacle size;
- ``companion``: recorded and shown against its limit; on a road its limit gives a threshold speed
  per roughness too, shown beside the ride indices' but not part of the ride-limited speed (the
  driver's absorbed power, whose 6 W limit is the NRMM ride criterion and the y2 limit in another
  form).

``kept_when_not_passed``: the one response a ``not_passed`` run keeps (the shock peak up to where
the vehicle was held); every other response of such a run is left empty. The values are computed
in :func:`study.metrics.indices.compute_responses`.

Add a response: a row here, its value in ``compute_responses``.
"""
from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Literal

RIDE, SHOCK_KIND, COMPANION = "ride", "shock", "companion"


@dataclass(frozen=True)
class Response:
    """One response: column ``name``, printed ``label`` and ``short`` label, ``unit`` as printed,
    the paper's ``threshold`` in that unit, ``kind`` (ride, shock or companion), whether a
    not_passed run keeps it, and ``shown_in`` = (factor, unit) when the report shows it in another
    unit than its name's (None: in its own)."""

    name: str
    label: str
    short: str
    unit: str
    threshold: float
    kind: Literal["ride", "shock", "companion"]
    kept_when_not_passed: bool = False
    shown_in: tuple[float, str] | None = None


#: The responses, in the order of the study tables' columns.
RESPONSES = (
    Response("y1_driver_av_mps2", "y1 driver total weighted RMS", "y1", "m/s²", 1.0, RIDE),
    Response("y2_driver_awz_mps2", "y2 driver vertical weighted RMS", "y2", "m/s²", 0.69, RIDE),
    Response("y3_travel_rms_m", "y3 wheel-1 dynamic travel RMS", "y3", "m", 0.12, RIDE, shown_in=(1000.0, "mm")),
    Response("y4_gunner_av_mps2", "y4 gunner total weighted RMS", "y4", "m/s²", 0.75, RIDE),
    # the paper writes 25 m/s^2 (2.5 g would be 24.52 m/s^2), on the 30 Hz low-passed driver-seat peak
    Response("y5_shock_peak_mps2", "y5 driver shock peak (30 Hz)", "y5", "m/s²", 25.0, SHOCK_KIND,
             kept_when_not_passed=True),
    Response("driver_absorbed_power_w", "Driver absorbed power", "P", "W", 6.0, COMPANION),
)
BY_NAME = MappingProxyType({r.name: r for r in RESPONSES})
RESPONSE_NAMES = tuple(BY_NAME)
#: The ride indices y1..y4, in table order: a road study's responses by default.
RIDE_RESPONSES = tuple(r.name for r in RESPONSES if r.kind == RIDE)
#: The companions (the driver's absorbed power): on a road, a threshold speed each beside the ride indices'.
COMPANION_RESPONSES = tuple(r.name for r in RESPONSES if r.kind == COMPANION)
#: The obstacle shock index y5.
SHOCK = next(r.name for r in RESPONSES if r.kind == SHOCK_KIND)
#: The response the ISO 2631-1 comfort class (the paper's Table 1) is read from: the driver's total value.
COMFORT_RESPONSE = "y1_driver_av_mps2"
#: The driver's absorbed power, drawn against its limit in the run figures.
ABSORBED_POWER = "driver_absorbed_power_w"
#: Responses a not_passed run keeps.
KEPT_WHEN_NOT_PASSED = frozenset(r.name for r in RESPONSES if r.kept_when_not_passed)
#: The paper's limit of every response, in the unit of its name.
PAPER_THRESHOLDS = MappingProxyType({r.name: r.threshold for r in RESPONSES})
#: Every response is a magnitude (an RMS, a peak, a mean power): none can be below this, and a
#: surrogate's prediction below it is outside physics (the report flags it).
PHYSICAL_MINIMUM = 0.0
#: The paper's ride limits (section 1): driver total weighted RMS 1 m/s^2, driver vertical weighted
#: RMS 0.69 m/s^2 (6 W absorbed power), RMS dynamic travel of road wheel 1 0.12 m, gunner total
#: weighted RMS 0.75 m/s^2.
RIDE_THRESHOLDS = MappingProxyType({name: PAPER_THRESHOLDS[name] for name in RIDE_RESPONSES})
