"""Ride and shock indices of a run's signals: ISO 2631-1, absorbed power, travel, the 30 Hz shock peak, y1..y5.
Imported by `study.execution`, `study.surrogates` (the shock limit), `study.report` and `study.commands`.

ISO 2631-1 weightings, absorbed power, suspension travel, the 30 Hz shock peak, and the paper's
responses y1..y5 (:func:`compute_responses`). numpy and scipy only; nothing here knows the simulator.
"""
from study.metrics.indices import (COMFORT_FACTORS, HEALTH_FACTORS, THRESHOLDS, ResponseSettings,
                                   compute_responses, exceedances)
from study.metrics.shock import SHOCK_LIMIT_2G_MPS2, SHOCK_LIMIT_MPS2

__all__ = ["COMFORT_FACTORS", "HEALTH_FACTORS", "THRESHOLDS", "ResponseSettings",
           "compute_responses", "exceedances", "SHOCK_LIMIT_2G_MPS2", "SHOCK_LIMIT_MPS2"]
