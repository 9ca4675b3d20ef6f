"""``rosplan_plan_supervisor``: replans through the four ROSPlan services until the goals hold.

It is a client of the standard services only, so it also drives an original ROSPlan system.  When the
interfaces are this package's, the reasons of failures come from their latched ``planning_outcome``
and ``dispatch_outcome`` topics.

Parameters: ``~max_attempts`` (10), ``~autostart`` (true: run once at start-up), the node names of
the four interfaces (``~problem_interface``, ``~planner_interface``, ``~parsing_interface``,
``~plan_dispatcher``, ROSPlan's defaults), ``~same_failure_limit`` (2; 0 turns it off): after that
many attempts in a row that end with the same grounded action failing the same way, its module is
taken out of service for the rest of the run through the KB (``~knowledge_base``,
rosplan_knowledge_base), or the run stops early saying why (``planning.repeated_failures``).  Which
action failed, and how, the supervisor reads from the plan dispatcher's ``action_dispatch`` and
``action_feedback`` topics.  Services: ``~supervise`` (DispatchService) runs the loop
on demand; ``~request_replan`` (plp_rosplan/RequestReplan) cancels the running dispatch
(``/<plan_dispatcher>/cancel_dispatch``) and plans again, the next attempt saying the given reason.
Latched topics: ``~attempts`` (String) one line per attempt, ``~result`` (String) how the last run
ended, as JSON ``{"goal_achieved", "attempts", "failures", "learned", "stopped_early",
"description"}``.

Nodes that die and are started again (roslaunch's ``respawn``): a call of a planning service whose
node is gone, or is not back yet, waits for it up to ``~service_restart_wait`` seconds (30), saying
so in the log, instead of spending an attempt on each refused connection; generating, planning and
parsing are then asked again.  A dispatch whose plan dispatcher died during the call is a failed
attempt: the next one plans again from the KB.  With ``~state_path`` the run's progress is kept in
that file (``planning.supervisor_state``), and a supervisor started again by the same launch (the
launch's ``~launch_id``) goes on with the run, or publishes again the result of a run that had
ended; a ``~supervise`` call made while a run is going on waits for that run and answers its outcome.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Callable
from typing import TypeVar

import rosgraph
import rospy
from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback
from rosplan_dispatch_msgs.srv import DispatchService, DispatchServiceResponse
from rospy.exceptions import TransportInitError
from std_msgs.msg import String
from std_srvs.srv import Empty

from plp_rosplan.kb.items import KnowledgeItem
from plp_rosplan.kb.kb_client import ROS_RETRY, KnowledgeBaseClient
from plp_rosplan.kb.kb_services import KNOWLEDGE_BASE_NODE, Failure, KnowledgeBaseError, RetryPolicy
from plp_rosplan.pddl.details import OperatorDetails
from plp_rosplan.planning.nodes.message_conversion import action_of
from plp_rosplan.planning.repeated_failures import (
    DEFAULT_SAME_FAILURE_LIMIT,
    ActionFailure,
    ModuleLocks,
    RepeatedFailures,
)
from plp_rosplan.planning.supervisor import (
    DispatchOutcome,
    RunProgress,
    StepFailed,
    Supervision,
    SupervisionResult,
)
from plp_rosplan.planning.supervisor_state import StateFileError, SupervisorState, read_state, write_state
from plp_rosplan.plans.plan_model import FAILURE_MODE, FeedbackStatus, PlanAction, describe_failure
from plp_rosplan.ros_node_support import fail_service, param, private_name, wait_for_services
from plp_rosplan.srv import RequestReplan, RequestReplanResponse

_SERVICE_WAIT = 30.0
_OUTCOME_WAIT = 1.0  # seconds for a latched outcome message to follow its service answer
# A restarted node is back after roslaunch's respawn_delay and its start-up, a few seconds.
_SERVICE_RESTART_WAIT = 30.0
_RETRY_PAUSE = 0.25
# The request did not reach the service: its node is not registered, or refuses connections.
_UNREACHED = RetryPolicy(transient=(TransportInitError, rosgraph.MasterError))

# An action interface ends its action by one of these (ENABLED only says it started).
_FINAL_STATUSES = (FeedbackStatus.SUCCEEDED, FeedbackStatus.FAILED, FeedbackStatus.PRECONDITION_FALSE)
# Seconds to let the actions of a dispatch whose plan dispatcher died end before planning again: a
# plan made while they run finds their modules busy and their effects not yet in the KB.
_RUNNING_ACTIONS_WAIT = 60.0
# Seconds for a cancelled dispatch to end (its actions are sent cancel_action).
_CANCELLED_DISPATCH_WAIT = 5.0

T = TypeVar("T")


class DispatchLost(StepFailed):
    """The plan dispatcher died while it dispatched: its dispatch, and its answer, are lost."""


class OutcomeListener:
    """The latest text on an outcome topic, and a way to wait for the one a call produced."""

    def __init__(self, topic: str):
        self._condition = threading.Condition()
        self._count = 0
        self._text = ""
        rospy.Subscriber(topic, String, self._callback, queue_size=10)

    def _callback(self, message: String) -> None:
        with self._condition:
            self._count += 1
            self._text = message.data
            self._condition.notify_all()

    @property
    def count(self) -> int:
        with self._condition:
            return self._count

    def text_after(self, count: int, timeout: float = _OUTCOME_WAIT) -> str:
        with self._condition:
            self._condition.wait_for(lambda: self._count > count, timeout)
            return self._text if self._count > count else ""


class FailedActions:
    """The first action that failed during a dispatch, and the actions still running, from the
    dispatcher's topics."""

    def __init__(self, dispatch_topic: str, feedback_topic: str):
        self._condition = threading.Condition()
        self._dispatched: dict[tuple[int, int], PlanAction] = {}
        self._ended: set[tuple[int, int]] = set()
        # failures whose dispatch has not been seen yet: the two topics arrive on threads of their own
        self._unmatched: dict[tuple[int, int], list[tuple[str, str]]] = {}
        self._failure: ActionFailure | None = None
        rospy.Subscriber(dispatch_topic, ActionDispatch, self._dispatch_callback, queue_size=100)
        rospy.Subscriber(feedback_topic, ActionFeedback, self._feedback_callback, queue_size=100)

    def forget(self) -> None:
        """A new dispatch begins: what earlier ones dispatched and failed is not its."""
        with self._condition:
            self._dispatched.clear()
            self._ended.clear()
            self._unmatched.clear()
            self._failure = None

    def _dispatch_callback(self, message: ActionDispatch) -> None:
        action = action_of(message)
        key = (action.plan_id, action.action_id)
        with self._condition:
            self._dispatched.setdefault(key, action)
            information = self._unmatched.pop(key, None)
            if information is not None:
                self._note_failure(self._dispatched[key], information)

    def _feedback_callback(self, message: ActionFeedback) -> None:
        if message.status in _FINAL_STATUSES:
            with self._condition:
                self._ended.add((message.plan_id, message.action_id))
                self._condition.notify_all()
        if message.status != FeedbackStatus.FAILED:
            return
        information = [(pair.key, pair.value) for pair in message.information]
        key = (message.plan_id, message.action_id)
        with self._condition:
            action = self._dispatched.get(key)
            if action is None:
                self._unmatched.setdefault(key, information)
            else:
                self._note_failure(action, information)

    def _note_failure(self, action: PlanAction, information: list[tuple[str, str]]) -> None:
        """Called with the condition held; the first failure of the dispatch is kept."""
        if self._failure is None:
            self._failure = ActionFailure(
                action, dict(information).get(FAILURE_MODE, "").strip(), describe_failure(information)
            )
            self._condition.notify_all()

    def running_after(self, timeout: float) -> list[PlanAction]:
        """Waits up to ``timeout`` s for every dispatched action to end; those still running."""

        def running() -> list[PlanAction]:
            return [action for key, action in self._dispatched.items() if key not in self._ended]

        with self._condition:
            self._condition.wait_for(lambda: not running() or rospy.is_shutdown(), timeout)
            return running()

    def first(self) -> ActionFailure | None:
        with self._condition:
            self._condition.wait_for(lambda: self._failure is not None, _OUTCOME_WAIT)
            return self._failure


class KnowledgeBaseModules:
    """``ModuleKnowledge`` over the KB's services."""

    def __init__(self, kb: KnowledgeBaseClient):
        self._kb = kb

    def operator(self, name: str) -> OperatorDetails:
        return self._kb.operator(name)

    def labels(self, predicate: str) -> list[str]:
        return [key for key, _ in self._kb.predicate(predicate).formula.typed_parameters]

    def holds(self, item: KnowledgeItem) -> bool:
        return self._kb.holds(item)

    def update(self, update_type: int, item: KnowledgeItem) -> None:
        self._kb.update(update_type, item)


class ServicePipeline:
    def __init__(self):
        names = {
            key: str(param(key, default)).strip("/")
            for key, default in (
                ("problem_interface", "rosplan_problem_interface"),
                ("planner_interface", "rosplan_planner_interface"),
                ("parsing_interface", "rosplan_parsing_interface"),
                ("plan_dispatcher", "rosplan_plan_dispatcher"),
            )
        }
        self.services = {
            "problem": f"/{names['problem_interface']}/problem_generation_server",
            "plan": f"/{names['planner_interface']}/planning_server",
            "parse": f"/{names['parsing_interface']}/parse_plan",
            "dispatch": f"/{names['plan_dispatcher']}/dispatch_plan",
            "cancel": f"/{names['plan_dispatcher']}/cancel_dispatch",
        }
        self.planning_outcome = OutcomeListener(f"/{names['planner_interface']}/planning_outcome")
        self.dispatch_outcome = OutcomeListener(f"/{names['plan_dispatcher']}/dispatch_outcome")
        self.failed_actions = FailedActions(
            f"/{names['plan_dispatcher']}/action_dispatch", f"/{names['plan_dispatcher']}/action_feedback"
        )
        self.restart_wait = float(param("service_restart_wait", _SERVICE_RESTART_WAIT))

    def wait(self) -> None:
        wait_for_services(self.services.values(), _SERVICE_WAIT)

    def _call(self, step: str, service_type, listener: OutcomeListener | None = None):
        """Calls the step's service; a node that is gone is waited for and asked again, except
        during a dispatch (``dispatch``): a dispatch that was under way is lost with its node."""
        service = self.services[step]
        proxy = rospy.ServiceProxy(service, service_type)
        before = listener.count if listener else 0
        return _until_back(
            service,
            proxy,
            lost_is_final=step == "dispatch",
            wait=self.restart_wait,
            on_refusal=lambda error: StepFailed(
                f"{service} failed: {(listener.text_after(before) if listener else '') or error}"
            ),
        )

    def generate_problem(self) -> None:
        self._call("problem", Empty)

    def plan(self) -> None:
        self._call("plan", Empty, self.planning_outcome)

    def parse(self) -> None:
        self._call("parse", Empty)

    def dispatch(self) -> DispatchOutcome:
        before = self.dispatch_outcome.count
        self.failed_actions.forget()
        try:
            answer = self._call("dispatch", DispatchService)
        except DispatchLost:
            self._let_running_actions_end()
            raise
        if answer.success:
            return DispatchOutcome(True, answer.goal_achieved)
        reason = self.dispatch_outcome.text_after(before)
        return DispatchOutcome(False, answer.goal_achieved, reason, self.failed_actions.first())

    def _let_running_actions_end(self) -> None:
        running = self.failed_actions.running_after(0.0)
        if not running:
            return
        names = ", ".join(str(action) for action in running)
        rospy.logwarn(
            f"the plan dispatcher went away while {names} ran: waiting up to {_RUNNING_ACTIONS_WAIT:g} s "
            "for them to end, so that the next plan starts from their outcome"
        )
        still = self.failed_actions.running_after(_RUNNING_ACTIONS_WAIT)
        if still:
            rospy.logwarn(f"{', '.join(str(action) for action in still)} still running: planning anyway")
        else:
            rospy.loginfo("the actions of the lost dispatch have ended")

    def cancel_dispatch(self) -> None:
        self._call("cancel", Empty)

    def end_dispatch_of_a_dead_supervisor(self) -> None:
        """The plan dispatcher may still run the dispatch a supervisor that died had asked for;
        nobody waits for its answer, and a plan made meanwhile would find its modules busy, so it is
        cancelled (``cancel_dispatch`` does nothing when no dispatch runs) and its end awaited."""
        before = self.dispatch_outcome.count
        try:
            self.cancel_dispatch()
        except StepFailed as error:
            rospy.logwarn(f"cannot cancel a dispatch left from before the restart: {error}")
            return
        outcome = self.dispatch_outcome.text_after(before, _CANCELLED_DISPATCH_WAIT)
        if outcome:
            rospy.loginfo(f"the dispatch left from before the restart has ended: {outcome}")


def _until_back(
    service: str,
    call: Callable[[], T],
    *,
    lost_is_final: bool,
    on_refusal: Callable[[BaseException], StepFailed],
    wait: float = _SERVICE_RESTART_WAIT,
) -> T:
    """``call()``, asked again while the service's node is gone, up to ``wait`` s.

    A call the node answered with a failure is that failure (``on_refusal``).  With
    ``lost_is_final``, a call whose connection broke after the request went out (the node died
    while serving it) fails at once: its work is lost, and only a request that never reached the
    node is sent again."""
    waiting_since: float | None = None
    while True:
        try:
            answer = call()
        except rospy.ROSInterruptException:
            raise
        except (rospy.ServiceException, rospy.ROSException) as error:
            if ROS_RETRY.classify(error) is not Failure.TRANSIENT:
                raise on_refusal(error) from error
            if lost_is_final and _UNREACHED.classify(error) is not Failure.TRANSIENT:
                raise DispatchLost(
                    f"{service} failed: its node went away during the call ({error}); the next attempt "
                    "plans again from the knowledge base"
                ) from error
            now = time.monotonic()
            if waiting_since is None:
                waiting_since = now
                rospy.logwarn(
                    f"{service} does not answer ({error}); waiting up to {wait:g} s for its node to come "
                    "back before this attempt fails"
                )
            elif now - waiting_since > wait:
                raise StepFailed(f"{service} did not come back within {wait:g} s: {error}") from error
            if rospy.is_shutdown():
                raise StepFailed(f"{service}: the supervisor is shutting down") from error
            time.sleep(_RETRY_PAUSE)
            continue
        if waiting_since is not None:
            rospy.loginfo(f"{service} answers again after {time.monotonic() - waiting_since:.1f} s")
        return answer


class Supervisor:
    def __init__(self):
        self.pipeline = ServicePipeline()
        self.max_attempts = int(param("max_attempts", 10))
        self.same_failure_limit = int(param("same_failure_limit", DEFAULT_SAME_FAILURE_LIMIT))
        if self.same_failure_limit < 0:
            rospy.logwarn(
                f"~same_failure_limit is {self.same_failure_limit}: use 0 (every failure is retried) or "
                f"the number of identical failures in a row; {DEFAULT_SAME_FAILURE_LIMIT} is used"
            )
            self.same_failure_limit = DEFAULT_SAME_FAILURE_LIMIT
        self.kb = KnowledgeBaseClient(str(param("knowledge_base", KNOWLEDGE_BASE_NODE)))
        self.result_publisher = rospy.Publisher(private_name("result"), String, queue_size=1, latch=True)
        self.attempts_publisher = rospy.Publisher(private_name("attempts"), String, queue_size=10, latch=True)
        self.state_path = str(param("state_path", "")).strip()
        self.launch_id = str(param("launch_id", ""))
        self._runs = threading.Condition()
        self._active = False
        self._last_result: SupervisionResult | None = None
        self._current: Supervision | None = None
        rospy.Service(private_name("supervise"), DispatchService, self._supervise_service)
        rospy.Service(private_name("request_replan"), RequestReplan, self._request_replan_service)

    def run(self, resume: SupervisorState | None = None) -> SupervisionResult | None:
        """One supervised run (with ``resume``: the rest of the saved one); None if one is already
        going on."""
        with self._runs:
            if self._active:
                return None
            self._active = True
        result: SupervisionResult | None = None
        try:
            self.pipeline.wait()
            repeated = RepeatedFailures(ModuleLocks(KnowledgeBaseModules(self.kb)), self.same_failure_limit)
            if resume is not None:
                repeated.recall(resume.out_of_service, resume.removed_locks)
                self.pipeline.end_dispatch_of_a_dead_supervisor()
            self._current = Supervision(
                self.pipeline,
                self.max_attempts,
                self._attempt_line,
                rospy.is_shutdown,
                repeated,
                on_progress=lambda progress: self._save(True, progress, repeated),
                goals_hold=self._goals_hold,
            )
            result = self._current.run(resume.progress if resume is not None else None)
            self._save(
                False, RunProgress(result.attempts, result.failures, result.learned, ""), repeated, result
            )
        finally:
            self._current = None
            with self._runs:
                self._active = False
                self._last_result = result
                self._runs.notify_all()
        (rospy.loginfo if result.goal_achieved else rospy.logerr)(result.describe())
        self.result_publisher.publish(String(result.to_json()))
        return result

    def outcome_of_the_current_run(self) -> SupervisionResult | None:
        """Waits for the run going on to end; its result (None: it ended without one)."""
        with self._runs:
            self._runs.wait_for(lambda: not self._active or rospy.is_shutdown())
            return self._last_result

    def saved_run(self) -> SupervisorState | None:
        """The run this launch's supervisor was in when it died, to go on with; None otherwise."""
        if not self.state_path:
            return None
        try:
            state = read_state(self.state_path)
        except StateFileError as error:
            rospy.logerr(f"{error}; ignored: no saved run is resumed")
            return None
        if state is None:
            return None
        if not self.launch_id or state.launch_id != self.launch_id:
            if state.running:
                rospy.loginfo(
                    f"{self.state_path}: the run saved there was begun by an earlier launch; it is not "
                    "resumed (call ~supervise to start a run)"
                )
            return None
        if not state.running:
            if state.result is not None:
                # the run ended before the restart: a client that lost the latched result gets it again
                self.result_publisher.publish(String(json.dumps(state.result)))
            return None
        return state

    def _save(
        self,
        running: bool,
        progress: RunProgress,
        repeated: RepeatedFailures,
        result: SupervisionResult | None = None,
    ) -> None:
        if not self.state_path:
            return
        state = SupervisorState(
            self.launch_id,
            running,
            progress,
            repeated.out_of_service,
            repeated.removed_locks,
            None if result is None else json.loads(result.to_json()),
        )
        try:
            write_state(self.state_path, state)
        except StateFileError as error:
            rospy.logerr(f"{error}; a restarted supervisor would not find this run")

    def _goals_hold(self) -> bool:
        try:
            goals = self.kb.goals()
            return bool(goals) and all(self.kb.query(goals))
        except KnowledgeBaseError as error:
            rospy.logwarn(f"cannot tell whether the goals hold: {error}; planning again")
            return False

    def _attempt_line(self, line: str) -> None:
        rospy.loginfo(line)
        self.attempts_publisher.publish(String(line))

    def _supervise_service(self, _request) -> DispatchServiceResponse:
        try:
            result = self.run()
        except rospy.ROSException as error:
            fail_service(f"supervise: {error}")
        if result is None:
            rospy.loginfo("supervise: a run is going on already; this call answers its outcome")
            result = self.outcome_of_the_current_run()
        if result is None:
            fail_service("supervise: the run going on ended without a result")
        return DispatchServiceResponse(success=result.goal_achieved, goal_achieved=result.goal_achieved)

    def _request_replan_service(self, request) -> RequestReplanResponse:
        current = self._current
        if current is None:
            accepted, message = False, "no supervised run is going on: there is nothing to replan"
        else:
            accepted, message = current.request_replan(request.reason)
        (rospy.loginfo if accepted else rospy.logwarn)(
            f"replan requested ({request.reason.strip() or 'no reason given'}): {message}"
        )
        return RequestReplanResponse(accepted=accepted, message=message)


def main() -> None:
    rospy.init_node("rosplan_plan_supervisor")
    supervisor = Supervisor()
    saved = supervisor.saved_run()
    if saved is not None:
        # in a thread of its own: a client asking ~supervise meanwhile joins this run
        threading.Thread(target=_run_logged, args=(supervisor, saved), daemon=True).start()
    elif bool(param("autostart", True)):
        _run_logged(supervisor, None)
    rospy.spin()


def _run_logged(supervisor: Supervisor, saved: SupervisorState | None) -> None:
    try:
        supervisor.run(saved)
    except rospy.ROSException as error:
        rospy.logerr(f"supervisor: {error}")
