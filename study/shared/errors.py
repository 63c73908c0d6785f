"""Errors the workbench reports to the user, with the exit codes of the command line.

Exit codes everywhere: 0 success, 1 runtime failure, 2 bad input.
"""
from __future__ import annotations

import unicodedata
from dataclasses import dataclass

EXIT_OK = 0
EXIT_RUNTIME = 1
EXIT_BAD_INPUT = 2


@dataclass
class Problem:
    """One problem in an input file, printed as ``path:line:col: field.path: message``.

    ``line`` and ``col`` are 1-based; 0 means unknown (the whole file).
    """

    path: str
    line: int
    col: int
    field: str
    message: str

    def __str__(self) -> str:
        where = f"{self.path}:{self.line}:{self.col}" if self.line else f"{self.path}"
        return _printable(f"{where}: {self.field or '<file>'}: {self.message}")


def _printable(text: str) -> str:
    """``text`` with control characters (ESC, NUL, newlines ...) written as ``\\xNN`` escapes: a
    problem is one line, and a file's bytes never reach the terminal as escape sequences."""
    return "".join(f"\\x{ord(c):02x}" if unicodedata.category(c) == "Cc" else c for c in text)


class InputError(Exception):
    """Bad input: one or more problems, each naming file, line and field. Exit code 2."""

    exit_code = EXIT_BAD_INPUT

    def __init__(self, problems: list[Problem] | Problem | str):
        if isinstance(problems, str):
            problems = [Problem("<input>", 0, 0, "", problems)]
        elif isinstance(problems, Problem):
            problems = [problems]
        self.problems: list[Problem] = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


class NotImplementedYet(Exception):
    """A subcommand whose issue is not done yet. Exit code 1."""

    exit_code = EXIT_RUNTIME
