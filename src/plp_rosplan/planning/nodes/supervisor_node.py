"""``rosplan_plan_supervisor``: replans through the four ROSPlan services until the goals hold.

It is a client of the standard services only, so it also drives an original ROSPlan system.  When the
interfaces are this package's, the reasons of failures come from their latched ``planning_outcome``
and ``dispatch_outcome`` topics.

Parameters: ``~max_attempts`` (10), ``~autostart`` (true: run once at start-up), the node names of
the four interfaces (``~problem_interface``, ``~planner_interface``, ``~parsing_interface``,
``~plan_dispatcher``, ROSPlan's defaults).  Services: ``~supervise`` (DispatchService) runs the loop
on demand; ``~request_replan`` (plp_rosplan/RequestReplan) cancels the running dispatch
(``/<plan_dispatcher>/cancel_dispatch``) and plans again, the next attempt saying the given reason.
Latched topics: ``~attempts`` (String) one line per attempt, ``~result`` (String) how the last run
ended, as JSON ``{"goal_achieved", "attempts", "failures", "description"}``.
"""

from __future__ import annotations

import threading

import rospy
from rosplan_dispatch_msgs.srv import DispatchService, DispatchServiceResponse
from std_msgs.msg import String
from std_srvs.srv import Empty

from plp_rosplan.planning.supervisor import DispatchOutcome, StepFailed, Supervision, SupervisionResult
from plp_rosplan.ros_node_support import fail_service, param, private_name, wait_for_services
from plp_rosplan.srv import RequestReplan, RequestReplanResponse

_SERVICE_WAIT = 30.0
_OUTCOME_WAIT = 1.0  # seconds for a latched outcome message to follow its service answer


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

    def text_after(self, count: int) -> str:
        with self._condition:
            self._condition.wait_for(lambda: self._count > count, _OUTCOME_WAIT)
            return self._text if self._count > count else ""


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

    def wait(self) -> None:
        wait_for_services(self.services.values(), _SERVICE_WAIT)

    def _call(self, step: str, service_type, listener: OutcomeListener | None = None):
        before = listener.count if listener else 0
        try:
            return rospy.ServiceProxy(self.services[step], service_type)()
        except (rospy.ServiceException, rospy.ROSException) as error:
            reason = (listener.text_after(before) if listener else "") or str(error)
            raise StepFailed(f"{self.services[step]} failed: {reason}") from error

    def generate_problem(self) -> None:
        self._call("problem", Empty)

    def plan(self) -> None:
        self._call("plan", Empty, self.planning_outcome)

    def parse(self) -> None:
        self._call("parse", Empty)

    def dispatch(self) -> DispatchOutcome:
        before = self.dispatch_outcome.count
        answer = self._call("dispatch", DispatchService)
        reason = "" if answer.success else self.dispatch_outcome.text_after(before)
        return DispatchOutcome(answer.success, answer.goal_achieved, reason)

    def cancel_dispatch(self) -> None:
        self._call("cancel", Empty)


class Supervisor:
    def __init__(self):
        self.pipeline = ServicePipeline()
        self.max_attempts = int(param("max_attempts", 10))
        self.result_publisher = rospy.Publisher(private_name("result"), String, queue_size=1, latch=True)
        self.attempts_publisher = rospy.Publisher(private_name("attempts"), String, queue_size=10, latch=True)
        self._running = threading.Lock()
        self._current: Supervision | None = None
        rospy.Service(private_name("supervise"), DispatchService, self._supervise_service)
        rospy.Service(private_name("request_replan"), RequestReplan, self._request_replan_service)

    def run(self) -> SupervisionResult | None:
        """One supervised run; None if one is already going on."""
        if not self._running.acquire(blocking=False):
            return None
        try:
            self.pipeline.wait()
            self._current = Supervision(
                self.pipeline, self.max_attempts, self._attempt_line, rospy.is_shutdown
            )
            result = self._current.run()
        finally:
            self._current = None
            self._running.release()
        (rospy.loginfo if result.goal_achieved else rospy.logerr)(result.describe())
        self.result_publisher.publish(String(result.to_json()))
        return result

    def _attempt_line(self, line: str) -> None:
        rospy.loginfo(line)
        self.attempts_publisher.publish(String(line))

    def _supervise_service(self, _request) -> DispatchServiceResponse:
        try:
            result = self.run()
        except rospy.ROSException as error:
            fail_service(f"supervise: {error}")
        if result is None:
            fail_service("supervise: the supervisor is already running")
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
    if bool(param("autostart", True)):
        try:
            supervisor.run()
        except rospy.ROSException as error:
            rospy.logerr(f"supervisor: {error}")
    rospy.spin()
