#!/usr/bin/env python3
"""PLPs without types go all the way: compile -> KB -> problem -> plan -> generated dispatchers ->
plain module nodes -> goal.

The client `plp compile`s and `plp generate`s the untyped PLPs of test/fixtures/dispatch/untyped/,
roslaunches the planning system with the untyped domain and its problem (objects without types) and
the generated dispatchers.launch with one node per PLP (one_process:=false), and asks the
supervisor to reach (holding bottle).  The
generated problem must declare the untyped objects (ROSPlan's writes an empty objects section, which
every planner refuses), and the module nodes must have been driven with the planned arguments.
"""

import os
import threading

import roslaunch
import rospy
from diagnostic_msgs.msg import KeyValue
from generated_system import DISPATCH_TOPIC, GeneratedSystemTestCase, plp
from move_base_msgs.msg import MoveBaseActionGoal
from rosplan_dispatch_msgs.srv import DispatchService
from rosplan_knowledge_msgs.msg import KnowledgeItem
from rosplan_knowledge_msgs.srv import KnowledgeQueryService
from std_msgs.msg import String

import rostest
from plp_rosplan.plp_dispatcher.dispatchers_client import listening_dispatchers

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURES = os.path.join(HERE, "..", "fixtures", "dispatch")
PLANNING_LAUNCH = os.path.join(HERE, "..", "..", "launch", "interfaced_planning_system.launch")
PROBLEM_TOPIC = "/rosplan_problem_interface/problem_instance"


class UntypedPLPTests(GeneratedSystemTestCase):
    work_prefix = "plp_rosplan_untyped_"

    @classmethod
    def start(cls):
        rospy.init_node("untyped_plps_client")
        compiled, generated = os.path.join(cls.work, "compiled"), os.path.join(cls.work, "generated")
        plp("compile", os.path.join(FIXTURES, "untyped"), "-o", compiled)
        plp("generate", os.path.join(FIXTURES, "untyped"), "-o", generated)
        cls.lock = threading.Lock()
        cls.problems, cls.destinations = [], []
        rospy.Subscriber(PROBLEM_TOPIC, String, cls.on_problem, queue_size=10)
        rospy.Subscriber("/toy/move_base/goal", MoveBaseActionGoal, cls.on_goal, queue_size=10)
        planning = [
            PLANNING_LAUNCH,
            f"domain_path:={os.path.join(compiled, 'domain.pddl')}",
            f"problem_path:={os.path.join(FIXTURES, 'untyped_problem.pddl')}",
            f"autom_gen_problem_path:={os.path.join(cls.work, 'problem.pddl')}",
            f"data_path:={cls.work}/",
        ]
        # one node per PLP here (the other generated-system tests run them in one process)
        dispatchers = (os.path.join(generated, "dispatchers.launch"), ["one_process:=false"])
        roslaunch.configure_logging(rospy.get_param("/run_id"))
        cls.launch = roslaunch.parent.ROSLaunchParent(
            rospy.get_param("/run_id"), [(planning[0], planning[1:]), dispatchers], is_core=False
        )
        cls.launch.start()
        cls.wait_for_dispatchers(None, 2, "/untyped_plps_client")
        rospy.wait_for_service("/rosplan_plan_supervisor/supervise", 60)

    @classmethod
    def on_problem(cls, message):
        with cls.lock:
            cls.problems.append(message.data)

    @classmethod
    def on_goal(cls, message):
        with cls.lock:
            cls.destinations.append(message.goal.target_pose.header.frame_id)

    def test_untyped_plps_reach_the_goal(self):
        # the supervisor listens to the dispatches too, to match each failure with its action
        nodes = set(listening_dispatchers(DISPATCH_TOPIC, "/untyped_plps_client").values())
        nodes.discard("/rosplan_plan_supervisor")
        self.assertEqual(len(nodes), 2, f"not one node per PLP: {nodes}")
        self.assertTrue(all(n.startswith("/plp_") and n.endswith("_dispatcher") for n in nodes), nodes)
        reply = rospy.ServiceProxy("/rosplan_plan_supervisor/supervise", DispatchService)()
        result = rospy.wait_for_message("/rosplan_plan_supervisor/result", String, 10).data
        self.assertTrue(reply.success and reply.goal_achieved, result)

        with self.lock:
            problems, destinations = list(self.problems), list(self.destinations)
        self.assertTrue(problems, "no problem was published")
        self.assertIn("(:objects\n    kitchen hall store bottle\n)", problems[0])
        self.assertEqual(destinations, ["hall", "store"])

        query = rospy.ServiceProxy("/rosplan_knowledge_base/query_state", KnowledgeQueryService)

        def holds(name, *values):
            item = KnowledgeItem(
                knowledge_type=KnowledgeItem.FACT,
                attribute_name=name,
                values=[KeyValue("", value) for value in values],
            )
            return query([item]).all_true

        self.assertTrue(holds("holding", "bottle"))
        self.assertTrue(holds("robot_at", "store"))
        self.assertFalse(holds("item_at", "bottle", "store"))


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "untyped_plps", UntypedPLPTests)
