"""``run-study schema``: print (or write) the JSON Schema of each file kind."""
from __future__ import annotations

import argparse
from pathlib import Path

from study.config.schema import SCHEMA_FILES, schema_text


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--kind", choices=sorted(SCHEMA_FILES), help="only this file kind (default: all)")
    parser.add_argument("--out", metavar="DIR", help="write <kind>.schema.json files into DIR instead of printing")


def run(args: argparse.Namespace) -> int:
    kinds = [args.kind] if args.kind else sorted(SCHEMA_FILES)
    for kind in kinds:
        text = schema_text(kind)
        if args.out:
            out = Path(args.out)
            out.mkdir(parents=True, exist_ok=True)
            (out / SCHEMA_FILES[kind]).write_text(text)
            print(f"wrote {out / SCHEMA_FILES[kind]}")
        else:
            print(f"# {SCHEMA_FILES[kind]}")
            print(text, end="")
    return 0
