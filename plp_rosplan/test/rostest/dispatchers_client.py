#!/usr/bin/env python3
"""Plain module nodes driven through a plan by generated dispatchers only.

The client does what a user does: `plp compile` the fetch PLPs, `plp generate` their dispatchers,
then roslaunch the planning system (embedded planner) with the compiled domain and the generated
dispatchers.launch as written, and asks the supervisor to reach (holding cup1).  The toy modules
(started by dispatchers.test) misbehave once each: the locate module ignores its first command (a
timeout), the grasp service slips once (the failure mode cup_slipped), so the supervisor replans
twice.  The pose the locate module publishes must reach the move_base goal through the message
store.
"""

import os
import threading

import rospy
from diagnostic_msgs.msg import KeyValue
from generated_system import GeneratedSystemTestCase, plp
from move_base_msgs.msg import MoveBaseActionGoal
from rosplan_dispatch_msgs.msg import ActionFeedback
from rosplan_dispatch_msgs.srv import DispatchService
from rosplan_knowledge_msgs.msg import KnowledgeItem
from rosplan_knowledge_msgs.srv import KnowledgeQueryService
from std_msgs.msg import String

import rostest
from plp_rosplan import srv as plp_srv
from plp_rosplan.kb.convert import deserialize_message

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURES = os.path.join(HERE, "..", "fixtures", "dispatch")
SUCCEEDED, FAILED = 2, 10
CUP1 = (1.5, 2.5)  # the pose dispatchers.test gives the toy locate module


class Recorder:
    def __init__(self):
        self.lock = threading.Lock()
        self.feedback = []  # (action_id, status, {key: value})
        self.goals = []

    def on_feedback(self, message):
        with self.lock:
            self.feedback.append(
                (message.action_id, message.status, {kv.key: kv.value for kv in message.information})
            )

    def on_goal(self, message):
        with self.lock:
            self.goals.append(message.goal.target_pose)


class DispatcherIntegrationTests(GeneratedSystemTestCase):
    work_prefix = "plp_rosplan_dispatchers_"

    @classmethod
    def start(cls):
        rospy.init_node("dispatchers_client")
        compiled, generated = os.path.join(cls.work, "compiled"), os.path.join(cls.work, "generated")
        plp("compile", os.path.join(FIXTURES, "fetch"), "-o", compiled)
        plp("generate", os.path.join(FIXTURES, "fetch"), "-o", generated)
        cls.recorder = Recorder()
        rospy.Subscriber(
            "/rosplan_plan_dispatcher/action_feedback",
            ActionFeedback,
            cls.recorder.on_feedback,
            queue_size=100,
        )
        rospy.Subscriber("/toy/move_base/goal", MoveBaseActionGoal, cls.recorder.on_goal, queue_size=10)
        cls.launch_system(
            os.path.join(compiled, "domain.pddl"),
            os.path.join(FIXTURES, "fetch_problem.pddl"),
            os.path.join(generated, "dispatchers.launch"),
        )
        cls.wait_for_dispatchers(None, 3, "/dispatchers_client")
        rospy.wait_for_service("/rosplan_plan_supervisor/supervise", 60)

    def test_the_goal_is_reached_through_generated_dispatchers_only(self):
        reply = rospy.ServiceProxy("/rosplan_plan_supervisor/supervise", DispatchService)()
        result = rospy.wait_for_message("/rosplan_plan_supervisor/result", String, 10).data
        self.assertTrue(reply.success and reply.goal_achieved, result)
        self.assertIn("after 3 attempt(s)", result)

        with self.recorder.lock:
            feedback = list(self.recorder.feedback)
            goals = list(self.recorder.goals)
        failures = [info for _, status, info in feedback if status == FAILED]
        self.assertEqual([f.get("failure_mode") for f in failures], ["timeout", "cup_slipped"], feedback)
        self.assertIn("runtime_given_success", failures[0]["reason"])
        self.assertEqual(sum(1 for _, status, _ in feedback if status == SUCCEEDED), 3, feedback)

        # The located pose went into the message store and from there into the move_base goal.
        self.assertEqual(len(goals), 1)
        self.assertEqual((goals[0].pose.position.x, goals[0].pose.position.y), CUP1)
        self.assertEqual(goals[0].header.frame_id, "cup1")
        stored = rospy.ServiceProxy("/rosplan_knowledge_base/message_store/get", plp_srv.MessageStoreGet)(
            "output_cup_pose(cup1)", ""
        )
        self.assertTrue(stored.found, stored.message)
        pose = deserialize_message(stored.type, stored.md5sum, stored.data)
        self.assertEqual((pose.position.x, pose.position.y), CUP1)

        query = rospy.ServiceProxy("/rosplan_knowledge_base/query_state", KnowledgeQueryService)
        holding = KnowledgeItem(
            knowledge_type=KnowledgeItem.FACT, attribute_name="holding", values=[KeyValue("cup", "cup1")]
        )
        self.assertTrue(query([holding]).all_true)


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "dispatchers", DispatcherIntegrationTests)
