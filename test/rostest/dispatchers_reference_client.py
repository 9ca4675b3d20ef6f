#!/usr/bin/env python3
"""The 2017 reference examples: their generated dispatchers run unedited.

Their glue names message types no machine here has (service_robot_msgs/ObGWcmd, WalkGWcmd,
dynamixel_msgs/MotorStateList).  Generated with --allow-missing-types, the dispatchers start next to
a KB holding the compiled domain, and answer a dispatch of their action with ACTION_FAILED whose
reason names the glue file and line of the missing type, instead of hanging or crashing.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import traceback
import unittest

import rosgraph
import roslaunch
import rospy
import rostest
from diagnostic_msgs.msg import KeyValue
from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback

HERE = os.path.dirname(os.path.abspath(__file__))
REFERENCE = os.path.join(HERE, "..", "fixtures", "dispatch", "reference")
FAILED = 10


def plp(*arguments):
    completed = subprocess.run([sys.executable, "-m", "plp_rosplan.cli", *arguments],
                               capture_output=True, text=True)
    if completed.returncode != 0:
        raise AssertionError(f"plp {' '.join(arguments)} failed:\n{completed.stdout}{completed.stderr}")
    return completed.stdout


class ReferenceDispatcherTests(unittest.TestCase):
    # rostest --text reports an error raised in setUpClass as a pass: it is kept and raised by
    # every test instead.
    setup_error = None
    launch = None
    work = ""

    @classmethod
    def setUpClass(cls):
        try:
            cls._start()
        except Exception:
            cls.setup_error = traceback.format_exc()

    def setUp(self):
        if self.setup_error:
            self.fail(f"set-up failed:\n{self.setup_error}")

    @classmethod
    def _start(cls):
        rospy.init_node("dispatchers_reference_client")
        cls.work = tempfile.mkdtemp(prefix="plp_rosplan_reference_")
        compiled, generated = os.path.join(cls.work, "compiled"), os.path.join(cls.work, "generated")
        plp("compile", REFERENCE, "-o", compiled)
        cls.generate_output = plp("generate", REFERENCE, "-o", generated, "--allow-missing-types")
        cls.feedback, cls.lock = [], threading.Lock()
        rospy.Subscriber("/rosplan_plan_dispatcher/action_feedback", ActionFeedback, cls._record)
        cls.dispatch = rospy.Publisher("/rosplan_plan_dispatcher/action_dispatch", ActionDispatch,
                                       queue_size=10, latch=False)
        kb = roslaunch.core.Node("plp_rosplan", "knowledge_base", name="rosplan_knowledge_base")
        rospy.set_param("/rosplan_knowledge_base/domain_path", os.path.join(compiled, "domain.pddl"))
        roslaunch.configure_logging(rospy.get_param("/run_id"))
        cls.launch = roslaunch.parent.ROSLaunchParent(
            rospy.get_param("/run_id"), [os.path.join(generated, "dispatchers.launch")],
            is_core=False)
        cls.launch.start()
        cls.kb = cls.launch.runner.launch_node(kb)[0]
        rospy.wait_for_service("/rosplan_knowledge_base/domain/operator_details", 30)
        cls._wait_for_dispatchers(2)

    @classmethod
    def tearDownClass(cls):
        if cls.launch is not None:
            cls.launch.shutdown()
        if cls.work:
            shutil.rmtree(cls.work, ignore_errors=True)

    @classmethod
    def _record(cls, message):
        with cls.lock:
            cls.feedback.append((message.action_id, message.status,
                                 {kv.key: kv.value for kv in message.information}))

    @classmethod
    def _wait_for_dispatchers(cls, count, timeout=60.0):
        """The dispatchers listen to action_dispatch and this client's publisher reaches them."""
        master = rosgraph.Master("/dispatchers_reference_client")
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            _, subscribers, _ = master.getSystemState()
            listening = dict(subscribers).get("/rosplan_plan_dispatcher/action_dispatch", [])
            if len(listening) >= count and cls.dispatch.get_num_connections() >= count:
                return
            time.sleep(0.5)
        raise AssertionError("the generated reference dispatchers did not start")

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
        cases = ((11, "observe_gateway", "observe_gateway_glue.xml:24"),
                 (12, "walk_through_gateway", "walk_through_gateway_glue.xml:21"))
        for action_id, name, where in cases:
            self.dispatch.publish(ActionDispatch(
                action_id=action_id, plan_id=0, name=name,
                parameters=[KeyValue("areaa", "room_a"), KeyValue("areab", "room_b"),
                            KeyValue("gateway", "door1")]))
            [(_, status, information)] = self._answer(action_id)
            self.assertEqual(status, FAILED)
            self.assertIn(where, information["reason"])
            self.assertIn("service_robot_msgs", information["reason"])


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "dispatchers_reference", ReferenceDispatcherTests)
