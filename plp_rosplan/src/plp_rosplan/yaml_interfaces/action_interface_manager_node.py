"""ROSPlan's Python action interface (``rosplan_action_interface/ActionInterfaceManager.py``) for plp_rosplan.

Reads ``~actions`` (see :mod:`plp_rosplan.yaml_interfaces.action_config`), ``~action_dispatch_topic`` and
``~action_feedback_topic`` (defaults ``default_dispatch_topic`` / ``default_feedback_topic``, relative
names in the node's namespace as with ROSPlan's) and ``~knowledge_base`` (default
``rosplan_knowledge_base``; ROSPlan's ignores it).  A dispatch of a configured operator gets feedback
1, its at-start effects, then the goal or service call; success (actionlib SUCCEEDED or a service
reply, and every expected result field equal) writes the at-end effects and sends 2, anything else
undoes the at-start effects and sends 10 with a ``reason``.  ``cancel_action`` with an action's id
cancels its goal and undoes its start effects, without feedback.  An entry whose operator the domain
lacks is warned about at start and its dispatches get 10 with the reason (ROSPlan's runs on too).
"""

from __future__ import annotations

import sys
import threading
from typing import Any

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import KeyValue
from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback
from rosplan_knowledge_msgs.srv import GetDomainPredicateDetailsService, KnowledgeUpdateServiceArray

from plp_rosplan.kb.convert import item_to_msg
from plp_rosplan.kb.kb_client import KnowledgeBaseClient
from plp_rosplan.kb.kb_services import KNOWLEDGE_BASE_NODE, KnowledgeBaseError
from plp_rosplan.plans.action_effects import FactUpdate
from plp_rosplan.plans.plan_model import CANCEL_ACTION, FAILURE_REASON, FeedbackStatus
from plp_rosplan.ros_node_support import param
from plp_rosplan.runs.message_types import MessageTypeError, import_class
from plp_rosplan.yaml_interfaces.action_config import (
    ActionConfig,
    ConfigError,
    Target,
    fill_message,
    message_matches,
    read_actions,
    substitute,
)
from plp_rosplan.yaml_interfaces.action_tracking import ActionKey, ActionTracker
from plp_rosplan.yaml_interfaces.configured_operators import ConfiguredOperators

SERVER_WAIT = 10.0  # s, per attempt to reach an action server or service
ATOM_FIELDS = (
    "at_start_add_effects",
    "at_start_del_effects",
    "at_end_add_effects",
    "at_end_del_effects",
)


def _rosparam(name: str) -> Any:
    if not rospy.has_param(name):
        raise KeyError(name)
    return rospy.get_param(name)


def _import(package: str, kind: str, name: str) -> Any:
    try:
        return import_class(f"{package}.{kind}", name)
    except MessageTypeError as error:
        raise ConfigError(f"cannot import {package}/{name}: {error}") from None


class ActionInterfaceManager:
    def __init__(self, configs: list[ActionConfig]):
        self.kb = KnowledgeBaseClient(str(param("knowledge_base", KNOWLEDGE_BASE_NODE)))
        self.configs = {config.name: config for config in configs}
        self.operators = ConfiguredOperators(
            configs, self.kb.operator, f"~actions ({rospy.resolve_name('~actions')})", rospy.logwarn
        )
        labels: dict[str, list[str]] = {}
        sensed: set[str] = set()
        for details in self.operators.details.values():
            for atom in {ref.name for f in ATOM_FIELDS for ref in getattr(details, f)}:
                reply = self.kb.call("domain/predicate_details", GetDomainPredicateDetailsService, atom)
                labels[atom] = [kv.key for kv in reply.predicate.typed_parameters]
                if reply.is_sensed:
                    sensed.add(atom)
        self.tracker = ActionTracker(labels.__getitem__, sensed)
        self._clients: dict[str, actionlib.SimpleActionClient] = {}
        self._goals: dict[ActionKey, actionlib.SimpleActionClient] = {}
        self._lock = threading.Lock()
        self.feedback = rospy.Publisher(
            str(param("action_feedback_topic", "default_feedback_topic")),
            ActionFeedback,
            queue_size=10,
            latch=True,
        )
        rospy.Subscriber(
            str(param("action_dispatch_topic", "default_dispatch_topic")),
            ActionDispatch,
            self._dispatch,
            queue_size=100,
        )

    def _dispatch(self, message: ActionDispatch) -> None:
        if message.name == CANCEL_ACTION:
            for key in self.tracker.running(message.action_id):
                self._cancel(key)
            return
        config = self.configs.get(message.name)
        if config is None:
            return
        key = (message.plan_id, message.action_id)
        bindings = {kv.key: kv.value for kv in message.parameters}
        try:
            operator = self.operators.operator(config.name)
            missing = [p for p, _ in operator.formula.typed_parameters if p not in bindings]
            if missing:
                raise ConfigError(f"the dispatch has no value for parameter(s) {', '.join(missing)}")
            target = self._resolve(config.target(bindings), bindings)
            start = self.tracker.start(key, operator, bindings)
        except (ConfigError, ValueError) as error:
            self._send(message, FeedbackStatus.FAILED, f"action {message.action_id} {config.name}: {error}")
            return
        self._send(message, FeedbackStatus.ENABLED)
        self._apply(start, message)
        run = self._run_actionlib if target.kind == "actionlib" else self._run_service
        threading.Thread(target=run, args=(message, key, target), daemon=True).start()

    @staticmethod
    def _resolve(target: Target, bindings: dict[str, str]) -> Target:
        def values(fields: Any) -> dict[str, Any]:
            return {path: substitute(value, bindings, _rosparam) for path, value in fields.items()}

        return Target(
            target.kind,
            str(substitute(target.name, bindings, _rosparam)),
            str(substitute(target.ros_type, bindings, _rosparam)),
            values(target.fill),
            values(target.expect),
        )

    def _run_actionlib(self, message: ActionDispatch, key: ActionKey, target: Target) -> None:
        package, _, name = target.ros_type.partition("/")
        try:
            action_type = _import(package, "msg", f"{name}Action")
            goal = _import(package, "msg", f"{name}Goal")()
            fill_message(goal, target.fill)
        except ConfigError as error:
            self._finish(message, key, f"{target.ros_type}: {error}")
            return
        with self._lock:
            client = self._clients.get(target.name)
            if client is None:
                client = self._clients[target.name] = actionlib.SimpleActionClient(target.name, action_type)
        while not client.wait_for_server(rospy.Duration(SERVER_WAIT)):
            if rospy.is_shutdown() or not self.tracker.is_running(key):
                return
            rospy.logwarn(
                f"action {message.action_id} {message.name}: waiting for action server {target.name}"
            )
        with self._lock:
            self._goals[key] = client

        def done(status: int, result: Any) -> None:
            with self._lock:
                self._goals.pop(key, None)
            if status != GoalStatus.SUCCEEDED:
                self._finish(message, key, f"{target.name} ended with goal status {status}")
            else:
                difference = message_matches(result, target.expect) if target.expect else None
                self._finish(message, key, f"{target.name}: {difference}" if difference else None)

        client.send_goal(goal, done_cb=done)

    def _run_service(self, message: ActionDispatch, key: ActionKey, target: Target) -> None:
        package, _, name = target.ros_type.partition("/")
        try:
            service_type = _import(package, "srv", name)
            request = _import(package, "srv", f"{name}Request")()
            fill_message(request, target.fill)
            rospy.wait_for_service(target.name, SERVER_WAIT)
            response = rospy.ServiceProxy(target.name, service_type)(request)
        except (ConfigError, rospy.ROSException, rospy.ServiceException) as error:
            self._finish(message, key, f"{target.name}: {error}")
            return
        difference = message_matches(response, target.expect) if target.expect else None
        self._finish(message, key, f"{target.name}: {difference}" if difference else None)

    def _finish(self, message: ActionDispatch, key: ActionKey, failure: str | None) -> None:
        updates = self.tracker.failed(key) if failure else self.tracker.succeeded(key)
        if updates is None:
            return  # cancelled meanwhile: already undone, no feedback
        self._apply(updates, message)
        if failure:
            self._send(
                message, FeedbackStatus.FAILED, f"action {message.action_id} {message.name}: {failure}"
            )
        else:
            self._send(message, FeedbackStatus.SUCCEEDED)

    def _cancel(self, key: ActionKey) -> None:
        with self._lock:
            client = self._goals.pop(key, None)
        updates = self.tracker.failed(key)
        if client is not None:
            client.cancel_goal()
        if updates:
            self._apply(updates, None)
        rospy.loginfo(f"action {key[1]} cancelled: its start effects are undone")

    def _apply(self, updates: list[FactUpdate], message: ActionDispatch | None) -> None:
        if not updates:
            return
        try:
            self.kb.call(
                "update_array",
                KnowledgeUpdateServiceArray,
                [kind for kind, _ in updates],
                [item_to_msg(item) for _, item in updates],
            )
        except KnowledgeBaseError as error:
            action = f"action {message.action_id} {message.name}" if message else "cancelled action"
            rospy.logerr(f"{action}: effects not applied: {error}")

    def _send(self, message: ActionDispatch, status: int, reason: str = "") -> None:
        if reason:
            rospy.logerr(reason)
        self.feedback.publish(
            ActionFeedback(
                action_id=message.action_id,
                plan_id=message.plan_id,
                status=status,
                information=[KeyValue(FAILURE_REASON, reason)] if reason else [],
            )
        )


def main() -> None:
    rospy.init_node("RPActionInterfaceManager")
    try:
        configs = read_actions(rospy.get_param("~actions", None))
        ActionInterfaceManager(configs)
    except (ConfigError, KnowledgeBaseError) as error:
        rospy.logfatal(f"action interface manager: {error}")
        sys.exit(1)
    rospy.loginfo(f"action interfaces ready for {', '.join(c.name for c in configs)}")
    rospy.spin()
