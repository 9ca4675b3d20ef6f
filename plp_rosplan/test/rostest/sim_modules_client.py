#!/usr/bin/env python3
"""Drives the simulated modules directly through their own topics, services and actions (no planning)
along the coffee delivery, with detours through each failure, and checks what the world does.

Each test starts a world of its own (``sim_world.launch``, stopped after the test), with every chance
off, and brings it to the state its case needs (the robot in the kitchen, the door open, the cup
held) through the modules themselves.  Chance is switched on per case through the modules'
probability parameters, which they read at each request.
"""

import math
import os
import sys
import time
import unittest

import actionlib
import roslaunch
import rospkg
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

SIM_WORLD = os.path.join(rospkg.RosPack().get_path("plp_rosplan"), "launch", "sim_world.launch")
CUP_ON_COUNTER = (2.2, 5.7, 0.9)
BUTTON = (2.95, 5.2, 1.1)
WAYPOINTS = {"corridor": (4.5, 2.25), "kitchen": (2.2, 4.8), "office": (4.4, 4.5)}
LAB = ((6.0, 0.0), (9.0, 1.5))
OFFICE = ((3.0, 3.0), (6.0, 6.0))
CHANCES = (
    "/sim_localiser/failure_probability",
    "/sim_navigation/block_probability",
    "/sim_door_pass/collision_probability",
    "/sim_cup_detector/miss_probability",
    "/sim_button_detector/miss_probability",
    "/sim_grasp/slip_probability",
    "/sim_place/failure_probability",
    "/sim_press_button/miss_probability",
    "/sim_cup_stabiliser/disturbance_probability",
)
SERVICES = (
    "/global_localization",
    "/cup_detector/detect",
    "/button_detector/detect",
    "/arm/grasp_cup",
    "/arm/place_cup",
    "/arm/press_button",
    "/cup_stabiliser/enable",
)


class Latest:
    """Every message of a topic, in order of arrival."""

    def __init__(self, topic, message_type):
        self.messages = []
        self.subscriber = rospy.Subscriber(topic, message_type, self.messages.append, queue_size=100)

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


def inside(room, xy):
    (low_x, low_y), (high_x, high_y) = room
    return low_x <= xy[0] < high_x and low_y <= xy[1] < high_y


class SimModules(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("sim_modules_client")
        roslaunch.configure_logging(rospy.get_param("/run_id"))

    def setUp(self):
        for chance in CHANCES:
            rospy.set_param(chance, 0.0)
        world = roslaunch.parent.ROSLaunchParent(
            rospy.get_param("/run_id"), [(SIM_WORLD, ["seed:=7"])], is_core=False
        )
        world.start()
        self.addCleanup(world.shutdown)
        self.odom = self.latest("/odom", Odometry)
        self.doors = self.latest("/door_states", JointState)
        self.gripper = self.latest("/gripper/object_detected", Bool)
        self.objects = self.latest("/sim_world/objects", ObjectStates)
        self.amcl = self.latest("/amcl_pose", PoseWithCovarianceStamped)
        self.door_open = self.latest("/door_detector/door_open", Bool)
        self.tilt = self.latest("/cup_stabiliser/tilt", Float64)
        self.pass_result = self.latest("/pass_door/result", String)
        self.cup_pose = self.latest("/cup_detector/cup_pose", PoseStamped)
        self.button_pose = self.latest("/button_detector/button_pose", PoseStamped)
        self.pass_cmd = self.publisher("/pass_door/cmd", String, queue_size=1)
        self.watch = self.publisher("/door_detector/watch", String, queue_size=1, latch=True)
        for name in SERVICES:
            rospy.wait_for_service(name, timeout=30)
        self.move_base = actionlib.SimpleActionClient("/move_base", MoveBaseAction)
        self.assertTrue(self.move_base.wait_for_server(rospy.Duration(30)), "no /move_base server")
        self.localise = rospy.ServiceProxy("/global_localization", Empty)
        self.detect_cup = rospy.ServiceProxy("/cup_detector/detect", Trigger)
        self.detect_button = rospy.ServiceProxy("/button_detector/detect", Trigger)
        self.grasp = rospy.ServiceProxy("/arm/grasp_cup", GraspCup)
        self.place = rospy.ServiceProxy("/arm/place_cup", PlaceCup)
        self.press = rospy.ServiceProxy("/arm/press_button", PressButton)
        self.stabilise = rospy.ServiceProxy("/cup_stabiliser/enable", SetBool)
        deadline = time.time() + 30
        while None in (self.odom.last, self.objects.last, self.doors.last) and time.time() < deadline:
            time.sleep(0.1)
        self.assertIsNotNone(self.odom.last, "the world publishes no odometry")

    def latest(self, topic, message_type):
        latest = Latest(topic, message_type)
        self.addCleanup(latest.subscriber.unregister)
        return latest

    def publisher(self, topic, message_type, **options):
        publisher = rospy.Publisher(topic, message_type, **options)
        self.addCleanup(publisher.unregister)
        return publisher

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
            self.move_base.wait_for_result(rospy.Duration(60)), f"navigation to {frame} never ended"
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

    # ------------------------------------------------------------ states a case starts from

    def in_the_kitchen(self):
        state, text = self.navigate("kitchen")
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)

    def the_observed_button(self):
        self.in_the_kitchen()
        answer, pose = self.observe(self.detect_button, self.button_pose)
        self.assertTrue(answer.success, answer.message)
        return pose

    def the_door_watched_closed(self):
        self.in_the_kitchen()
        self.watch.publish(String("office_door"))
        self.assertIsNotNone(
            self.door_open.wait(lambda m: not m.data), "the door detector saw the closed door open"
        )

    def the_door_opened(self):
        before = self.doors.mark()
        answer = self.press(button_pose=self.the_observed_button())
        self.assertTrue(answer.success, answer.message)
        self.assertIsNotNone(
            self.doors.wait(lambda m: m.position[0] > 1.5, timeout=3, after=before), "the door did not open"
        )

    def the_observed_cup(self):
        self.in_the_kitchen()
        answer, pose = self.observe(self.detect_cup, self.cup_pose)
        self.assertTrue(answer.success, answer.message)
        return pose

    def the_cup_on_the_floor(self):
        """The observed pose of the cup on the counter; the cup slipped to the floor."""
        on_the_counter = self.the_observed_cup()
        rospy.set_param("/sim_grasp/slip_probability", 1.0)
        answer = self.grasp(cup_pose=on_the_counter)
        rospy.set_param("/sim_grasp/slip_probability", 0.0)
        self.assertFalse(answer.success)
        on_the_floor = self.objects.wait(lambda m: m.support[m.name.index("coffee_cup")] == "floor")
        self.assertIsNotNone(on_the_floor, "the slipped cup did not reach the floor")
        self.assertIsNotNone(self.gripper.wait(lambda m: not m.data), "the gripper still feels the cup")
        return on_the_counter

    def the_cup_held(self):
        answer = self.grasp(cup_pose=self.the_observed_cup())
        self.assertTrue(answer.success, answer.message)

    def in_the_office_with_the_cup_levelled(self):
        self.the_door_opened()
        self.the_cup_held()
        self.assertTrue(self.stabilise(True).success)
        self.assertEqual(self.pass_door("office_door"), "succeeded")

    # -------------------------------------------------------------- cases

    def test_the_localiser_publishes_once_global_localization_converged(self):
        self.assertIsNone(self.amcl.wait(timeout=1.5), "the localiser gave a pose before localising")
        before = self.amcl.mark()
        self.localise()
        first = self.amcl.wait(timeout=5, after=before)
        self.assertIsNotNone(first, "/amcl_pose never came after /global_localization")
        self.assertLess(first.pose.covariance[0], 0.01)
        self.assertLess(distance(xyz(first.pose.pose)[:2], self.robot_xy()), 0.1)
        self.assertIsNotNone(self.amcl.wait(timeout=2), "the localiser did not keep publishing")

    def test_navigation_moves_the_base_and_publishes_odometry(self):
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

    def test_navigation_goes_around_through_passages(self):
        self.assertTrue(inside(LAB, self.robot_xy()))
        before = self.odom.mark()
        state, text = self.navigate("kitchen")
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)
        self.assertLess(distance(self.robot_xy(), WAYPOINTS["kitchen"]), 0.15)
        travelled = [(m.pose.pose.position.x, m.pose.pose.position.y) for m in self.odom.since(before)]
        self.assertTrue(any(1.5 < y < 3.0 for _, y in travelled), "the robot did not go along the corridor")

    def test_a_closed_door_cannot_be_passed(self):
        self.in_the_kitchen()
        self.assertLess(self.door_angle(), 0.1)
        self.assertEqual(self.pass_door("office_door"), "door closed")
        self.assertLess(distance(self.robot_xy(), WAYPOINTS["kitchen"]), 0.15)

    def test_an_unknown_door_is_refused_and_the_module_keeps_working(self):
        self.in_the_kitchen()
        self.assertEqual(self.pass_door("garage_door"), "unknown door 'garage_door'")
        self.assertEqual(self.pass_door("office_door"), "door closed")

    def test_the_button_detector_observes_the_button(self):
        self.assertLess(distance(xyz(self.the_observed_button().pose), BUTTON), 0.03)

    def test_a_missed_push_leaves_the_door_closed(self):
        button = self.the_observed_button()
        self.the_door_watched_closed()
        rospy.set_param("/sim_press_button/miss_probability", 1.0)
        answer = self.press(button_pose=button)
        self.assertTrue(answer.success, answer.message)
        time.sleep(1.5)
        self.assertLess(self.door_angle(), 0.1)

    def test_pressing_the_button_opens_the_door(self):
        self.the_door_watched_closed()
        self.the_door_opened()
        self.assertIsNotNone(
            self.door_open.wait(lambda m: m.data, timeout=3), "the door detector missed the open door"
        )

    def test_the_cup_detector_may_miss_the_cup(self):
        self.in_the_kitchen()
        rospy.set_param("/sim_cup_detector/miss_probability", 1.0)
        answer, _pose = self.observe(self.detect_cup, self.cup_pose)
        self.assertFalse(answer.success)
        self.assertEqual(answer.message, "no cup in view")
        self.assertIsNone(self.cup_pose.wait(timeout=0.5), "a pose was published for a cup not seen")

    def test_a_slipping_grasp_drops_the_cup_on_the_floor(self):
        observed = self.the_observed_cup()
        self.assertLess(distance(xyz(observed.pose), CUP_ON_COUNTER), 0.03)
        rospy.set_param("/sim_grasp/slip_probability", 1.0)
        answer = self.grasp(cup_pose=observed)
        self.assertFalse(answer.success)
        self.assertIn("slipped", answer.message)
        self.assertFalse(self.gripper.wait().data)
        position, support = self.cup_state()
        self.assertEqual(support, "floor")
        self.assertAlmostEqual(position[2], 0.0)

    def test_a_grasp_at_the_old_pose_closes_on_air(self):
        answer = self.grasp(cup_pose=self.the_cup_on_the_floor())
        self.assertFalse(answer.success)
        self.assertIn("no cup at the given pose", answer.message)
        self.assertEqual(self.cup_state()[1], "floor")

    def test_the_cup_is_observed_again_and_grasped_from_the_floor(self):
        self.the_cup_on_the_floor()
        answer, on_the_floor = self.observe(self.detect_cup, self.cup_pose)
        self.assertTrue(answer.success, answer.message)
        self.assertLess(on_the_floor.pose.position.z, 0.05)
        answer = self.grasp(cup_pose=on_the_floor)
        self.assertTrue(answer.success, answer.message)
        self.assertTrue(self.gripper.wait().data)
        self.assertEqual(self.cup_state()[1], "gripper")

    def test_the_stabiliser_levels_the_carried_cup(self):
        self.the_cup_held()
        rest = self.tilt.wait(timeout=1.0)
        self.assertIsNotNone(rest, "the wrist sensor publishes the tilt also with the stabiliser off")
        self.assertAlmostEqual(rest.data, 0.25)  # the rest posture: not level, far from spilling
        before = self.tilt.mark()
        self.assertTrue(self.stabilise(True).success)
        level = self.tilt.wait(lambda m: abs(m.data) < 0.1, timeout=3, after=before)
        self.assertIsNotNone(level, "the cup never became level")

    def test_the_robot_passes_the_open_door_into_the_office(self):
        self.the_door_opened()
        self.the_cup_held()
        self.assertEqual(self.pass_door("office_door"), "succeeded")
        x, y = self.robot_xy()
        self.assertTrue(inside(OFFICE, (x, y)), f"robot at ({x:.2f}, {y:.2f}), not in the office")
        self.assertEqual(self.cup_state()[1], "gripper")

    def test_the_cup_is_placed_on_the_desk(self):
        self.in_the_office_with_the_cup_levelled()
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

    def test_a_blocked_way_aborts_the_navigation_in_the_start_room(self):
        rospy.set_param("/sim_navigation/block_probability", 1.0)
        state, text = self.navigate("hall")
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertEqual(text, "path blocked by an obstacle")
        x, y = self.robot_xy()
        self.assertTrue(inside(LAB, (x, y)), f"robot at ({x:.2f}, {y:.2f}), left the lab")

    def test_a_goal_in_an_unknown_frame_is_refused(self):
        state, text = self.navigate("basement")
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn("unknown goal frame", text)


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "sim_modules", SimModules, sys.argv)
