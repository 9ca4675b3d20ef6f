"""How a run ends, as a person and a script read it: the exit status, the reason, and the line that
says where the knowledge base's state comes from."""

from __future__ import annotations

import json
from dataclasses import dataclass
from enum import IntEnum
from pathlib import Path

from plp_rosplan.kb.store import SavedState


class ExitStatus(IntEnum):
    """``plp run``'s exit statuses; an interrupted run exits with 128 + the signal's number, as a
    shell reports a process a signal ended."""

    GOAL_ACHIEVED = 0
    GOAL_NOT_ACHIEVED = 1  # the supervisor gave up (no plan, too many failed attempts)
    BAD_INPUT = 2  # the command line, the library or the problem was refused (argparse's status too)
    SYSTEM_NOT_UP = 3  # no master reachable, the launch ended, a node did not come up
    TIMEOUT = 4  # no result within --timeout


def interrupted_status(signal_number: int) -> int:
    return 128 + signal_number


@dataclass(frozen=True)
class RunOutcome:
    status: int
    reason: str

    @property
    def achieved(self) -> bool:
        return self.status == ExitStatus.GOAL_ACHIEVED

    def verdict(self) -> str:
        """The run's last line: what happened, and why when the goal was not achieved."""
        if self.achieved:
            return "goal achieved"
        kinds: dict[int, str] = {
            ExitStatus.BAD_INPUT: "bad input",
            ExitStatus.SYSTEM_NOT_UP: "system not up",
            ExitStatus.TIMEOUT: "timeout",
        }
        kind = kinds.get(self.status, "")
        return f"goal NOT achieved{f' ({kind})' if kind else ''}: {self.reason}"

    def as_json(self) -> str:
        return json.dumps({"goal_achieved": self.achieved, "status": self.status, "reason": self.reason})


def supervisor_outcome(result: dict | None, timeout: float | None) -> RunOutcome:
    """The outcome from the supervisor's published result; None means there was none in time."""
    if result is None:
        limit = f"{timeout:g} s" if timeout is not None else "the run"
        return RunOutcome(ExitStatus.TIMEOUT, f"the supervisor published no result within {limit}")
    if result.get("goal_achieved"):
        return RunOutcome(ExitStatus.GOAL_ACHIEVED, str(result.get("description", "")))
    return RunOutcome(ExitStatus.GOAL_NOT_ACHIEVED, str(result.get("description") or "no reason given"))


def _counted(count: int, noun: str) -> str:
    return f"{count} {noun}{'' if count == 1 else 's'}"


def state_line(
    knowledge: Path, problem: Path, saved: SavedState | None, fresh: bool, removed: bool, domain_digest: str
) -> str:
    """One line on where the knowledge base starts from: a KB with a saved state resumes it and
    does not load the problem, which a person would not guess from a rerun of the same command."""
    if fresh:
        if removed:
            return f"knowledge base: --fresh: removed the saved state {knowledge}; starting from {problem}"
        return f"knowledge base: --fresh: no saved state in {knowledge}; starting from {problem}"
    if saved is None:
        return (
            f"knowledge base: starting from {problem}; its state is saved in {knowledge} "
            "(a rerun resumes it, --fresh starts over)"
        )
    counts = ", ".join(
        _counted(saved.count(collection), noun)
        for collection, noun in (("fact", "fact"), ("function", "function value"), ("goal", "goal"))
    )
    other_domain = (
        "; it was saved with another domain"
        if saved.domain_sha256 and domain_digest and saved.domain_sha256 != domain_digest
        else ""
    )
    return (
        f"knowledge base: resuming the state saved in {knowledge}: {counts}{other_domain} "
        f"({problem} is not loaded; --fresh starts from it)"
    )
