"""Common base for every scenario-file model: unknown keys are errors, values are validated."""
from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class StrictModel(BaseModel):
    """Base of all file models: ``extra="forbid"`` so a misspelt key is an error, not ignored."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True, frozen=False)
