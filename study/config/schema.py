"""JSON Schemas of the three file kinds, for editor autocompletion (yaml-language-server)."""
from __future__ import annotations

import json

from study.config.loader import FILE_KINDS

SCHEMA_FILES = {kind: f"{kind}.schema.json" for kind in FILE_KINDS}


def schema_of(kind: str) -> dict:
    """The JSON Schema of one file kind (``run``, ``study`` or ``vehicle``)."""
    schema = FILE_KINDS[kind].model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = f"tracked-ride-workbench {kind} file"
    return schema


def schema_text(kind: str) -> str:
    """The schema as the text committed under ``schemas/`` (sorted keys, 2-space indent, newline)."""
    return json.dumps(schema_of(kind), indent=2, sort_keys=True) + "\n"
