#!/usr/bin/env python3
"""Go-to-point action server, as a robotics course would have it.

The robot turns towards the goal, drives straight to it and turns to the goal heading, with a
bounded linear and angular speed. There is no simulator here: the node integrates its own
velocity commands into the robot's pose and publishes that pose on /odom at ~rate, as
odometry would.

Action /go_to_point (go_to_point_server/GoToPoint): goal x, y, theta; feedback stat and
actual_pose; result ok. Parameters: ~max_speed (m/s), ~max_turn (rad/s), ~rate (Hz).
"""

import math

import actionlib
import rospy
from geometry_msgs.msg import Pose
from go_to_point_server.msg import GoToPointAction, GoToPointFeedback, GoToPointResult
from nav_msgs.msg import Odometry

POSITION_TOLERANCE = 0.05
YAW_TOLERANCE = 0.05


def normalize(angle):
    return math.atan2(math.sin(angle), math.cos(angle))


class Robot:
    def __init__(self, rate):
        self.x = rospy.get_param("~start_x", 0.0)
        self.y = rospy.get_param("~start_y", 0.0)
        self.yaw = 0.0
        self.linear = self.angular = 0.0
        self.odom = rospy.Publisher("/odom", Odometry, queue_size=10)
        rospy.Timer(rospy.Duration(1.0 / rate), self.publish_odom)

    def move(self, linear, angular, dt):
        self.linear, self.angular = linear, angular
        self.yaw = normalize(self.yaw + angular * dt)
        self.x += linear * math.cos(self.yaw) * dt
        self.y += linear * math.sin(self.yaw) * dt

    def publish_odom(self, _event):
        msg = Odometry()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = "odom"
        msg.pose.pose = self.pose()
        msg.twist.twist.linear.x = self.linear
        msg.twist.twist.angular.z = self.angular
        self.odom.publish(msg)

    def pose(self):
        pose = Pose()
        pose.position.x = self.x
        pose.position.y = self.y
        pose.orientation.z = math.sin(self.yaw / 2)
        pose.orientation.w = math.cos(self.yaw / 2)
        return pose


class GoToPoint:
    def __init__(self):
        self.max_speed = rospy.get_param("~max_speed", 0.5)
        self.max_turn = rospy.get_param("~max_turn", 1.5)
        self.rate = rospy.get_param("~rate", 20.0)
        self.robot = Robot(self.rate)
        self.server = actionlib.SimpleActionServer(
            "/go_to_point", GoToPointAction, execute_cb=self.execute, auto_start=False
        )
        self.server.start()

    def turn_towards(self, yaw):
        error = normalize(yaw - self.robot.yaw)
        if abs(error) < YAW_TOLERANCE:
            return True
        turn = max(-self.max_turn, min(self.max_turn, 2.0 * error))
        self.robot.move(0.0, turn, 1.0 / self.rate)
        return False

    def execute(self, goal):
        rospy.loginfo("go_to_point: going to (%.2f, %.2f, %.2f)", goal.x, goal.y, goal.theta)
        rate = rospy.Rate(self.rate)
        state = "fix yaw"
        while not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                rospy.loginfo("go_to_point: preempted")
                self.robot.move(0.0, 0.0, 0.0)
                self.server.set_preempted()
                return
            dx, dy = goal.x - self.robot.x, goal.y - self.robot.y
            distance = math.hypot(dx, dy)
            if state == "fix yaw":
                if distance < POSITION_TOLERANCE or self.turn_towards(math.atan2(dy, dx)):
                    state = "go straight"
            elif state == "go straight":
                if distance < POSITION_TOLERANCE:
                    state = "fix final yaw"
                else:
                    heading = normalize(math.atan2(dy, dx) - self.robot.yaw)
                    speed = min(self.max_speed, distance * self.rate)
                    self.robot.move(speed, max(-self.max_turn, min(self.max_turn, heading)), 1.0 / self.rate)
            elif state == "fix final yaw" and self.turn_towards(goal.theta):
                break
            feedback = GoToPointFeedback(stat=state, actual_pose=self.robot.pose())
            self.server.publish_feedback(feedback)
            rate.sleep()
        self.robot.move(0.0, 0.0, 0.0)
        self.server.set_succeeded(GoToPointResult(ok=True))
        rospy.loginfo("go_to_point: reached (%.2f, %.2f)", self.robot.x, self.robot.y)


if __name__ == "__main__":
    rospy.init_node("go_to_point")
    GoToPoint()
    rospy.spin()
