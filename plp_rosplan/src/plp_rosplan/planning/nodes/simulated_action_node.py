"""A simulated action interface, like ROSPlan's ``simulatedAction``.

It answers dispatches of one PDDL action: feedback 1, at-start effects, wait, at-end effects and
feedback 2 — or, with probability ``1 - action_probability``, roll the start effects back and send 10
with a ``reason`` in ``information``.
Differences from ROSPlan: ``cancel_action`` stops only the action with that ``action_id`` and rolls its
start effects back too (a replan after a cancel must find the robot where it was); a dispatch
missing operator parameters is answered with feedback 10 instead of silence; ``~seed`` makes the
outcomes repeatable; the operator's formula is published once, latched, instead of at 1 Hz.
"""

from __future__ import annotations

import sys
import threading

import rospy
from diagnostic_msgs.msg import KeyValue
from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback
from rosplan_knowledge_msgs.msg import DomainFormula

from plp_rosplan.kb.convert import formula_to_msg
from plp_rosplan.kb.kb_client import KnowledgeBaseClient
from plp_rosplan.kb.kb_services import ROSPLAN_CPP_KNOWLEDGE_BASE_DEFAULT, KnowledgeBaseError
from plp_rosplan.planning.nodes.message_conversion import action_of
from plp_rosplan.planning.simulated_action import SimulatedBehaviour
from plp_rosplan.plans.action_effects import FactUpdate, undo
from plp_rosplan.plans.plan_model import (
    CANCEL_ACTION,
    FAILURE_MODE,
    FAILURE_REASON,
    FeedbackStatus,
    PlanAction,
)
from plp_rosplan.ros_node_support import param, private_name

_ATOM_LISTS = (
    "at_start_add_effects",
    "at_start_del_effects",
    "at_end_add_effects",
    "at_end_del_effects",
    "at_start_simple_condition",
    "over_all_simple_condition",
    "at_end_simple_condition",
    "at_start_neg_condition",
    "over_all_neg_condition",
    "at_end_neg_condition",
)


class SimulatedActionNode:
    def __init__(self, action_name: str):
        self.action_name = action_name
        self.kb = KnowledgeBaseClient(param("knowledge_base", ROSPLAN_CPP_KNOWLEDGE_BASE_DEFAULT))
        details = self.kb.operator(action_name)
        labels: dict[str, list[str]] = {}
        sensed: set[str] = set()
        for name in {ref.name for field in _ATOM_LISTS for ref in getattr(details, field)}:
            predicate = self.kb.predicate(name)
            labels[name] = [key for key, _ in predicate.formula.typed_parameters]
            if predicate.is_sensed:
                sensed.add(name)
        seed = param("seed", None)
        self.behaviour = SimulatedBehaviour(
            details,
            labels.__getitem__,
            float(param("action_duration", -1.0)),
            float(param("action_duration_stddev", 0.0)),
            float(param("action_probability", 1.0)),
            None if seed is None else int(seed),
            sensed,
        )
        self._draw_lock = threading.Lock()  # one random stream, drawn in dispatch order
        self._cancelled: dict[int, threading.Event] = {}
        parameters = rospy.Publisher(
            self.kb.path("pddl_action_parameters"), DomainFormula, queue_size=10, latch=True
        )
        parameters.publish(formula_to_msg(details.formula))
        self.feedback_publisher = rospy.Publisher(
            private_name(param("action_feedback_topic", "default_feedback_topic")),
            ActionFeedback,
            queue_size=100,
            latch=True,
        )
        rospy.Subscriber(
            private_name(param("action_dispatch_topic", "default_dispatch_topic")),
            ActionDispatch,
            self._dispatch_callback,
            queue_size=1000,
        )

    def _dispatch_callback(self, message: ActionDispatch) -> None:
        if message.name == CANCEL_ACTION:
            event = self._cancelled.get(message.action_id)
            if event is not None:
                event.set()
            return
        if message.name != self.action_name:
            return
        event = threading.Event()
        self._cancelled[message.action_id] = event
        with self._draw_lock:
            duration = self.behaviour.duration(message.duration)
            success = self.behaviour.succeeds()
        threading.Thread(target=self._execute, args=(message, event, duration, success), daemon=True).start()

    def _execute(
        self, message: ActionDispatch, cancelled: threading.Event, duration: float, success: bool
    ) -> None:
        action = action_of(message)
        try:
            bindings = self.behaviour.bindings(action)
            start_effects = self.behaviour.start_effects(bindings)
            end_effects = self.behaviour.end_effects(bindings)
        except ValueError as error:  # MalformedDispatch, or effects the KB's predicates cannot hold
            rospy.logerr(f"{error}; answering ACTION_FAILED")
            self._feedback(
                message, FeedbackStatus.FAILED, {FAILURE_REASON: str(error), FAILURE_MODE: "parameters"}
            )
            return
        self._feedback(message, FeedbackStatus.ENABLED)
        self._apply(start_effects, action)
        if duration > 0:
            cancelled.wait(duration)
        self._cancelled.pop(message.action_id, None)
        if cancelled.is_set():
            # undone like a failure, so that a replan after the cancel starts from where the world was
            rospy.loginfo(f"action {action.action_id} {action} cancelled: start effects undone, no feedback")
            self._apply(undo(start_effects), action)
            return
        if success:
            self._apply(end_effects, action)
            self._feedback(message, FeedbackStatus.SUCCEEDED)
        else:
            reason = f"simulated failure (success probability {self.behaviour.probability:g})"
            rospy.loginfo(f"action {action.action_id} {action}: {reason}")
            self._apply(undo(start_effects), action)
            self._feedback(message, FeedbackStatus.FAILED, {FAILURE_REASON: reason})

    def _apply(self, updates: list[FactUpdate], action: PlanAction) -> None:
        if not updates:
            return
        try:
            self.kb.update_array(updates)
        except KnowledgeBaseError as error:
            rospy.logerr(f"action {action.action_id} {action}: effects not applied: {error}")

    def _feedback(
        self, message: ActionDispatch, status: int, information: dict[str, str] | None = None
    ) -> None:
        self.feedback_publisher.publish(
            ActionFeedback(
                action_id=message.action_id,
                plan_id=message.plan_id,
                status=status,
                information=[KeyValue(key, value) for key, value in (information or {}).items()],
            )
        )


def main() -> None:
    rospy.init_node("rosplan_simulated_action", anonymous=True)
    action_name = str(param("pddl_action_name", ""))
    if not action_name:
        rospy.logfatal("~pddl_action_name is required: the PDDL action this node simulates")
        sys.exit(1)
    try:
        SimulatedActionNode(action_name)
    except KnowledgeBaseError as error:
        rospy.logfatal(f"simulated action '{action_name}': {error}")
        sys.exit(1)
    rospy.loginfo(f"simulating action '{action_name}'")
    rospy.spin()
