"""The simulated robot's module nodes, each alone (``sim_grasp``, ...) or all in one (``sim_modules``).

On a robot each module is a node of its own, and ``rosrun plp_rosplan sim_grasp`` runs it so.  The
demo starts them together in ``sim_modules`` (``sim_world.launch one_process:=true``): one node
starts and registers with the master once, where ten would each, and on a small computer what the
robot's start costs delays its planning system's.  A module's private parameters keep its own
node's name either way (``/sim_grasp/slip_probability``), so tests and launch files set them alike.
"""

from __future__ import annotations

import sys
from collections.abc import Callable

import rospy

from plp_rosplan.mock.arm_nodes import start_cup_stabiliser, start_grasp, start_place, start_press_button
from plp_rosplan.mock.detector_nodes import DoorDetectorNode, start_button_detector, start_cup_detector
from plp_rosplan.mock.door_pass_node import DoorPassNode
from plp_rosplan.mock.localiser_node import LocaliserNode
from plp_rosplan.mock.navigation_node import NavigationNode
from plp_rosplan.mock.ros_io import ModuleParams

# In start order: the arm's modules wait for sim_world's gripper services, so they come last.
MODULES: dict[str, Callable[[ModuleParams], object]] = {
    "sim_localiser": LocaliserNode,
    "sim_navigation": NavigationNode,
    "sim_door_pass": DoorPassNode,
    "sim_cup_detector": start_cup_detector,
    "sim_button_detector": start_button_detector,
    "sim_door_detector": DoorDetectorNode,
    "sim_cup_stabiliser": start_cup_stabiliser,
    "sim_grasp": start_grasp,
    "sim_place": start_place,
    "sim_press_button": start_press_button,
}


def run_alone(node: str) -> None:
    rospy.init_node(node)
    MODULES[node](ModuleParams())
    rospy.spin()


def run_together() -> None:
    """``sim_modules [NAME...]``: the named modules (default all) in this one node; ``~running``
    lists them once every one serves."""
    rospy.init_node("sim_modules")
    names = rospy.myargv(sys.argv)[1:] or list(MODULES)
    unknown = [name for name in names if name not in MODULES]
    if unknown:
        rospy.logfatal(
            f"sim_modules: no simulated module {', '.join(unknown)} (modules: {', '.join(MODULES)})"
        )
        sys.exit(2)
    started = sorted(names, key=list(MODULES).index)
    for name in started:
        MODULES[name](ModuleParams(name))
    rospy.set_param("~running", started)  # what a launcher waits for: every module serves
    rospy.loginfo(f"sim_modules: running {', '.join(started)}")
    rospy.spin()
