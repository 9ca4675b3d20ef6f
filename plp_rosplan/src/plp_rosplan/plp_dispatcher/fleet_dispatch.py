"""One dispatcher per robot for a per-robot PLP (no rospy).

A generated dispatcher of a PLP with a robot parameter (:mod:`plp_rosplan.plp.robot_scope`) runs
once per robot, with the node's ``~robot`` parameter set to the robot's PDDL object.  It drives that
robot's modules: its glue is the PLP's glue with every ``${robot}`` template and the namespace
resolved (:func:`robot_glue`), and of the PLP's dispatched actions it takes those whose robot
argument is its robot (:func:`serves`); the other robots' dispatchers take the others.  So two
robots run the same module at once, each dispatcher keeps the one-run-at-a-time rule of its own
module, and a robot's dispatchers can run on the robot's computer next to its modules.

A module that times out is taken out of service: before the failure is reported, the dispatcher
removes its robot's ``(idle_<plp> robot)`` fact (which undoing the at-start effects has just given
back), so the replan gives the work to another robot if the plan allows.  A late answer of the
module that says it succeeded writes the action's at-end effects, and with them the idle fact:
the module is in service again.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

from plp_rosplan.compiler import naming
from plp_rosplan.kb.items import REMOVE_KNOWLEDGE, fact
from plp_rosplan.plans.action_effects import FactUpdate
from plp_rosplan.plans.plan_model import CANCEL_ACTION, FAILURE_MODE, FeedbackStatus, PlanAction
from plp_rosplan.plp.glue import Glue
from plp_rosplan.plp.plp_model import PLP
from plp_rosplan.plp.robot_scope import dispatched_robot, for_robot, is_templated, robot_parameter
from plp_rosplan.plp_dispatcher.kb_facts import KnowledgeBase, KnowledgeBaseError
from plp_rosplan.plp_dispatcher.runtime import PlannerPort

TIMEOUT_MODE = "timeout"


class RobotSettingError(ValueError):
    """A per-robot PLP's dispatcher started without its robot."""


def robot_glue(plp: PLP, glue: Glue | None, robot: str) -> Glue | None:
    """The glue of ``robot``'s module (``glue`` itself for a PLP whose glue names no robot)."""
    if glue is None or not is_templated(glue):
        return glue
    if not robot:
        parameter = robot_parameter(plp)
        name = parameter.name if parameter is not None else "robot"
        raise RobotSettingError(
            f"{glue.source or plp.name}: the channels of {plp.name} are per robot (${{{name}}}): run "
            "one dispatcher per robot with its ~robot parameter set to the robot's object, e.g. "
            "robot1 (the generated dispatchers.launch takes it as the robot argument)"
        )
    return for_robot(glue, robot)


def serves(plp: PLP, action_name: str, pddl_keys: Mapping[str, str], robot: str, action: PlanAction) -> bool:
    """Whether the dispatcher of ``robot`` ("": of every robot) handles ``action``.  Cancels and
    the other interfaces' actions always reach the runtime (they tell how far the plan is)."""
    if not robot or action.name == CANCEL_ACTION or action.name != action_name:
        return True
    return dispatched_robot(plp, dict(pddl_keys), action.bindings) == robot


class OutOfServiceOnTimeout:
    """A planner port that takes a timed-out module of its robot out of service before it reports
    the failure (so the replan that the failure causes already knows)."""

    def __init__(
        self, planner: PlannerPort, kb: KnowledgeBase, plp: PLP, robot: str, warn: Callable[[str], None]
    ):
        self.planner, self.kb, self.plp, self.robot, self.warn = planner, kb, plp, robot, warn

    def feedback(self, action: PlanAction, status: int, information: Sequence[tuple[str, str]]) -> None:
        if status == FeedbackStatus.FAILED and dict(information).get(FAILURE_MODE) == TIMEOUT_MODE:
            self._out_of_service(action)
        self.planner.feedback(action, status, information)

    def request_replan(self, reason: str) -> tuple[bool, str]:
        return self.planner.request_replan(reason)

    def _out_of_service(self, action: PlanAction) -> None:
        lock = naming.idle_module(self.plp.name)
        try:
            labels = self.kb.labels(lock)
            if labels is None or len(labels) != 1:
                return  # the domain has no per-robot lock for this module
            problem = self.kb.update([FactUpdate(REMOVE_KNOWLEDGE, fact(lock, (labels[0], self.robot)))])
        except KnowledgeBaseError as error:
            problem = str(error)
        if problem:
            self.warn(f"{self.plp.name} of {self.robot} timed out but stays in service: {problem}")
        else:
            self.warn(
                f"{self.plp.name} of {self.robot} timed out on action {action.action_id}: out of "
                f"service until it answers (removed ({lock} {self.robot}))"
            )
