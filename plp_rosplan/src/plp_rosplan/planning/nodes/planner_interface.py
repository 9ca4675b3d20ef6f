"""``rosplan_planner_interface``: runs the planner on the problem (ROSPlan's ``popf_planner_interface``).

The default planner is the embedded one (``planning.portfolio``: Fast Downward, tamer, aries, ENHSP
chosen from the problem's features; no binary to install), the same code as ``rosrun plp_rosplan
plan``; a ``planner_command`` with ``DOMAIN`` and ``PROBLEM`` runs any external planner whose output
is in POPF or FF format.
Beyond ROSPlan: ``~planner_timeout`` bounds every run, and ``~planning_outcome`` (latched String)
says what the last run gave: a plan, no plan, a timeout, a crash or a rejected input.  For a problem
with a metric (PLP-compiled domains minimise ``total-cost``) the embedded planner returns the
cheapest plan it finds, once no cheaper one came within ``~planner_quiet_window`` seconds (0.5).
Unlike ROSPlan, a request's (or goal's) ``planner_command`` runs only when it is ``embedded``, this
node's ``~planner_command`` or a ``common/bin`` wrapper, unless ``~allow_request_planner_commands``.
"""

from __future__ import annotations

import os
import threading

import actionlib
import rospkg
import rospy
from rosplan_dispatch_msgs.msg import PlanAction as PlanActionMsg
from rosplan_dispatch_msgs.msg import PlanResult
from rosplan_dispatch_msgs.srv import PlanningService, PlanningServiceResponse
from std_msgs.msg import String
from std_srvs.srv import Empty, EmptyResponse

from plp_rosplan.planner.backends import (
    DEFAULT_QUIET_WINDOW,
    EMBEDDED,
    Planners,
    PlanningRequest,
    PlanningResult,
    with_trailing_slash,
)
from plp_rosplan.planner.binary_commands import ALLOW_REQUEST_COMMANDS, RequestCommandPolicy, wrapper_call
from plp_rosplan.planning.inbox import Inbox
from plp_rosplan.ros_node_support import fail_service, param, private_name

# ROSPlan's values when the parameters are unset (except the planner: embedded instead of POPF).
DEFAULTS = {
    "domain_path": "common/domain.pddl",
    "problem_path": "common/problem.pddl",
    "data_path": "common/",
    "planner_command": EMBEDDED,
}
DEFAULT_TIMEOUT = 60.0
PROBLEM_WAIT = 5.0  # s a planning request waits for the first problem instance to arrive


class PlannerInterface:
    def __init__(self):
        self.planners = Planners()
        self.wrapper_folders = wrapper_folders()
        command = str(param("planner_command", EMBEDDED))
        if command.strip() in ("", EMBEDDED) or wrapper_call(command, "", "", self.wrapper_folders):
            self.planners.embedded.start()
        # A flag that is not exactly true (a typo, a string) keeps requests' commands refused.
        allow_any = param(ALLOW_REQUEST_COMMANDS, False) is True
        self.request_policy = RequestCommandPolicy(command, self.wrapper_folders, allow_any)
        if allow_any:
            rospy.logwarn(
                f"~{ALLOW_REQUEST_COMMANDS} is true: a planning_server_params request or start_planning "
                "goal may run any planner_command through the shell"
            )
        self._lock = threading.Lock()
        self._problem: Inbox[str] = Inbox()
        problem_topic = private_name(param("problem_topic", "problem_instance"))
        rospy.Subscriber(problem_topic, String, self._problem_callback, queue_size=1)
        self._problem_topic = problem_topic
        self.plan_publisher = rospy.Publisher(
            private_name(param("planner_topic", "planner_output")), String, queue_size=1, latch=True
        )
        self.outcome_publisher = rospy.Publisher(
            private_name("planning_outcome"), String, queue_size=1, latch=True
        )
        rospy.Service(private_name("planning_server"), Empty, self._plan_with_params)
        rospy.Service(private_name("planning_server_params"), PlanningService, self._plan_with_request)
        self.action_server = actionlib.SimpleActionServer(
            private_name("start_planning"), PlanActionMsg, self._plan_action, auto_start=False
        )
        self.action_server.start()
        rospy.on_shutdown(self.planners.close)

    def _problem_callback(self, message: String) -> None:
        self._problem.put(message.data)

    def _plan_with_params(self, _request) -> EmptyResponse:
        found = self.plan(
            **{key: str(param(key, default)) for key, default in DEFAULTS.items()},
            use_problem_topic=bool(param("use_problem_topic", False)),
        )
        if not found:
            fail_service("planning_server: no plan (see the log line above and ~planning_outcome)")
        return EmptyResponse()

    def _plan_with_request(self, request) -> PlanningServiceResponse:
        return PlanningServiceResponse(plan_found=self._plan_requested(request))

    def _plan_action(self, goal) -> None:
        found = self._plan_requested(goal)
        if found:
            self.action_server.set_succeeded(PlanResult())
        else:
            self.action_server.set_aborted(PlanResult())

    def _plan_requested(self, request) -> bool:
        """A service request or action goal: its command is checked first, since it came from outside."""
        refusal = self.request_policy.refusal(request.planner_command)
        if refusal is not None:
            return self._report_refusal(refusal)
        return self.plan(
            request.domain_path,
            request.problem_path,
            request.data_path,
            request.planner_command,
            request.use_problem_topic,
        )

    def plan(
        self,
        domain_path: str,
        problem_path: str,
        data_path: str,
        planner_command: str,
        use_problem_topic: bool,
    ) -> bool:
        with self._lock:
            if use_problem_topic:
                problem_text = self._problem.latest(PROBLEM_WAIT)
                if problem_text is None:
                    return self._report_refusal(
                        f"use_problem_topic is set but no problem was received on "
                        f"{self._problem_topic} within {PROBLEM_WAIT:g} s: call the "
                        "problem interface first"
                    )
                try:
                    os.makedirs(os.path.dirname(os.path.abspath(problem_path)), exist_ok=True)
                    with open(problem_path, "w") as problem_file:
                        problem_file.write(problem_text)
                except OSError as error:
                    return self._report_refusal(
                        f"cannot write the received problem to '{problem_path}': {error}"
                    )
            timeout = float(param("planner_timeout", DEFAULT_TIMEOUT))
            wrapper = wrapper_call(planner_command, domain_path, problem_path, self.wrapper_folders)
            if wrapper is not None:  # ROSPlan's common/bin/popf: the warm worker answers at once
                rospy.loginfo(wrapper.note())
                planner_command = EMBEDDED
                domain_path, problem_path = wrapper.domain_path, wrapper.problem_path
                timeout = min(timeout, wrapper.time_limit or timeout)
            request = PlanningRequest(
                domain_path,
                problem_path,
                with_trailing_slash(data_path),
                planner_command,
                timeout,
                float(param("planner_quiet_window", DEFAULT_QUIET_WINDOW)),
            )
            result = self.planners.plan(request)
            self._report(result)
            if result.found:
                self.plan_publisher.publish(String(result.plan))
            return result.found

    def _report(self, result: PlanningResult) -> None:
        line = result.describe()
        for warning in result.warnings:
            rospy.logwarn(f"{result.planner}: {warning}")
        (rospy.loginfo if result.found else rospy.logerr)(line)
        self.outcome_publisher.publish(String(line))

    def _report_refusal(self, reason: str) -> bool:
        rospy.logerr(reason)
        self.outcome_publisher.publish(String(reason))
        return False


def wrapper_folders() -> tuple[str, ...]:
    """rosplan_planning_system's ``common/bin``, where ``$(find rosplan_planning_system)`` finds it."""
    try:
        return (os.path.join(rospkg.RosPack().get_path("rosplan_planning_system"), "common", "bin"),)
    except rospkg.ResourceNotFound:
        return ()


def main() -> None:
    rospy.init_node("rosplan_planner_interface")
    PlannerInterface()
    rospy.loginfo("planner interface ready")
    rospy.spin()
