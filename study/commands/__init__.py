"""The ``run-study`` subcommands, one module each with ``add_arguments(parser)`` and ``run(args) -> int``.
Imported by `study.cli` only (by name, :func:`importlib.import_module`).
"""
