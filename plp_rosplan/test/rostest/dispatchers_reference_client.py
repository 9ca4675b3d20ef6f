#!/usr/bin/env python3
"""The 2017 reference examples: their generated dispatchers run unedited.

Their glue names message types no machine here has (service_robot_msgs/ObGWcmd, WalkGWcmd,
dynamixel_msgs/MotorStateList).  Generated with --allow-missing-types, the dispatchers start next to
a KB holding the compiled domain, and answer a dispatch of their action with ACTION_FAILED whose
reason names the glue file and line of the missing type, instead of hanging or crashing.
"""

import os
import threading
import time

import roslaunch
import rospy
from diagnostic_msgs.msg import KeyValue
from generated_system import GeneratedSystemTestCase, plp
from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback

import rostest

HERE = os.path.dirname(os.path.abspath(__file__))
REFERENCE = os.path.join(HERE, "..", "fixtures", "reference", "plp-examples")
FAILED = 10


class ReferenceDispatcherTests(GeneratedSystemTestCase):
    work_prefix = "plp_rosplan_reference_"

    @classmethod
    def start(cls):
        rospy.init_node("dispatchers_reference_client")
        compiled, generated = os.path.join(cls.work, "compiled"), os.path.join(cls.work, "generated")
        plp("compile", REFERENCE, "-o", compiled)
        cls.generate_output = plp("generate", REFERENCE, "-o", generated, "--allow-missing-types")
        cls.feedback, cls.lock = [], threading.Lock()
        rospy.Subscriber("/rosplan_plan_dispatcher/action_feedback", ActionFeedback, cls._record)
        cls.dispatch = rospy.Publisher(
            "/rosplan_plan_dispatcher/action_dispatch", ActionDispatch, queue_size=10, latch=False
        )
        kb = roslaunch.core.Node("plp_rosplan", "knowledge_base", name="rosplan_knowledge_base")
        rospy.set_param("/rosplan_knowledge_base/domain_path", os.path.join(compiled, "domain.pddl"))
        roslaunch.configure_logging(rospy.get_param("/run_id"))
        cls.launch = roslaunch.parent.ROSLaunchParent(
            rospy.get_param("/run_id"), [os.path.join(generated, "dispatchers.launch")], is_core=False
        )
        cls.launch.start()
        cls.kb = cls.launch.runner.launch_node(kb)[0]
        rospy.wait_for_service("/rosplan_knowledge_base/domain/operator_details", 30)
        cls.wait_for_dispatchers(cls.dispatch, 2, "/dispatchers_reference_client")

    @classmethod
    def _record(cls, message):
        with cls.lock:
            cls.feedback.append(
                (message.action_id, message.status, {kv.key: kv.value for kv in message.information})
            )

    def _answer(self, action_id, timeout=15.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.lock:
                found = [f for f in self.feedback if f[0] == action_id]
            if found:
                return found
            time.sleep(0.1)
        self.fail(f"no feedback for action {action_id}")

    def test_generation_warned_about_the_missing_types(self):
        self.assertIn("observe_gateway_glue.xml:24: warning:", self.generate_output)
        self.assertIn("generated anyway", self.generate_output)

    def test_a_dispatch_fails_naming_the_missing_type_and_its_glue_line(self):
        cases = (
            (11, "observe_gateway", "observe_gateway_glue.xml:24"),
            (12, "walk_through_gateway", "walk_through_gateway_glue.xml:21"),
        )
        for action_id, name, where in cases:
            self.dispatch.publish(
                ActionDispatch(
                    action_id=action_id,
                    plan_id=0,
                    name=name,
                    parameters=[
                        KeyValue("areaa", "room_a"),
                        KeyValue("areab", "room_b"),
                        KeyValue("gateway", "door1"),
                    ],
                )
            )
            [(_, status, information)] = self._answer(action_id)
            self.assertEqual(status, FAILED)
            self.assertIn(where, information["reason"])
            self.assertIn("service_robot_msgs", information["reason"])


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "dispatchers_reference", ReferenceDispatcherTests)
