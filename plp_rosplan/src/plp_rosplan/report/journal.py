"""The execution journal: every dispatch, feedback, knowledge-base change and replan, in order.

Events are plain dicts with a time ``t`` (seconds since the journal started) and a kind ``event``
(``attempt``, ``planning`` (the planner's line: engine, time), ``dispatch``, ``feedback``, ``kb_change``,
``goal``);
they are written as JSON lines the moment they arrive, so a crashed run still leaves its story.
From the events the journal derives one record per executed action, the progress lines and the
summary table the demo prints.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import IO

from plp_rosplan.plans.plan_model import FeedbackStatus

OUTCOME_BY_STATUS = {
    FeedbackStatus.SUCCEEDED: "succeeded",
    FeedbackStatus.FAILED: "failed",
    FeedbackStatus.PRECONDITION_FALSE: "precondition false",
}


@dataclass
class ActionRun:
    """One dispatched action, from dispatch to its final feedback (``end`` None while running)."""

    plan_id: int
    action_id: int
    name: str
    arguments: tuple[str, ...]
    start: float
    end: float | None = None
    outcome: str = "running"
    reason: str = ""

    @property
    def label(self) -> str:
        return "(" + " ".join((self.name, *self.arguments)) + ")"

    @property
    def duration(self) -> float:
        return (self.end if self.end is not None else self.start) - self.start


class Journal:
    """Collects events; ``sink`` (a text stream) receives each one as a JSON line at once."""

    def __init__(self, sink: IO[str] | None = None) -> None:
        self.events: list[dict] = []
        self.runs: list[ActionRun] = []
        self._sink = sink
        self._running: dict[tuple[int, int], ActionRun] = {}

    # ------------------------------------------------------------ recording

    def record(self, t: float, event: str, **fields) -> ActionRun | None:
        """Adds one event; returns the action run it finished, if any (for progress lines)."""
        entry = {"t": round(t, 3), "event": event, **fields}
        self.events.append(entry)
        if self._sink is not None:
            self._sink.write(json.dumps(entry, sort_keys=True) + "\n")
            self._sink.flush()
        if event == "dispatch":
            return self._on_dispatch(t, entry)
        if event == "feedback":
            return self._on_feedback(t, entry)
        return None

    def _on_dispatch(self, t: float, entry: dict) -> ActionRun | None:
        key = (entry.get("plan_id", 0), entry["action_id"])
        if entry["name"] == "cancel_action":
            run = self._running.pop(key, None)
            if run is not None:
                run.end, run.outcome = t, "cancelled"
            return run
        run = ActionRun(key[0], key[1], entry["name"], tuple(entry.get("arguments", ())), t)
        self._running[key] = run
        self.runs.append(run)
        return None

    def _on_feedback(self, t: float, entry: dict) -> ActionRun | None:
        outcome = OUTCOME_BY_STATUS.get(entry["status"])
        if outcome is None:
            return None
        run = self._running.pop((entry.get("plan_id", 0), entry["action_id"]), None)
        if run is None:
            return None
        run.end, run.outcome = t, outcome
        run.reason = entry.get("reason", "")
        return run

    # ------------------------------------------------------------ reading back

    @classmethod
    def load(cls, path: Path) -> Journal:
        journal = cls()
        with open(path, encoding="utf-8") as stream:
            for number, line in enumerate(stream, 1):
                if not line.strip():
                    continue
                try:
                    entry = json.loads(line)
                except json.JSONDecodeError as error:
                    raise ValueError(f"{path}:{number}: not a JSON line: {error.msg}") from None
                fields = {k: v for k, v in entry.items() if k not in ("t", "event")}
                journal.record(entry["t"], entry["event"], **fields)
        return journal

    def of_kind(self, event: str) -> list[dict]:
        return [e for e in self.events if e["event"] == event]

    def replans(self) -> list[dict]:
        """Planning attempts after the first: each one is a replan, with the reason it was needed."""
        return [e for e in self.of_kind("attempt") if e.get("attempt", 1) > 1]

    # ------------------------------------------------------------ presenting

    @staticmethod
    def progress_line(run: ActionRun) -> str:
        reason = f"  ({run.reason})" if run.reason else ""
        return f"[{run.end:7.2f} s] {run.label:<48} {run.outcome}{reason}"

    def summary(self, goal_achieved: bool, total_time: float) -> str:
        """The table printed at the end of a run."""
        lines = [f"{'#':>3}  {'start':>7}  {'end':>7}  {'action':<48} outcome"]
        for number, run in enumerate(self.runs, 1):
            end = f"{run.end:7.2f}" if run.end is not None else "      -"
            lines.append(f"{number:>3}  {run.start:7.2f}  {end}  {run.label:<48} {run.outcome}")
        counts = _count(run.outcome for run in self.runs)
        replans = len(self.replans())
        lines.append("")
        lines.append(
            f"actions: {len(self.runs)} ({', '.join(f'{n} {o}' for o, n in counts)})"
            if self.runs
            else "actions: 0"
        )
        lines.append(f"replans: {replans}")
        lines.append(f"total time: {total_time:.2f} s")
        lines.append(f"goal achieved: {'yes' if goal_achieved else 'no'}")
        return "\n".join(lines)


def _count(outcomes: Iterable[str]) -> list[tuple[str, int]]:
    counts: dict[str, int] = {}
    for outcome in outcomes:
        counts[outcome] = counts.get(outcome, 0) + 1
    return sorted(counts.items())
