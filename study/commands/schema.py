"""``run-study schema``: print (or write) the JSON Schema of each file kind."""
from __future__ import annotations

import argparse
from study.config.schema import SCHEMA_FILES, schema_text
from study.shared.files import check_output_dir, write_text


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--kind", choices=sorted(SCHEMA_FILES), help="only this file kind (default: all)")
    parser.add_argument("--out", metavar="DIR", help="write <kind>.schema.json files into DIR instead of printing")


def run(args: argparse.Namespace) -> int:
    kinds = [args.kind] if args.kind else sorted(SCHEMA_FILES)
    out = check_output_dir(args.out) if args.out else None
    for kind in kinds:
        text = schema_text(kind)
        if out is not None:
            write_text(out / SCHEMA_FILES[kind], text)
            print(f"wrote {out / SCHEMA_FILES[kind]}")
        else:
            print(f"# {SCHEMA_FILES[kind]}")
            print(text, end="")
    return 0
