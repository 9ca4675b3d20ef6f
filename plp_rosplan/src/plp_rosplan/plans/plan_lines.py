"""Plan text: ROSPlan's POPF-style plan lines, and the planner outputs they are cut from.

Plan line format (what every ROSPlan planner interface publishes on ``planner_output``)::

    0.000: (movetob ball)  [0.001]

The reading rules are ROSPlan's POPF plan reading, quirks included, so that a plan read here gives the
same actions, ids and times as the C++ parsers: reading stops at the first line shorter than two
characters, lines lacking any of ``[ ] ( ) :`` are skipped, numbers are read like C ``atof``.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from plp_rosplan.plans.plan_model import PlanAction

_LINE_MARKERS = ("[", "]", "(", ")", ":")
_ATOF_PREFIX = re.compile(r"\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)")


class PlanTextError(ValueError):
    """A plan line that cannot be turned into an action; ``line`` is 1-based in the plan text."""

    def __init__(self, line: int, message: str):
        super().__init__(f"plan line {line}: {message}")
        self.line = line


@dataclass(frozen=True)
class PlanLine:
    line: int  # 1-based position in the text, for messages
    dispatch_time: float
    name: str
    arguments: tuple[str, ...]
    duration: float


def atof(text: str) -> float:
    """C ``atof``: the longest leading number, 0.0 when there is none."""
    match = _ATOF_PREFIX.match(text)
    return float(match.group(1)) if match else 0.0


def read_plan_lines(text: str) -> list[PlanLine]:
    """The plan lines of ``text`` in order, by ROSPlan's grammar."""
    result: list[PlanLine] = []
    for number, line in enumerate(text.split("\n"), start=1):
        if len(line) < 2:
            break
        if not all(marker in line for marker in _LINE_MARKERS):
            continue
        opening = line.find("(")
        closing = line.find(")", opening)
        if closing < 0:
            continue  # the only ")" precedes the "(": not an action
        body = line[opening + 1 : closing]
        name, separator, rest = body.partition(" ")
        arguments = tuple(rest.split(" ")) if separator else ()
        bracket = line.find("[", closing)
        duration_text = line[bracket + 1 : line.find("]", bracket)] if bracket >= 0 else ""
        result.append(PlanLine(number, atof(line[: line.find(":")]), name, arguments, atof(duration_text)))
    return result


def bind_plan(
    lines: Sequence[PlanLine], operator_parameters: Callable[[str], Sequence[str] | None]
) -> list[PlanAction]:
    """Actions with ids 0, 1, ... whose arguments are paired with the operator's parameter keys.

    ``operator_parameters(name)`` gives the operator's parameter keys (no ``?``), or None when the
    domain has no such operator.  Extra arguments are ignored, as ROSPlan does; missing ones are an
    error (ROSPlan reads past the end of its token list there).
    """
    actions = []
    for action_id, line in enumerate(lines):
        keys = operator_parameters(line.name)
        if keys is None:
            raise PlanTextError(
                line.line,
                f"'{line.name}' is not an operator of the domain; "
                "plan and domain must come from the same PDDL files",
            )
        if len(line.arguments) < len(keys):
            raise PlanTextError(
                line.line,
                f"'{line.name}' takes {len(keys)} arguments "
                f"({', '.join(keys)}), the plan gives {len(line.arguments)}",
            )
        actions.append(
            PlanAction(
                action_id=action_id,
                name=line.name,
                parameters=tuple(zip(keys, line.arguments)),
                duration=line.duration,
                dispatch_time=line.dispatch_time,
            )
        )
    return actions


def format_plan_line(start: float, name: str, arguments: Sequence[str], duration: float) -> str:
    return "{:.3f}: ({})  [{:.3f}]\n".format(start, " ".join((name, *arguments)), duration)


# ---------------------------------------------------------------- planner outputs


@dataclass(frozen=True)
class PlannerOutput:
    solved: bool
    plan: str  # POPF-style lines, each ending in "\n"; "" for the empty plan


_POPF_SOLVED = ("; Plan found", ";;;; Solution Found")
_FF_SOLVED = "ff: found legal plan"
_FF_EMPTY_PLAN = "ff: goal can be simplified to true"
_FF_PLAN_END = ("plan cost", "total cost", "time spen")
_FF_STEP = re.compile(r"\s*(?:step\s+)?(\d+)\s*:\s*(.*\S)")


def read_planner_output(text: str) -> PlannerOutput:
    """The plan in a POPF or FF (Metric-FF) console output, converted to POPF-style lines."""
    lowered = text.lower()
    if _FF_SOLVED in lowered or _FF_EMPTY_PLAN in lowered:
        return _read_ff(lowered)
    return _read_popf(text)


def _read_popf(text: str) -> PlannerOutput:
    """POPF interface rules: a solved marker anywhere; the last ``; Time`` block is the plan."""
    solved = False
    block: list[str] = []
    collecting = False
    for line in text.split("\n"):
        if collecting:
            if len(line) < 2:
                collecting = False
            else:
                block.append(line + "\n")
                continue
        if any(marker in line for marker in _POPF_SOLVED):
            solved = True
        if "; Time" in line:
            block, collecting = [], True
    return PlannerOutput(solved, "".join(block))


def _read_ff(lowered: str) -> PlannerOutput:
    steps: list[str] = []
    collecting = False
    for line in lowered.split("\n"):
        if not collecting:
            collecting = "step" in line.split(":")[0]
            if not collecting:
                continue
        if not line.strip() or any(marker in line for marker in _FF_PLAN_END):
            break
        match = _FF_STEP.match(line)
        if match:
            steps.append(f"{match.group(1)}: ({match.group(2)})  [0.001]\n")
    return PlannerOutput(True, "".join(steps))
