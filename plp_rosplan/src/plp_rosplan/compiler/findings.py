"""What the compiler tells its user: every PLP element it could not represent, or represented by a
documented approximation, located by PLP file and line; and errors that stop the compilation.

Findings are :class:`~plp_rosplan.plp.diagnostics.Diagnostic` values, printed as
``file:line: warning|error: message`` like ``plp validate`` prints loader problems.
"""

from __future__ import annotations

from plp_rosplan.plp.diagnostics import Diagnostic, Severity, in_order
from plp_rosplan.plp.plp_model import PLP


def plp_file(plp: PLP) -> str:
    return str(plp.source) if plp.source is not None else f"<{plp.name}>"


class Report:
    """The findings of one compilation, in the order they were made; printed sorted."""

    def __init__(self) -> None:
        self._findings: dict[Diagnostic, None] = {}

    def warning(self, plp: PLP, line: int, message: str) -> None:
        """Something the planner will not see (or sees approximated); the dispatcher still does."""
        self._add(Diagnostic(plp_file(plp), line or plp.line, Severity.WARNING, message))

    def error(self, plp: PLP, line: int, message: str) -> None:
        """Something that makes the output wrong: nothing is written."""
        self._add(Diagnostic(plp_file(plp), line or plp.line, Severity.ERROR, message))

    def warning_in(self, file: str, line: int, message: str) -> None:
        """A warning about a library file that is not a PLP."""
        self._add(Diagnostic(file, line, Severity.WARNING, message))

    def error_in(self, file: str, line: int, message: str) -> None:
        self._add(Diagnostic(file, line, Severity.ERROR, message))

    def _add(self, diagnostic: Diagnostic) -> None:
        self._findings.setdefault(diagnostic, None)

    @property
    def diagnostics(self) -> tuple[Diagnostic, ...]:
        return tuple(in_order(self._findings))

    @property
    def has_errors(self) -> bool:
        return any(d.is_error for d in self._findings)
