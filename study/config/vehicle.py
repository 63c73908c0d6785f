"""Vehicle file model (``scenarios/vehicles/*.yaml``). Placeholder: the [vehicle] work fills it."""
from __future__ import annotations

from pydantic import Field

from study.config.base import StrictModel


class VehicleSpec(StrictModel):
    """A tracked vehicle: every parameter of the multibody model, units in the key names."""

    name: str = Field(..., description="Vehicle name.")
