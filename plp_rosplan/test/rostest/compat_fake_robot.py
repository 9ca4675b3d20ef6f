#!/usr/bin/env python3
"""The robot behind the Python action interface test: a move_base server that says which waypoint a
goal reached, the two gripper services, the sensor of wp2's door (open) and the lights service (on at
wp1 and wp2)."""

import actionlib
import rospy
from move_base_msgs.msg import MoveBaseAction, MoveBaseResult
from std_msgs.msg import Bool, String
from std_srvs.srv import Trigger, TriggerResponse


def main():
    rospy.init_node("compat_fake_robot")
    waypoints = rospy.get_param("/compat_test/waypoints")
    arrived = rospy.Publisher("/compat_test/arrived", String, queue_size=10, latch=True)
    door = rospy.Publisher("/compat_test/door_wp2", Bool, queue_size=1, latch=True)

    def drive(goal):
        position = goal.target_pose.pose.position
        reached = [name for name, (x, y) in waypoints.items() if (x, y) == (position.x, position.y)]
        rospy.sleep(0.2)
        if reached and goal.target_pose.header.frame_id == "map":
            arrived.publish(String(reached[0]))
            server.set_succeeded(MoveBaseResult())
        else:
            server.set_aborted(MoveBaseResult(), f"no waypoint at ({position.x}, {position.y})")

    server = actionlib.SimpleActionServer("/compat_test/move_base", MoveBaseAction, drive, auto_start=False)
    server.start()
    rospy.Service("/compat_test/pick", Trigger, lambda _: TriggerResponse(False, "too rough for a letter"))
    rospy.Service("/compat_test/pick_gently", Trigger, lambda _: TriggerResponse(True, "picked"))
    rospy.Service("/compat_test/lights", Trigger, lambda _: TriggerResponse(True, "wp1 wp2"))
    door.publish(Bool(True))
    rospy.spin()


if __name__ == "__main__":
    main()
