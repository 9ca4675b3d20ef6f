"""Tokens of a PDDL text and a cursor over them, with the line of every token for error messages.

Tokens are produced one line at a time by a single regular expression over the lower-cased text
(VAL, and therefore ROSPlan, lower-cases every identifier), which is what keeps reading a
10,000-fact problem far below a second.
"""

from __future__ import annotations

import re
import time
from itertools import repeat

from plp_rosplan.pddl.input_limits import ReadingTimedOut
from plp_rosplan.pddl.model import PDDLError

_TOKEN = re.compile(r"[()]|[^\s()]+")
# Lines (and :init elements) read between two looks at the clock: often enough to stop within
# milliseconds of a deadline, rarely enough to cost nothing measurable.
CLOCK_STRIDE = 4096


def tokenize(text: str, deadline: float | None = None, source: str = "") -> tuple[list[str], list[int]]:
    """Tokens of a lower-cased PDDL text and, in parallel, the 1-based line of each.

    ``deadline`` (``time.monotonic()``): raise ``ReadingTimedOut`` once it has passed.
    """
    tokens: list[str] = []
    lines: list[int] = []
    findall = _TOKEN.findall
    for number, line in enumerate(text.lower().split("\n"), 1):
        if deadline is not None and number % CLOCK_STRIDE == 0 and time.monotonic() > deadline:
            raise ReadingTimedOut(source)
        cut = line.find(";")
        if cut >= 0:
            line = line[:cut]
        found = findall(line)
        if found:
            tokens.extend(found)
            lines.extend(repeat(number, len(found)))
    return tokens, lines


class TokenStream:
    """A position in the token array; reading past the end yields "" (a sentinel), never IndexError."""

    def __init__(self, text: str, source: str, deadline: float | None = None):
        self.toks, self.lines = tokenize(text, deadline, source)
        self.deadline = deadline
        self.toks.append("")
        self.pos = 0
        self.source = source

    def line(self, pos: int | None = None) -> int:
        pos = self.pos if pos is None else pos
        if not self.lines:
            return 1
        return self.lines[min(pos, len(self.lines) - 1)]

    def error(self, message: str, pos: int | None = None) -> PDDLError:
        return PDDLError(self.source, self.line(pos), message)

    def peek(self, ahead: int = 0) -> str:
        return self.toks[min(self.pos + ahead, len(self.toks) - 1)]

    def next(self) -> str:
        tok = self.toks[self.pos]
        if tok == "":
            raise self.error("unexpected end of file (a ')' is missing)")
        self.pos += 1
        return tok

    def expect(self, token: str, what: str = "") -> None:
        tok = self.peek()
        if tok != token:
            found = f"'{tok}'" if tok else "end of file"
            raise self.error(f"expected '{token}'{' ' + what if what else ''}, found {found}")
        self.pos += 1

    def name(self, what: str) -> str:
        tok = self.peek()
        if tok in ("(", ")", ""):
            found = f"'{tok}'" if tok else "end of file"
            raise self.error(f"expected {what}, found {found}")
        self.pos += 1
        return tok

    def skip_balanced(self) -> None:
        """Skip from a '(' to just past its matching ')'."""
        start = self.pos
        depth = 0
        toks = self.toks
        pos = self.pos
        while True:
            tok = toks[pos]
            if tok == "(":
                depth += 1
            elif tok == ")":
                depth -= 1
                if depth == 0:
                    self.pos = pos + 1
                    return
            elif tok == "":
                raise self.error("this '(' is never closed", start)
            pos += 1

    def close(self, what: str) -> None:
        tok = self.peek()
        if tok != ")":
            found = f"'{tok}'" if tok else "end of file"
            raise self.error(f"expected ')' to close {what}, found {found}")
        self.pos += 1
