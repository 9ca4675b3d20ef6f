"""The plan as the parsers produce it and the dispatchers consume it (ROSPlan's ActionDispatch, in core form).

Kept free of ROS so that plan parsing, the Esterel graph and the dispatch schedulers can be tested
without a master; ``planning/nodes/message_conversion.py`` converts these to and from the wire types.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

CANCEL_ACTION = "cancel_action"  # the ActionDispatch name every ROSPlan action interface treats as "stop"


@dataclass(frozen=True)
class PlanAction:
    """One grounded action of a plan: ``parameters`` pairs operator parameter keys with objects."""

    action_id: int
    name: str
    parameters: tuple[tuple[str, str], ...] = ()
    duration: float = 0.0
    dispatch_time: float = 0.0
    plan_id: int = 0

    @property
    def bindings(self) -> dict[str, str]:
        return dict(self.parameters)

    @property
    def argument_values(self) -> tuple[str, ...]:
        return tuple(value for _, value in self.parameters)

    def as_cancel(self) -> PlanAction:
        """The copy sent to stop this action while it runs."""
        return replace(self, name=CANCEL_ACTION)

    def __str__(self) -> str:
        return "(" + " ".join((self.name, *self.argument_values)) + ")"


class FeedbackStatus:
    """``rosplan_dispatch_msgs/ActionFeedback`` status codes (HEAD, integer form)."""

    PRECONDITION_FALSE = 0
    ENABLED = 1  # also ACTION_DISPATCHED_TO_GOAL_STATE
    SUCCEEDED = 2  # ACTION_SUCCEEDED_TO_GOAL_STATE
    DISPATCHED_TO_START_STATE = 3
    SUCCEEDED_TO_START_STATE = 4
    FAILED = 10


# Keys of ``ActionFeedback.information`` with which an action interface says why an action failed.
FAILURE_REASON = "reason"  # the reason, in words
FAILURE_MODE = "failure_mode"  # a PLP failure mode's name, or one of FAILURE_KINDS
# On a success the module did not confirm (a PLP dispatcher's done_when_sent): why it was assumed.
UNCONFIRMED = "unconfirmed"
# The plan dispatcher's own failure of an action whose interface sent no final feedback in time.
NO_FEEDBACK = "no_feedback"
# Failures that are not a PLP failure mode, as the PLP dispatchers name them (plp_rosplan.plp_dispatcher),
# and the plan dispatcher's NO_FEEDBACK.
FAILURE_KINDS = frozenset(
    {
        NO_FEEDBACK,
        "timeout",
        "progress_measure",
        "maintained_condition",
        "failure_termination_condition",
        "module",
        "busy",
        "parameters",
        "knowledge_base",
        "domain",
        "no_subscriber",
    }
)


def describe_failure(information: Sequence[tuple[str, str]]) -> str:
    """What ``ActionFeedback.information`` says about a failure, in words ("" when it says nothing).

    ``failure mode 'cup_slipped': gripper reports empty``; the mode is not repeated when the reason
    already names it (the PLP dispatchers' reasons often do), and other keys follow in parentheses.
    """
    values = dict(information)
    reason = values.pop(FAILURE_REASON, "").strip()
    mode = values.pop(FAILURE_MODE, "").strip()
    label = ""
    if mode:
        label = mode.replace("_", " ") if mode in FAILURE_KINDS else f"failure mode '{mode}'"
    if label and label.lower() in reason.lower():
        label = ""
    text = ": ".join(part for part in (label, reason) if part)
    others = "; ".join(f"{key}: {value}" for key, value in values.items())
    if others:
        text = f"{text} ({others})" if text else others
    return text
