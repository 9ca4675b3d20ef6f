"""The two-robot coffee demo's settings, passed from ``demo.launch robots:=2`` to the system launch.

``~robots`` (1: the one-robot demo; 2: plps_fleet/, fleet_world.launch), ``~stall_robot1`` (how
many first requests robot1's cup detector stalls: a seeded module timeout that robot2 recovers) and
``~robot_modules`` (false: the robots' modules and dispatchers are started elsewhere, e.g. on the
robots' own computers, and the demo waits for them).
"""

from __future__ import annotations

import rospy

SUPPORTED_ROBOTS = (1, 2)


def fleet_arguments() -> list[str]:
    """The demo_system.launch arguments of the fleet demo (none for the one-robot demo)."""
    robots = int(rospy.get_param("~robots", 1))
    if robots not in SUPPORTED_ROBOTS:
        raise SystemExit(
            f"plp_demo: robots:={robots}: the demo's building holds 1 or 2 robots "
            "(bench/fleet_bench.py plans for 4)"
        )
    if robots == 1:
        return []
    return [
        f"robots:={robots}",
        f"stall_robot1:={int(rospy.get_param('~stall_robot1', 0))}",
        f"robot_modules:={str(bool(rospy.get_param('~robot_modules', True))).lower()}",
    ]


def fleet_robots() -> list[str]:
    """The robots' PDDL objects and namespaces (none for the one-robot demo)."""
    robots = int(rospy.get_param("~robots", 1))
    return [f"robot{number}" for number in range(1, robots + 1)] if robots > 1 else []
