"""The ports of a PLP dispatcher's runtime over rospy, actionlib and the KB services.

Every ROS callback of a dispatcher (a dispatch, a subscribed message, a service answer, an action
result or feedback, the node's timer while the dispatcher has a run) is put on its one queue
(:class:`Events`) and handled by its one worker thread, in arrival order.  The runtime never runs
inside an actionlib or rospy callback thread, so it may cancel a goal or call a service without
deadlocking on their internal locks, and a slow KB call delays, but never loses, the messages behind
it.  A bad message is logged and skipped; the node goes on.
"""

from __future__ import annotations

import queue
import threading
import time
from collections.abc import Callable, Sequence
from typing import Any

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import KeyValue
from rosplan_dispatch_msgs.msg import ActionFeedback, CompletePlan, EsterelPlan
from std_msgs.msg import Bool, Float64, Int64, String

from plp_rosplan import srv as plp_srv
from plp_rosplan.kb.items import KnowledgeItem, fact
from plp_rosplan.kb.kb_client import KnowledgeBaseClient
from plp_rosplan.kb.kb_services import KnowledgeBaseError
from plp_rosplan.pddl.details import OperatorDetails
from plp_rosplan.planning.nodes.message_conversion import action_of, esterel_of
from plp_rosplan.plans.plan_model import PlanAction
from plp_rosplan.plp.glue import Channel, ChannelKind, MessagePart
from plp_rosplan.plp_dispatcher.goal_gate import GoalGate
from plp_rosplan.plp_dispatcher.runtime import DispatcherRuntime
from plp_rosplan.runs.message_types import BUILTIN_TYPES, ChannelTypes
from plp_rosplan.runs.termination import ModuleEnd

_WRAPPERS = {bool: Bool, int: Int64, float: Float64, str: String}


class Events:
    """One worker thread running queued callables in order."""

    def __init__(self) -> None:
        self._queue: queue.Queue[Callable[[], None]] = queue.Queue()
        threading.Thread(target=self._work, name="plp_dispatcher_events", daemon=True).start()

    def put(self, job: Callable[[], None]) -> None:
        self._queue.put(job)

    def _work(self) -> None:
        while not rospy.is_shutdown():
            try:
                job = self._queue.get(timeout=0.5)
            except queue.Empty:
                continue
            try:
                job()
            except Exception as error:  # the node outlives any single bad event
                rospy.logerr(f"PLP dispatcher: {type(error).__name__}: {error}")


class RosKnowledgeBase:
    """The runtime's KB port over the KB client (answers about the domain are cached)."""

    def __init__(self, client: KnowledgeBaseClient):
        self.client = client
        self._operators: dict[str, OperatorDetails] = {}
        self._labels: dict[str, tuple[str, ...]] = {}

    def operator(self, name: str) -> OperatorDetails | None:
        if name not in self._operators:
            try:
                self._operators[name] = self.client.operator(name)
            except KnowledgeBaseError as error:
                if error.refused:
                    return None  # the KB has no such operator (not cached: it may be restarting)
                raise
        return self._operators[name]

    def labels(self, predicate: str) -> tuple[str, ...] | None:
        if predicate not in self._labels:
            try:
                details = self.client.predicate(predicate)
            except KnowledgeBaseError as error:
                if error.refused:
                    return None  # the KB has no such predicate (not cached: it may be restarting)
                raise
            self._labels[predicate] = tuple(key for key, _ in details.formula.typed_parameters)
        return self._labels[predicate]

    def update(self, updates: Sequence[tuple[int, KnowledgeItem]]) -> str:
        try:
            self.client.update_array(updates)
        except KnowledgeBaseError as error:
            if error.refused:
                return str(error)
            raise
        return ""

    def holds(self, predicate: str, args: Sequence[str]) -> bool:
        return self.client.holds(fact(predicate, *args))

    def function_value(self, function: str, args: Sequence[str]) -> float | None:
        """The value of ``(function args...)``, None when the KB has none (matched without case,
        as the KB matches facts)."""
        wanted = [a.lower() for a in args]
        for item in self.client.function_values(function):
            if [value.lower() for _, value in item.values] == wanted:
                return float(item.function_value)
        return None

    def instances(self, type_name: str) -> Sequence[str]:
        return self.client.instances(type_name, include_constants=True, include_subtypes=True)


class RosMessageStore:
    """The runtime's message-store port over the KB's ``message_store/*`` services.  Plain values
    (a float read from a field) are stored as the std_msgs message of their type and given back
    unwrapped to a module that wants a plain field."""

    def __init__(self, client: KnowledgeBaseClient):
        self.client = client

    def put(self, name: str, value: Any) -> None:
        wrapper = _WRAPPERS.get(type(value))
        message = wrapper(value) if wrapper is not None else value
        if not hasattr(message, "_type"):
            raise ValueError(f"a {type(value).__name__} is not a ROS message")
        self.client.put_message(name, message)

    def get(self, name: str, ros_type: str | None) -> Any | None:
        plain = ros_type is None or ros_type in BUILTIN_TYPES
        try:
            message = self.client.get_message(name, "" if plain or ros_type is None else ros_type)
        except (KnowledgeBaseError, ValueError) as error:
            rospy.logwarn(f"message store: '{name}': {error}")
            return None
        if message is None:
            return None
        if plain and ros_type is not None and type(message) in _WRAPPERS.values():
            return message.data
        return message


class RosLookups:
    """The glue's values from data: the message store, ROS parameters and KB function values."""

    def __init__(self, kb: RosKnowledgeBase, store: RosMessageStore):
        self.kb, self.store = kb, store

    def stored(self, name: str) -> Any | None:
        return self.store.get(name, None)

    def ros_parameter(self, name: str) -> Any | None:
        return rospy.get_param(name, None)

    def kb_function(self, function: str, args: tuple[str, ...]) -> float | None:
        try:
            return self.kb.function_value(function, args)
        except KnowledgeBaseError as error:
            rospy.logwarn(f"({function} {' '.join(args)}): {error}")
            return None


class RosModule:
    """The module's channels: publishers, service calls in threads, one action client per server."""

    def __init__(
        self,
        sent: Sequence[Channel],
        types: dict[Channel, ChannelTypes],
        events: Events,
        service_wait: float,
    ):
        """``sent``: the channels the dispatcher starts and stops the module on."""
        self.types, self.events, self.service_wait = types, events, service_wait
        self.runtime: DispatcherRuntime | None = None
        self._endpoints: dict[Channel, Any] = {}
        self._goals = GoalGate()
        self._latest_goal: dict[Channel, int] = {}  # channel -> ticket of the goal last sent on it
        for channel in sent:
            channel_types = types.get(channel)
            if channel_types is None:
                continue  # unavailable: the runtime fails the actions that need it
            opened = _SENDING_ENDPOINTS.get(channel.kind)
            if opened is not None:
                self._endpoints[channel] = opened(channel.name, channel_types.handle)

    def _deliver(self, event: Callable[[DispatcherRuntime], None]) -> None:
        """Queues a module's answer for the runtime (set right after this port is made)."""
        runtime = self.runtime
        if runtime is not None:
            self.events.put(lambda: event(runtime))

    def publish(self, channel: Channel, message: Any) -> None:
        self._endpoints[channel].publish(message)

    def call(self, channel: Channel, request: Any, ticket: int) -> None:
        threading.Thread(target=self._call, args=(channel, request, ticket), daemon=True).start()

    def _call(self, channel: Channel, request: Any, ticket: int) -> None:
        try:
            rospy.wait_for_service(channel.name, self.service_wait)
            response = rospy.ServiceProxy(channel.name, self.types[channel].handle)(request)
            end, answer = ModuleEnd(True, f"service {channel.name} answered"), response
        except (rospy.ROSException, rospy.ServiceException) as error:
            end, answer = ModuleEnd(False, f"service {channel.name} failed: {error}"), None
        self._deliver(lambda runtime: runtime.on_module_end(channel, end, answer, ticket))

    def send_goal(self, channel: Channel, goal: Any, ticket: int) -> None:
        self._goals.hand_over(channel, ticket)
        threading.Thread(target=self._send_goal, args=(channel, goal, ticket), daemon=True).start()

    def _send_goal(self, channel: Channel, goal: Any, ticket: int) -> None:
        client = self._endpoints[channel]
        if not client.wait_for_server(rospy.Duration(self.service_wait)):
            end = ModuleEnd(
                False, f"action server {channel.name} is not available after {self.service_wait:g} s"
            )
            self._deliver(lambda runtime: runtime.on_module_end(channel, end, None, ticket))
            return

        finished = threading.Event()

        def done(state: int, result: Any) -> None:
            finished.set()
            text = client.get_goal_status_text()
            name = _STATE_NAMES.get(state, str(state))
            end = ModuleEnd(
                state == GoalStatus.SUCCEEDED,
                f"action {channel.name} ended {name}{': ' + text if text else ''}",
            )
            self._deliver(lambda runtime: runtime.on_module_end(channel, end, result, ticket))

        def feedback(message: Any) -> None:
            self._deliver(lambda runtime: runtime.on_message(channel, MessagePart.FEEDBACK, message))

        if self._goals.send(
            channel, ticket, lambda: client.send_goal(goal, done_cb=done, feedback_cb=feedback)
        ):
            self._latest_goal[channel] = ticket
            self._watch_server(channel, client, ticket, finished)

    def _watch_server(
        self, channel: Channel, client: actionlib.SimpleActionClient, ticket: int, finished: threading.Event
    ) -> None:
        """Fails the goal when its action server falls silent: a server publishes its goals'
        status several times a second, and one whose node died (killed, crashed) never answers
        the goal, which would leave the run to its timeout, or to none."""
        last, heard = None, time.monotonic()
        while not finished.wait(0.2) and self._latest_goal.get(channel) == ticket and not rospy.is_shutdown():
            status = client.action_client.last_status_msg
            if status is not last:
                last, heard = status, time.monotonic()
            elif time.monotonic() - heard > SERVER_SILENCE:
                break
        else:
            return
        end = ModuleEnd(
            False,
            f"action server {channel.name} sent no goal status for {SERVER_SILENCE:g} s while the goal "
            "was active: its node has ended",
        )
        self._deliver(lambda runtime: runtime.on_module_end(channel, end, None, ticket))

    def cancel_goal(self, channel: Channel) -> None:
        self._goals.cancel(channel, self._endpoints[channel].cancel_goal)

    def subscribers(self, channel: Channel) -> int | None:
        """The nodes connected to the topic, but the PLP monitor: it listens to every trigger topic
        to watch the modules, and hearing a command is not acting on it."""
        endpoint = self._endpoints.get(channel)
        if not isinstance(endpoint, rospy.Publisher):
            return None
        # rospy keeps each subscriber's connection with its node name (endpoint_id).
        connections = list(getattr(endpoint.impl, "connections", ()))
        return sum(1 for c in connections if _node_base_name(getattr(c, "endpoint_id", "")) != MONITOR_NODE)


# Seconds without a status message from an action server, while a goal is active, after which its
# node is taken for dead (actionlib servers publish status at 5 Hz by default).
SERVER_SILENCE = 3.0

MONITOR_NODE = "plp_monitor"  # the PLP monitor's node name, as plp_rosplan's launch files give it


def feedback_listeners(publisher: rospy.Publisher) -> int:
    """The nodes connected to a feedback publisher, but the PLP monitor: it hears feedback too,
    and a feedback only it heard would reach no plan dispatcher."""
    connections = list(getattr(publisher.impl, "connections", ()))
    return sum(1 for c in connections if _node_base_name(getattr(c, "endpoint_id", "")) != MONITOR_NODE)


def _node_base_name(name: str) -> str:
    return name.rstrip("/").rpartition("/")[2]


# What the dispatcher keeps open on a channel it sends on, per channel kind (a service is looked up
# at each call); the rest of what a kind means is its transport, plp_rosplan.runs.transports.
_SENDING_ENDPOINTS: dict[ChannelKind, Callable[[str, type], Any]] = {
    ChannelKind.TOPIC: lambda name, handle: rospy.Publisher(name, handle, queue_size=10),
    ChannelKind.ACTION: actionlib.SimpleActionClient,
}

_STATE_NAMES = {
    getattr(GoalStatus, n): n
    for n in (
        "PENDING",
        "ACTIVE",
        "PREEMPTED",
        "SUCCEEDED",
        "ABORTED",
        "REJECTED",
        "PREEMPTING",
        "RECALLING",
        "RECALLED",
        "LOST",
    )
}


class RosPlanner:
    """Feedback to the plan dispatcher (latched, as ROSPlan's interfaces publish it) and replan
    requests to the supervisor."""

    def __init__(self, feedback_topic: str, replan_service: str):
        self.publisher = rospy.Publisher(feedback_topic, ActionFeedback, queue_size=100, latch=True)
        self.replan_service = replan_service

    def feedback(self, action: PlanAction, status: int, information: Sequence[tuple[str, str]]) -> None:
        self.publisher.publish(
            ActionFeedback(action.action_id, action.plan_id, status, [KeyValue(k, v) for k, v in information])
        )

    def request_replan(self, reason: str) -> tuple[bool, str]:
        try:
            rospy.wait_for_service(self.replan_service, 2.0)
            reply = rospy.ServiceProxy(self.replan_service, plp_srv.RequestReplan)(reason)
        except (rospy.ROSException, rospy.ServiceException) as error:
            return False, f"{self.replan_service}: {error}"
        return reply.accepted, reply.message


def plan_actions(message: rospy.AnyMsg) -> list[PlanAction]:
    """The actions of a plan as either parser publishes it (EsterelPlan or CompletePlan)."""
    type_name = message._connection_header.get("type", "")
    if type_name == EsterelPlan._type:
        plan = EsterelPlan()
        plan.deserialize(message._buff)
        return esterel_of(plan).actions
    if type_name == CompletePlan._type:
        plan = CompletePlan()
        plan.deserialize(message._buff)
        return [action_of(a) for a in plan.plan]
    raise ValueError(f"a {type_name or 'message of unknown type'} is not a plan")


class RosLog:
    def info(self, text: str) -> None:
        rospy.loginfo(text)

    def warn(self, text: str) -> None:
        rospy.logwarn(text)

    def error(self, text: str) -> None:
        rospy.logerr(text)


class RosClock:
    def now(self) -> float:
        return rospy.get_time()
