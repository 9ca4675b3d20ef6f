"""``rosplan_plan_dispatcher``: ROSPlan's simple and Esterel plan dispatchers over the event-driven core.

Beyond ROSPlan: ``~dispatch_outcome`` (latched String) says how the last dispatch ended and why (with
the ``reason`` and ``failure_mode`` a failed action's feedback carries in ``information``);
``~precondition_wait`` and ``~action_timeout_margin`` tune the waits of ``planning.dispatch``;
``~action_deadline_factor`` (0: off, as in ROSPlan) and ``~action_deadline_margin`` (10 s) give every
action a deadline of max(duration x factor, duration + margin) seconds, after which an action without
final feedback is reported ``ACTION_FAILED`` ("no feedback from the action interface within N s").
``dispatch_plan`` called before a plan arrived since the last dispatch (clients call it right after
``parse_plan`` returns, while the parser's message may still be on its way) waits up to
``~plan_wait`` seconds (2) for it, then dispatches the last plan again, as ROSPlan does.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Sequence

import actionlib
import rospy
from diagnostic_msgs.msg import KeyValue
from rosplan_dispatch_msgs.msg import (
    ActionDispatch,
    ActionFeedback,
    CompletePlan,
    NonBlockingDispatchAction,
    NonBlockingDispatchFeedback,
    NonBlockingDispatchResult,
)
from rosplan_dispatch_msgs.msg import EsterelPlan as EsterelPlanMsg
from rosplan_dispatch_msgs.srv import DispatchService, DispatchServiceResponse
from rosplan_knowledge_msgs.msg import StatusUpdate
from std_msgs.msg import String
from std_srvs.srv import Empty, EmptyResponse

from plp_rosplan.kb.kb_client import KnowledgeBaseClient
from plp_rosplan.kb.kb_services import ROSPLAN_CPP_KNOWLEDGE_BASE_DEFAULT, KnowledgeBaseError
from plp_rosplan.pddl.details import OperatorDetails
from plp_rosplan.planning.dispatch import (
    AtStartConditions,
    Dispatch,
    DispatchOptions,
    DispatchResult,
    EsterelDispatch,
    RealClock,
    SimpleDispatch,
)
from plp_rosplan.planning.inbox import Inbox
from plp_rosplan.planning.nodes.message_conversion import action_of, dispatch_msg, esterel_of
from plp_rosplan.plans.action_effects import effect_updates, undo
from plp_rosplan.plans.dot import DispatchView, plan_graph_dot
from plp_rosplan.plans.esterel import EsterelPlan
from plp_rosplan.plans.plan_model import PlanAction
from plp_rosplan.ros_node_support import fail_service, param, private_name

SIMPLE, ESTEREL = "simple", "esterel"
DEFAULT_NODE_NAMES = {SIMPLE: "rosplan_simple_plan_dispatcher", ESTEREL: "rosplan_esterel_plan_dispatcher"}


class GraphPublisher(threading.Thread):
    """Publishes the DOT graph off the dispatch path: state changes only mark it stale.

    Rendering holds the interpreter's lock for a millisecond or more on a plan of some size, and a
    feedback arriving meanwhile waits for it; so the changes of a burst (actions that end as soon as
    they start) are gathered for ``COALESCE`` seconds and drawn once, and a viewer still sees each
    state within a tenth of a second.
    """

    COALESCE = 0.1

    def __init__(self, publisher: rospy.Publisher, render):
        super().__init__(daemon=True)
        self._publisher = publisher
        self._render = render
        self._stale = threading.Event()

    def mark_stale(self) -> None:
        self._stale.set()

    def run(self) -> None:
        while not rospy.is_shutdown():
            if self._stale.wait(0.5):
                time.sleep(self.COALESCE)
                self._stale.clear()
                self._publisher.publish(String(self._render()))


class PlanDispatcher:
    def __init__(self, kind: str):
        self.kind = kind
        self.kb = KnowledgeBaseClient(param("knowledge_base", ROSPLAN_CPP_KNOWLEDGE_BASE_DEFAULT))
        self.options = DispatchOptions(
            timeout_actions=bool(param("timeout_actions", kind == ESTEREL)),
            action_timeout_fraction=float(param("action_timeout_fraction", 0.0)),
            action_timeout_margin=float(
                param("action_timeout_margin", DispatchOptions.action_timeout_margin)
            ),
            precondition_wait=float(param("precondition_wait", DispatchOptions.precondition_wait)),
            action_deadline_factor=float(
                param("action_deadline_factor", DispatchOptions.action_deadline_factor)
            ),
            action_deadline_margin=float(
                param("action_deadline_margin", DispatchOptions.action_deadline_margin)
            ),
        )
        self.display_edge_type = bool(param("display_edge_type", False))
        self.conditions = AtStartConditions(self._operator_details, self.kb.query)
        self._plans: Inbox[list[PlanAction] | EsterelPlan] = Inbox()
        self._plan_wait = float(param("plan_wait", 2.0))
        self.current: Dispatch | None = None
        self._busy = threading.Lock()
        feedback_topic = private_name(param("action_feedback_topic", "action_feedback"))
        # queue sizes above 1: a dispatch burst must not lose messages to a slow subscriber
        self.dispatch_publisher = rospy.Publisher(
            private_name(param("action_dispatch_topic", "action_dispatch")),
            ActionDispatch,
            queue_size=100,
            latch=True,
        )
        self.feedback_publisher = rospy.Publisher(feedback_topic, ActionFeedback, queue_size=100, latch=True)
        self.outcome_publisher = rospy.Publisher(
            private_name("dispatch_outcome"), String, queue_size=1, latch=True
        )
        self.graph: GraphPublisher | None = None
        if kind == ESTEREL:
            self.graph = GraphPublisher(
                rospy.Publisher(
                    private_name(param("plan_graph_topic", "plan_graph")), String, queue_size=1000, latch=True
                ),
                self.render_graph,
            )
            self.graph.start()
            self.graph.mark_stale()
        rospy.Subscriber(
            private_name(param("plan_topic", "complete_plan")),
            EsterelPlanMsg if kind == ESTEREL else CompletePlan,
            self._plan_callback,
            queue_size=1,
        )
        rospy.Subscriber(feedback_topic, ActionFeedback, self._feedback_callback, queue_size=1000)
        rospy.Subscriber(self.kb.path("status/update"), StatusUpdate, self._knowledge_callback, queue_size=10)
        self.action_server = actionlib.SimpleActionServer(
            private_name("dispatch_plan_action"),
            NonBlockingDispatchAction,
            self._dispatch_goal,
            auto_start=False,
        )
        self.action_server.register_preempt_callback(self._preempt_goal)
        self.action_server.start()
        rospy.Service(private_name("dispatch_plan"), DispatchService, self._dispatch_service)
        rospy.Service(private_name("cancel_dispatch"), Empty, self._cancel_service)

    # -------------------------------------------------------------- port used by the dispatch core
    def dispatch(self, action: PlanAction) -> None:
        self.dispatch_publisher.publish(dispatch_msg(action))

    def feedback(self, action: PlanAction, status: int, information: Sequence[tuple[str, str]] = ()) -> None:
        message = ActionFeedback(
            action_id=action.action_id,
            plan_id=action.plan_id,
            status=status,
            information=[KeyValue(key, value) for key, value in information],
        )
        self.feedback_publisher.publish(message)
        self._forward(message)

    def unmet_conditions(self, action: PlanAction) -> list[str]:
        try:
            return self.conditions.unmet(action)
        except KnowledgeBaseError as error:
            return [f"cannot ask the knowledge base: {error}"]

    def changed(self) -> None:
        if self.graph is not None:
            self.graph.mark_stale()

    def abandon(self, action: PlanAction) -> None:
        details = self._operator_details(action.name)
        if details is None:
            return
        try:
            predicates = {ref.name for ref in (*details.at_start_add_effects, *details.at_start_del_effects)}
            labels, sensed = {}, set()
            for name in predicates:
                predicate = self.kb.predicate(name)
                labels[name] = [key for key, _ in predicate.formula.typed_parameters]
                if predicate.is_sensed:
                    sensed.add(name)
            updates = undo(effect_updates(details, action.bindings, labels.__getitem__, sensed, "start"))
            if updates:
                self.kb.update_array(updates)
        except (KnowledgeBaseError, ValueError) as error:
            rospy.logerr(f"action {action.action_id} {action}: its at-start effects stay: {error}")
            return
        rospy.logwarn(
            f"action {action.action_id} {action}: its interface went silent; its at-start effects are "
            f"taken back ({len(updates)} update(s))"
        )

    # -------------------------------------------------------------- KB
    def _operator_details(self, name: str) -> OperatorDetails | None:
        try:
            return self.kb.operator(name)
        except KnowledgeBaseError as error:
            rospy.logwarn(f"operator '{name}': {error}")
            return None

    def goals_achieved(self) -> bool:
        try:
            goals = self.kb.goals()
            return not goals or all(self.kb.query(goals))
        except KnowledgeBaseError as error:
            rospy.logerr(f"goal check: {error}")
            return False

    # -------------------------------------------------------------- topics
    def _plan_callback(self, message) -> None:
        try:
            plan = [action_of(m) for m in message.plan] if self.kind == SIMPLE else esterel_of(message)
        except ValueError as error:
            rospy.logerr(f"plan refused: {error}")
            return
        self._plans.put(plan)
        if self.current is None or self.current.result is not None:
            self.changed()
        count = len(plan) if isinstance(plan, list) else len(plan.actions)
        rospy.loginfo(f"received a plan of {count} action(s)")

    def _feedback_callback(self, message: ActionFeedback) -> None:
        if getattr(message, "_connection_header", {}).get("callerid") == rospy.get_name():
            return  # our own "dispatched" echo
        current = self.current
        if current is not None:
            current.on_feedback(
                message.action_id, message.status, [(pair.key, pair.value) for pair in message.information]
            )
        self._forward(message)

    def _knowledge_callback(self, _message: StatusUpdate) -> None:
        current = self.current
        if current is not None:
            current.on_knowledge_changed()

    def _forward(self, message: ActionFeedback) -> None:
        if self.action_server.is_active():
            self.action_server.publish_feedback(NonBlockingDispatchFeedback(feedback=message))

    # -------------------------------------------------------------- dispatch
    def run(self) -> tuple[DispatchResult, bool] | None:
        """Dispatches the current plan to its end; None when a dispatch is already running."""
        if not self._busy.acquire(blocking=False):
            return None
        try:
            plan, new = self._plans.take(self._plan_wait)
            if not new:
                rospy.loginfo(
                    f"dispatch_plan: no plan received since the last dispatch within {self._plan_wait:g} s; "
                    "dispatching the last plan again"
                )
            if plan is None:
                plan = [] if self.kind == SIMPLE else EsterelPlan()
            if isinstance(plan, list):
                dispatch: Dispatch = SimpleDispatch(plan, self, RealClock(), self.options)
            else:
                dispatch = EsterelDispatch(plan, self, RealClock(), self.options)
            self.current = dispatch
            dispatch.start()
            result = dispatch.wait()
            assert result is not None, "wait() without a timeout returns once the dispatch has ended"
            achieved = self.goals_achieved()
            line = (
                "dispatch succeeded" if result.success else f"dispatch failed: {result.reason}"
            ) + f"; goals {'achieved' if achieved else 'not achieved'}"
            (rospy.loginfo if result.success else rospy.logwarn)(line)
            self.outcome_publisher.publish(String(result.reason if not result.success else line))
            self.changed()
            return result, achieved
        finally:
            self._busy.release()

    def render_graph(self) -> str:
        current = self.current
        if isinstance(current, EsterelDispatch) and current.result is None:
            view = DispatchView(
                set(current.received),
                set(current.dispatched),
                set(current.completed),
                set(current.state.active_edges),
            )
            return plan_graph_dot(current.plan, view, self.display_edge_type)
        latest = self._plans.latest(0.0)
        plan = latest if isinstance(latest, EsterelPlan) else EsterelPlan()  # only Esterel has a graph
        return plan_graph_dot(plan, DispatchView(), self.display_edge_type)

    def _dispatch_service(self, _request) -> DispatchServiceResponse:
        outcome = self.run()
        if outcome is None:
            fail_service("dispatch_plan: a dispatch is already running")
        result, achieved = outcome
        return DispatchServiceResponse(success=result.success, goal_achieved=achieved)

    def _cancel_service(self, _request) -> EmptyResponse:
        current = self.current
        if current is not None and current.result is None:
            rospy.loginfo("cancel_dispatch: cancelling the running dispatch")
            current.cancel()
        return EmptyResponse()

    def _dispatch_goal(self, _goal) -> None:
        outcome = self.run()
        if outcome is None:
            rospy.logwarn("dispatch_plan_action: a dispatch is already running; goal aborted")
            self.action_server.set_aborted(NonBlockingDispatchResult(False, False))
            return
        result, achieved = outcome
        answer = NonBlockingDispatchResult(success=result.success, goal_achieved=achieved)
        if self.action_server.is_preempt_requested():
            self.action_server.set_preempted(answer)
        else:
            self.action_server.set_succeeded(answer)

    def _preempt_goal(self) -> None:
        current = self.current
        if current is not None and current.result is None:
            current.cancel("dispatch cancelled by the action client")


def main(kind: str = ESTEREL) -> None:
    rospy.init_node(DEFAULT_NODE_NAMES[kind])
    kind = str(param("dispatcher", kind))
    if kind not in (SIMPLE, ESTEREL):
        rospy.logfatal(f"~dispatcher is '{kind}': use 'simple' or 'esterel'")
        return
    PlanDispatcher(kind)
    rospy.loginfo(f"{kind} plan dispatcher ready")
    rospy.spin()
