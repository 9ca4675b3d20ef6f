"""sim_navigation: a move_base-like navigation server.

Action /move_base (move_base_msgs/MoveBaseAction): drives the base to ``target_pose`` through open
passages (never through doors: those are sim_door_pass's job), reading /odom and commanding
/cmd_vel; feedback ``base_position`` at the control rate.  The goal may be in the map frame or in a
room's frame (``header.frame_id: kitchen`` with an identity pose is the kitchen's waypoint).
Aborts, with the reason as status text, when there is no path, when the way is blocked (chance
~block_probability, default 0.08: the base waits in front of the first opening, then gives up in
the room it started from) or when the base is stuck.
"""

from __future__ import annotations

import actionlib
import rospy
from geometry_msgs.msg import Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseFeedback, MoveBaseResult

from plp_rosplan.mock.driving import Outcome, navigation_run
from plp_rosplan.mock.ros_io import (
    ModuleParams,
    Odom,
    building_parameter,
    pose_msg,
    stamped,
    to_pose2d,
)
from plp_rosplan.mock.world import RobotLimits

CONTROL_RATE = 20.0  # Hz


class NavigationNode:
    def __init__(self, params: ModuleParams) -> None:
        self.building = building_parameter()
        self.limits = RobotLimits()
        self.params = params
        self.rng = params.random("navigation")
        self.odom = Odom()
        self.cmd_vel = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.server = actionlib.SimpleActionServer(
            "move_base", MoveBaseAction, self.execute, auto_start=False
        )
        self.server.start()

    def abort(self, reason: str) -> None:
        self.cmd_vel.publish(Twist())
        rospy.logwarn("sim_navigation: aborted: %s", reason)
        self.server.set_aborted(MoveBaseResult(), reason)

    def execute(self, goal) -> None:
        frame = goal.target_pose.header.frame_id
        target = self.building.in_map_frame(frame, to_pose2d(goal.target_pose.pose))
        if target is None:
            return self.abort(f"unknown goal frame {frame!r}: use {self.building.frame} or a room name")
        start = self.odom.wait_for_pose()
        if start is None:
            return self.abort("no odometry on /odom")
        run = navigation_run(
            self.building,
            start,
            target.point,
            self.limits,
            self.rng,
            self.params.probability("block_probability", 0.08),
        )
        if isinstance(run, str):
            return self.abort(run)
        rospy.loginfo(
            "sim_navigation: going to (%.2f, %.2f) in %s",
            target.x,
            target.y,
            self.building.room_at(target.point),
        )
        rate = rospy.Rate(CONTROL_RATE)
        while not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                self.cmd_vel.publish(Twist())
                self.server.set_preempted(MoveBaseResult(), "goal cancelled")
                return None
            pose = self.odom.pose_since(start)
            step = run.step(pose, rospy.get_time())
            command = Twist()
            command.linear.x, command.angular.z = step.linear, step.angular
            self.cmd_vel.publish(command)
            self.server.publish_feedback(
                MoveBaseFeedback(base_position=stamped(pose_msg(pose.point, pose.yaw), "map"))
            )
            if step.outcome is Outcome.SUCCEEDED:
                self.server.set_succeeded(MoveBaseResult(), "goal reached")
                return None
            if step.outcome is Outcome.FAILED:
                return self.abort(step.reason)
            rate.sleep()
        return None
