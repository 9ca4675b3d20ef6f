"""sim_fleet_world: sim_world for several robots in one building (mock.fleet_world).

Parameter ``~robots`` ("robot1:lab robot2:kitchen": each robot and its start room) and /building;
``~state_file`` (default empty): each robot's world is saved to and taken up from this file's name
with the robot's prefixed (``robot1_STATE.json``), as sim_world does.
Each robot gets sim_world's topics and services under its namespace (/robot1/odom,
/robot1/cmd_vel, /robot1/gripper/object_detected, /robot1/door_states, /robot1/sim_world/objects,
/robot1/sim_world/close_gripper, ...), so one robot's module nodes, started in that namespace,
find their world as the one-robot modules find sim_world.
"""

from __future__ import annotations

import threading
from pathlib import Path

import rospy

from plp_rosplan.mock.fleet_world import fleet_worlds, parse_robots
from plp_rosplan.mock.ros_io import building_parameter
from plp_rosplan.mock.world_node import WorldNode


def main() -> None:
    rospy.init_node("sim_fleet_world")
    try:
        robots = parse_robots(str(rospy.get_param("~robots", "robot1:lab robot2:kitchen")))
        worlds = fleet_worlds(building_parameter(), robots)
    except ValueError as error:
        rospy.logfatal(f"sim_fleet_world: ~robots: {error}")
        raise SystemExit(1) from None
    lock = threading.Lock()
    given = str(rospy.get_param("~state_file", ""))
    for name, world in worlds.items():
        state = str(Path(given).with_name(f"{name}_{Path(given).name}")) if given else ""
        WorldNode(world, f"/{name}", lock, state)  # its timer and callbacks keep it alive
    rospy.loginfo("sim_fleet_world: %s", ", ".join(f"{n} in {r}" for n, r in robots.items()))
    rospy.spin()
