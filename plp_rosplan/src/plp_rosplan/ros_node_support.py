"""What every rospy node of the package shares: ROSPlan's private naming, parameters, failing a
service call, and the names of the ROSPlan pipeline's topics and services that nodes outside it
(PLP dispatchers, the monitor, the demo) use by default; waiting for services at start-up.

ROSPlan's C++ nodes create their node handle as ``NodeHandle("~")``, so every relative name they
use, and every relative name given to them as a parameter value, resolves under the node;
:func:`private_name` does the same for a rospy node.  The knowledge base's names are in
:mod:`plp_rosplan.kb.kb_services`.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterable
from typing import Any, NoReturn

import rosgraph
import rospy

# The plan dispatcher's topics, as the launch files name the dispatcher: where actions go out and
# their feedback comes back.
ACTION_DISPATCH_TOPIC = "/rosplan_plan_dispatcher/action_dispatch"
ACTION_FEEDBACK_TOPIC = "/rosplan_plan_dispatcher/action_feedback"
# The plan the parsing interface publishes.
PLAN_TOPIC = "/rosplan_parsing_interface/complete_plan"
# The plan supervisor node, and its service that asks for a new plan.
PLAN_SUPERVISOR = "/rosplan_plan_supervisor"
# The planner interface as ROSPlan's launch files name it; it publishes ~planning_outcome.
PLANNER_INTERFACE = "/rosplan_planner_interface"
REQUEST_REPLAN_SERVICE = PLAN_SUPERVISOR + "/request_replan"


def private_name(name: str) -> str:
    """A relative name resolved under the node, as a C++ ``NodeHandle("~")`` does; absolute ones stay."""
    return name if name.startswith("/") else str(rospy.resolve_name("~" + name))


def param(name: str, default: Any) -> Any:
    """The node's private parameter ``~name``, or ``default`` when it is not set."""
    return rospy.get_param("~" + name, default)


def required_param(name: str, meaning: str) -> Any:
    """The node's private parameter ``~name``; without it the node cannot start, so it logs what
    the parameter is for and exits with status 1."""
    if not rospy.has_param("~" + name):
        rospy.logfatal(f"{rospy.get_name()}: the parameter ~{name} is required: {meaning}")
        sys.exit(1)
    return rospy.get_param("~" + name)


def fail_service(message: str) -> NoReturn:
    """Makes a rospy service handler fail the call (ROSPlan's "return false"), after logging why."""
    rospy.logerr(message)
    raise rospy.ServiceException(message)


# How often :func:`wait_for_services` asks the master.  rospy.wait_for_service asks every 0.3 s, and
# at start-up such waits follow one another: the first plan waited for them, not for the nodes.
SERVICE_POLL = 0.02


def wait_for_services(names: Iterable[str], timeout: float) -> None:
    """Wait until the master knows every service of ``names``; a rospy.ROSException naming those it
    does not know after ``timeout`` s (or at shutdown)."""
    master = rosgraph.Master(rospy.get_name())
    waiting = [rospy.resolve_name(name) for name in names]
    deadline = time.monotonic() + timeout
    while True:
        waiting = [name for name in waiting if not _registered(master, name)]
        if not waiting:
            return
        if time.monotonic() > deadline or rospy.is_shutdown():
            raise rospy.ROSException(
                f"timeout after {timeout:g} s waiting for the services {', '.join(waiting)}"
            )
        time.sleep(SERVICE_POLL)


def _registered(master: rosgraph.Master, service: str) -> bool:
    try:
        master.lookupService(service)
    except (rosgraph.MasterException, OSError):
        return False  # not registered yet, or the master is not up yet
    return True
