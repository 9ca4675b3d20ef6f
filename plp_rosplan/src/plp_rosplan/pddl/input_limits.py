"""Bounds on PDDL input, so that a hostile or broken file is refused quickly with a clear message
instead of exhausting the stack, the memory or the planning time.

Measured on 2 shared cores, the reader costs about 0.3 s and 25 MB of memory per MB of problem text
(facts) and about 1 s and 40 MB per MB of domain text (actions), so the largest accepted problem
reads in about 2.5 s and 200 MB, the largest accepted domain in about 2 s and 80 MB: far inside
the default planning timeout.  Real files are much smaller (a 10,000-fact problem is under 0.5 MB, a
domain of a hundred actions under 100 kB).  The nesting bound keeps the recursive reader, and every
later consumer of the model that recurses over it (the writer, the canonical form, the engines'
own parsers), far from Python's recursion limit of 1,000 frames; hand-written and generated PDDL
nests a few tens of levels at most.
"""

from __future__ import annotations

MAX_PROBLEM_FILE_BYTES = 8_000_000
MAX_DOMAIN_FILE_BYTES = 2_000_000
# Parentheses (or operands of one n-ary arithmetic operator, which are read as nested binary ones)
# a condition, effect or numeric expression may nest.
MAX_NESTING_DEPTH = 100

_LIMITS = {
    "problem": ("MAX_PROBLEM_FILE_BYTES", MAX_PROBLEM_FILE_BYTES),
    "domain": ("MAX_DOMAIN_FILE_BYTES", MAX_DOMAIN_FILE_BYTES),
}


def size_error(kind: str, size: int) -> str | None:
    """Why a ``kind`` ("domain", "problem") text of ``size`` bytes is refused, or None."""
    name, limit = _LIMITS[kind]
    if size <= limit:
        return None
    return (
        f"{kind} file is {size / 1e6:.1f} MB; the limit is {limit / 1e6:g} MB "
        f"(plp_rosplan.pddl.input_limits.{name})"
    )


class ReadingTimedOut(Exception):
    """Reading a PDDL text took longer than the caller's deadline (the planning time limit)."""

    def __init__(self, source: str):
        super().__init__(f"{source or '<string>'}: reading the file used up the time limit")
        self.source = source
