"""Errors the workbench reports to the user, with the exit codes of the command line.

Exit codes everywhere: 0 success, 1 runtime failure, 2 bad input.
"""
from __future__ import annotations

import errno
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


#: OS errors that come from the path a user gave (a name too long, a folder that cannot be written,
#: a file where a folder should be): bad input, exit code 2. Every other OS error (a full disk, an
#: I/O error, too many open files) is a runtime failure, exit code 1.
INPUT_ERRNOS = frozenset({errno.ENAMETOOLONG, errno.EACCES, errno.EPERM, errno.EROFS, errno.ENOTDIR,
                          errno.EISDIR, errno.ENOENT, errno.ELOOP, errno.EEXIST})


def os_error_exit_code(exc: OSError) -> int:
    """The exit code of an OS error that reached the command line (see :data:`INPUT_ERRNOS`)."""
    return EXIT_BAD_INPUT if exc.errno in INPUT_ERRNOS else EXIT_RUNTIME


def os_error_line(exc: OSError) -> str:
    """One printable line naming the path(s) of an OS error and the system's reason."""
    paths = [str(p) for p in (exc.filename, exc.filename2) if p is not None]
    reason = exc.strerror or str(exc) or type(exc).__name__
    return _printable(f"{' -> '.join(paths)}: {reason}" if paths else reason)
