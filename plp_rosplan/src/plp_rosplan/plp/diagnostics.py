"""Problems found in PLP and glue files, reported as ``file:line: error|warning: message``.

An *error* means the file cannot be used at all; a *warning* means it loads but something that depends
on it (planning, dispatching, monitoring) will be reported unusable.  Loaders gather every problem of a
file before giving up, then raise one :class:`PLPError` that lists them all.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace
from enum import Enum
from operator import attrgetter
from pathlib import Path


class Severity(str, Enum):
    """How bad a problem is."""

    ERROR = "error"
    WARNING = "warning"


@dataclass(frozen=True, order=True)
class Diagnostic:
    """One problem, located by file and 1-based line (0 when the whole file is meant)."""

    file: str
    line: int
    severity: Severity
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line else self.file
        return f"{where}: {self.severity.value}: {self.message}"

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR


_ORDER = attrgetter("file", "line", "severity", "message")


def in_order(diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
    """The diagnostics in their class's order (file, line, severity, message), compared as one
    tuple each: a library's tens of thousands of warnings sort several times faster so than by the
    generated comparison methods."""
    return sorted(diagnostics, key=_ORDER)


class PLPError(Exception):
    """A PLP or glue file (or a library of them) that cannot be used; lists every problem found."""

    def __init__(self, diagnostics: Iterable[Diagnostic]):
        self.diagnostics: tuple[Diagnostic, ...] = tuple(in_order(diagnostics))
        super().__init__("\n".join(str(d) for d in self.diagnostics))


class DiagnosticSink:
    """Collects the problems of one file; every reader and checker reports into one of these."""

    def __init__(self, file: str | Path):
        self.file = str(file)
        self.diagnostics: list[Diagnostic] = []

    def error(self, line: int, message: str) -> None:
        self.diagnostics.append(Diagnostic(self.file, line, Severity.ERROR, message))

    def warning(self, line: int, message: str) -> None:
        self.diagnostics.append(Diagnostic(self.file, line, Severity.WARNING, message))

    @property
    def has_errors(self) -> bool:
        return any(d.is_error for d in self.diagnostics)


def as_errors(diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
    """The same problems with every warning turned into an error (``--strict``)."""
    return [replace(d, severity=Severity.ERROR) for d in diagnostics]


def has_errors(diagnostics: Iterable[Diagnostic]) -> bool:
    return any(d.is_error for d in diagnostics)
