#!/usr/bin/env python3
"""Drives the simulated modules directly through their own topics, services and actions (no planning)
along the coffee delivery, with detours through each failure, and checks what the world does.

The steps share one world, so they run in order (test_01 ... test_16).  Chance is switched on and off
per step through the modules' probability parameters, which they read at each request.
"""

import math
import sys
import time
import unittest

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64, String
from std_srvs.srv import Empty, SetBool, Trigger

import rostest
from plp_rosplan.msg import ObjectStates
from plp_rosplan.srv import GraspCup, PlaceCup, PressButton

CUP_ON_COUNTER = (2.2, 5.7, 0.9)
BUTTON = (2.95, 5.2, 1.1)
WAYPOINTS = {"corridor": (4.5, 2.25), "kitchen": (2.2, 4.8), "office": (4.4, 4.5)}
OFFICE = ((3.0, 3.0), (6.0, 6.0))


class Latest:
    """Every message of a topic, in order of arrival."""

    def __init__(self, topic, message_type):
        self.messages = []
        rospy.Subscriber(topic, message_type, self.messages.append, queue_size=100)

    @property
    def last(self):
        return self.messages[-1] if self.messages else None

    def mark(self):
        """A position in the stream: wait(after=mark) looks only at messages that came after it."""
        return len(self.messages)

    def since(self, mark):
        return self.messages[mark:]

    def wait(self, condition=lambda message: True, timeout=10.0, after=None):
        """The first message after ``after`` (default: now) that satisfies ``condition``, or None."""
        start = self.mark() if after is None else after
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            for message in self.since(start):
                if condition(message):
                    return message
            time.sleep(0.05)
        return None


def distance(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def xyz(pose):
    return (pose.position.x, pose.position.y, pose.position.z)


class SimModules(unittest.TestCase):
    observed = {}  # poses a detector gave in one step, used by a later step

    @classmethod
    def setUpClass(cls):
        rospy.init_node("sim_modules_client")
        cls.odom = Latest("/odom", Odometry)
        cls.doors = Latest("/door_states", JointState)
        cls.gripper = Latest("/gripper/object_detected", Bool)
        cls.objects = Latest("/sim_world/objects", ObjectStates)
        cls.amcl = Latest("/amcl_pose", PoseWithCovarianceStamped)
        cls.door_open = Latest("/door_detector/door_open", Bool)
        cls.tilt = Latest("/cup_stabiliser/tilt", Float64)
        cls.pass_result = Latest("/pass_door/result", String)
        cls.cup_pose = Latest("/cup_detector/cup_pose", PoseStamped)
        cls.button_pose = Latest("/button_detector/button_pose", PoseStamped)
        cls.pass_cmd = rospy.Publisher("/pass_door/cmd", String, queue_size=1)
        cls.watch = rospy.Publisher("/door_detector/watch", String, queue_size=1, latch=True)
        for name in (
            "/global_localization",
            "/cup_detector/detect",
            "/button_detector/detect",
            "/arm/grasp_cup",
            "/arm/place_cup",
            "/arm/press_button",
            "/cup_stabiliser/enable",
        ):
            rospy.wait_for_service(name, timeout=30)
        cls.move_base = actionlib.SimpleActionClient("/move_base", MoveBaseAction)
        assert cls.move_base.wait_for_server(rospy.Duration(30)), "no /move_base server"
        cls.localise = rospy.ServiceProxy("/global_localization", Empty)
        cls.detect_cup = rospy.ServiceProxy("/cup_detector/detect", Trigger)
        cls.detect_button = rospy.ServiceProxy("/button_detector/detect", Trigger)
        cls.grasp = rospy.ServiceProxy("/arm/grasp_cup", GraspCup)
        cls.place = rospy.ServiceProxy("/arm/place_cup", PlaceCup)
        cls.press = rospy.ServiceProxy("/arm/press_button", PressButton)
        cls.stabilise = rospy.ServiceProxy("/cup_stabiliser/enable", SetBool)
        while cls.odom.last is None or cls.objects.last is None or cls.doors.last is None:
            time.sleep(0.1)

    # ------------------------------------------------------------ helpers

    def robot_xy(self):
        position = self.odom.last.pose.pose.position
        return position.x, position.y

    def cup_state(self):
        message = self.objects.wait()
        index = message.name.index("coffee_cup")
        return xyz(message.pose[index]), message.support[index]

    def door_angle(self):
        message = self.doors.wait()
        return message.position[message.name.index("office_door")]

    def navigate(self, frame):
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = frame
        goal.target_pose.pose.orientation.w = 1.0
        self.move_base.send_goal(goal)
        self.assertTrue(
            self.move_base.wait_for_result(rospy.Duration(30)), f"navigation to {frame} never ended"
        )
        return self.move_base.get_state(), self.move_base.get_goal_status_text()

    def observe(self, detect, poses):
        """Calls a detector; its answer and the pose it published (which may arrive after the answer)."""
        before = poses.mark()
        answer = detect()
        return answer, (poses.wait(timeout=3, after=before) if answer.success else None)

    def pass_door(self, door):
        before = self.pass_result.mark()
        self.pass_cmd.publish(String(door))
        answer = self.pass_result.wait(timeout=20, after=before)
        self.assertIsNotNone(answer, "no answer on /pass_door/result")
        return answer.data

    # -------------------------------------------------------------- steps

    def test_01_localiser_publishes_once_global_localization_converged(self):
        rospy.set_param("/sim_localiser/failure_probability", 0.0)
        self.assertIsNone(self.amcl.wait(timeout=1.5), "the localiser gave a pose before localising")
        before = self.amcl.mark()
        self.localise()
        first = self.amcl.wait(timeout=5, after=before)
        self.assertIsNotNone(first, "/amcl_pose never came after /global_localization")
        self.assertLess(first.pose.covariance[0], 0.01)
        self.assertLess(distance(xyz(first.pose.pose)[:2], self.robot_xy()), 0.1)
        self.assertIsNotNone(self.amcl.wait(timeout=2), "the localiser did not keep publishing")

    def test_02_navigation_moves_the_base_and_publishes_odometry(self):
        rospy.set_param("/sim_navigation/block_probability", 0.0)
        start = self.robot_xy()
        before = self.odom.mark()
        state, text = self.navigate("corridor")
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)
        during = self.odom.since(before)
        travelled = [(m.pose.pose.position.x, m.pose.pose.position.y) for m in during]
        moving = [m for m in during if m.twist.twist.linear.x > 0.1]
        midway = [
            p for p in travelled if distance(p, start) > 0.5 and distance(p, WAYPOINTS["corridor"]) > 0.5
        ]
        self.assertGreater(len(moving), 10, "odometry showed no motion during the navigation")
        self.assertGreater(len(midway), 5, "odometry jumped instead of moving through the building")
        self.assertLess(distance(self.robot_xy(), WAYPOINTS["corridor"]), 0.15)

    def test_03_navigation_goes_around_through_passages(self):
        state, text = self.navigate("kitchen")
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)
        self.assertLess(distance(self.robot_xy(), WAYPOINTS["kitchen"]), 0.15)

    def test_04_a_closed_door_cannot_be_passed(self):
        self.assertLess(self.door_angle(), 0.1)
        self.assertEqual(self.pass_door("office_door"), "door closed")
        self.assertLess(distance(self.robot_xy(), WAYPOINTS["kitchen"]), 0.15)

    def test_04b_an_unknown_door_is_refused_and_the_module_keeps_working(self):
        self.assertEqual(self.pass_door("garage_door"), "unknown door 'garage_door'")
        self.assertEqual(self.pass_door("office_door"), "door closed")

    def test_05_the_button_detector_observes_the_button(self):
        rospy.set_param("/sim_button_detector/miss_probability", 0.0)
        answer, self.observed["button"] = self.observe(self.detect_button, self.button_pose)
        self.assertTrue(answer.success, answer.message)
        self.assertLess(distance(xyz(self.observed["button"].pose), BUTTON), 0.03)

    def test_06_a_missed_push_leaves_the_door_closed(self):
        self.watch.publish(String("office_door"))
        self.assertIsNotNone(
            self.door_open.wait(lambda m: not m.data), "the door detector saw the closed door open"
        )
        rospy.set_param("/sim_press_button/miss_probability", 1.0)
        answer = self.press(button_pose=self.observed["button"])
        self.assertTrue(answer.success, answer.message)
        time.sleep(1.5)
        self.assertLess(self.door_angle(), 0.1)

    def test_07_pressing_the_button_opens_the_door(self):
        rospy.set_param("/sim_press_button/miss_probability", 0.0)
        before = self.doors.mark()
        answer = self.press(button_pose=self.observed["button"])
        self.assertTrue(answer.success, answer.message)
        self.assertIsNotNone(
            self.doors.wait(lambda m: m.position[0] > 1.5, timeout=3, after=before), "the door did not open"
        )
        self.assertIsNotNone(
            self.door_open.wait(lambda m: m.data, timeout=3), "the door detector missed the open door"
        )

    def test_08_the_cup_detector_may_miss_the_cup(self):
        rospy.set_param("/sim_cup_detector/miss_probability", 1.0)
        answer, _pose = self.observe(self.detect_cup, self.cup_pose)
        self.assertFalse(answer.success)
        self.assertEqual(answer.message, "no cup in view")
        self.assertIsNone(self.cup_pose.wait(timeout=0.5), "a pose was published for a cup not seen")

    def test_09_a_slipping_grasp_drops_the_cup_on_the_floor(self):
        rospy.set_param("/sim_cup_detector/miss_probability", 0.0)
        answer, self.observed["cup"] = self.observe(self.detect_cup, self.cup_pose)
        self.assertTrue(answer.success, answer.message)
        self.assertLess(distance(xyz(self.observed["cup"].pose), CUP_ON_COUNTER), 0.03)
        rospy.set_param("/sim_grasp/slip_probability", 1.0)
        answer = self.grasp(cup_pose=self.observed["cup"])
        self.assertFalse(answer.success)
        self.assertIn("slipped", answer.message)
        self.assertFalse(self.gripper.wait().data)
        position, support = self.cup_state()
        self.assertEqual(support, "floor")
        self.assertAlmostEqual(position[2], 0.0)

    def test_10_a_grasp_at_the_old_pose_closes_on_air(self):
        rospy.set_param("/sim_grasp/slip_probability", 0.0)
        answer = self.grasp(cup_pose=self.observed["cup"])
        self.assertFalse(answer.success)
        self.assertIn("no cup at the given pose", answer.message)
        self.assertEqual(self.cup_state()[1], "floor")

    def test_11_the_cup_is_observed_again_and_grasped_from_the_floor(self):
        answer, on_the_floor = self.observe(self.detect_cup, self.cup_pose)
        self.assertTrue(answer.success, answer.message)
        self.assertLess(on_the_floor.pose.position.z, 0.05)
        answer = self.grasp(cup_pose=on_the_floor)
        self.assertTrue(answer.success, answer.message)
        self.assertTrue(self.gripper.wait().data)
        self.assertEqual(self.cup_state()[1], "gripper")

    def test_12_the_stabiliser_levels_the_carried_cup(self):
        rospy.set_param("/sim_cup_stabiliser/disturbance_probability", 0.0)
        rest = self.tilt.wait(timeout=1.0)
        self.assertIsNotNone(rest, "the wrist sensor publishes the tilt also with the stabiliser off")
        self.assertAlmostEqual(rest.data, 0.25)  # the rest posture: not level, far from spilling
        before = self.tilt.mark()
        self.assertTrue(self.stabilise(True).success)
        level = self.tilt.wait(lambda m: abs(m.data) < 0.1, timeout=3, after=before)
        self.assertIsNotNone(level, "the cup never became level")

    def test_13_the_robot_passes_the_open_door_into_the_office(self):
        rospy.set_param("/sim_door_pass/collision_probability", 0.0)
        self.assertEqual(self.pass_door("office_door"), "succeeded")
        (low_x, low_y), (high_x, high_y) = OFFICE
        x, y = self.robot_xy()
        self.assertTrue(
            low_x <= x < high_x and low_y <= y < high_y, f"robot at ({x:.2f}, {y:.2f}), not in the office"
        )
        self.assertEqual(self.cup_state()[1], "gripper")

    def test_14_the_cup_is_placed_on_the_desk(self):
        rospy.set_param("/sim_place/failure_probability", 0.0)
        answer = self.place(surface="office_desk")
        self.assertTrue(answer.success, answer.message)
        position, support = self.cup_state()
        self.assertEqual(support, "office_desk")
        self.assertAlmostEqual(position[2], 0.75)
        self.assertFalse(self.gripper.wait().data)
        self.assertTrue(self.stabilise(False).success)
        after_stop = self.tilt.mark()
        rest = self.tilt.wait(lambda m: abs(m.data - 0.25) < 1e-9, timeout=1.0, after=after_stop)
        self.assertIsNotNone(rest, "stopped, the stabiliser did not go back to the rest posture")

    def test_15_a_blocked_way_aborts_the_navigation_in_the_start_room(self):
        rospy.set_param("/sim_navigation/block_probability", 1.0)
        state, text = self.navigate("hall")
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertEqual(text, "path blocked by an obstacle")
        (low_x, low_y), (high_x, high_y) = OFFICE
        x, y = self.robot_xy()
        self.assertTrue(
            low_x <= x < high_x and low_y <= y < high_y, f"robot at ({x:.2f}, {y:.2f}), left the office"
        )

    def test_16_a_goal_in_an_unknown_frame_is_refused(self):
        state, text = self.navigate("basement")
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("unknown goal frame", text)


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "sim_modules", SimModules, sys.argv)
