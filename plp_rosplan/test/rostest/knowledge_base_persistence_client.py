#!/usr/bin/env python3
"""Durable state: kill -9 the KB right after acknowledged updates, restart it, nothing is lost.
Also: a domain that does not parse ends the node with status 1 and a file:line: message."""

import os
import signal
import subprocess
import tempfile
import unittest

import roslib.packages
import rospkg
import rospy
from diagnostic_msgs.msg import KeyValue
from geometry_msgs.msg import Point, Pose, Quaternion
from rosplan_knowledge_msgs import srv
from rosplan_knowledge_msgs.msg import KnowledgeItem

import rostest
from plp_rosplan import srv as store_srv
from plp_rosplan.kb.convert import deserialize_message, serialize_message

KB = "/rosplan_knowledge_base/"
ADD = srv.KnowledgeUpdateServiceRequest.ADD_KNOWLEDGE
REMOVE = srv.KnowledgeUpdateServiceRequest.REMOVE_KNOWLEDGE
FIXTURES = os.path.join(rospkg.RosPack().get_path("plp_rosplan"), "test", "fixtures", "pddl")
EXECUTABLE = roslib.packages.find_node("plp_rosplan", "knowledge_base")[0]


def start_kb(domain, problem="", persist="", capture=False):
    """The KB as a child process; its output is kept only when asked (nobody drains it otherwise)."""
    output = subprocess.PIPE if capture else subprocess.DEVNULL
    return subprocess.Popen(
        [
            EXECUTABLE,
            "__name:=rosplan_knowledge_base",
            f"_domain_path:={domain}",
            f"_problem_path:={problem}",
            f"_persist_path:={persist}",
        ],
        stdout=output,
        stderr=subprocess.STDOUT,
        text=True,
    )


def wait_until_up():
    rospy.wait_for_service(KB + "message_store/delete", timeout=30)  # the last service advertised


def wait_until_gone():
    deadline = rospy.Time.now() + rospy.Duration(20)
    while rospy.Time.now() < deadline:
        try:
            rospy.wait_for_service(KB + "state/propositions", timeout=0.2)
        except rospy.ROSException:
            return
        try:  # the master may still list a killed node's services; a real call tells
            rospy.ServiceProxy(KB + "state/propositions", srv.GetAttributeService)("")
        except (rospy.ServiceException, OSError):
            return
        rospy.sleep(0.1)


def fact(name, *values, negative=False):
    return KnowledgeItem(
        knowledge_type=KnowledgeItem.FACT,
        attribute_name=name,
        is_negative=negative,
        values=[KeyValue(k, v) for k, v in values],
    )


def waypoint(name):
    return KnowledgeItem(knowledge_type=KnowledgeItem.INSTANCE, instance_type="waypoint", instance_name=name)


def snapshot():
    props = rospy.ServiceProxy(KB + "state/propositions", srv.GetAttributeService)("").attributes
    goals = rospy.ServiceProxy(KB + "state/goals", srv.GetAttributeService)("").attributes
    instances = rospy.ServiceProxy(KB + "state/instances", srv.GetInstanceService)("", False, False).instances
    return (
        [(a.attribute_name, [kv.value for kv in a.values], a.is_negative, a.initial_time) for a in props],
        [(g.attribute_name, [kv.value for kv in g.values]) for g in goals],
        list(instances),
    )


class Persistence(unittest.TestCase):
    def test_sigkill_after_acknowledged_updates_loses_nothing(self):
        persist = os.path.join(tempfile.mkdtemp(), "kb.sqlite")
        domain = os.path.join(FIXTURES, "turtlebot", "domain.pddl")
        problem = os.path.join(FIXTURES, "turtlebot", "initial_state_problem.pddl")
        kb = start_kb(domain, problem, persist)
        wait_until_up()
        update = rospy.ServiceProxy(KB + "update", srv.KnowledgeUpdateService)
        array = rospy.ServiceProxy(KB + "update_array", srv.KnowledgeUpdateServiceArray)
        self.assertTrue(update(ADD, fact("docked", ("v", "kenny"), negative=True)).success)  # flip in place
        # the problem declares wp0..wp4: the others are added in the same array, before their facts
        waypoints = [waypoint(f"wp{i}") for i in range(5, 50)]
        visits = [fact("visited", ("wp", f"wp{i}")) for i in range(50)]
        self.assertTrue(array([ADD] * 95, waypoints + visits).success)
        self.assertTrue(update(REMOVE, fact("dock_at", ("wp", ""))).success)
        put = rospy.ServiceProxy(KB + "message_store/put", store_srv.MessageStorePut)
        pose = Pose(Point(1.0, 2.0, 3.0), Quaternion(0.0, 0.0, 0.0, 1.0))
        self.assertTrue(put("wp1", *serialize_message(pose)).success)
        self.assertTrue(update(ADD, fact("undocked", ("v", "kenny"))).success)  # acknowledged, then:
        before = snapshot()
        os.kill(kb.pid, signal.SIGKILL)
        kb.wait()
        wait_until_gone()

        kb = start_kb(domain, problem, persist)  # the problem is not loaded again: the state resumes
        wait_until_up()
        try:
            self.assertEqual(snapshot(), before)
            props = before[0]
            self.assertEqual(props[1][:3], ("docked", ["kenny"], True))
            self.assertEqual(props[-1][:2], ("undocked", ["kenny"]))
            self.assertNotIn("dock_at", [p[0] for p in props])
            got = rospy.ServiceProxy(KB + "message_store/get", store_srv.MessageStoreGet)("wp1", "")
            self.assertEqual(deserialize_message(got.type, got.md5sum, got.data), pose)
        finally:
            kb.terminate()
            kb.wait()
            wait_until_gone()

    def test_unparsable_domain_exits_with_file_and_line(self):
        bad = os.path.join(tempfile.mkdtemp(), "bad.pddl")
        with open(bad, "w") as handle:
            handle.write(
                "(define (domain bad)\n  (:predicates (p ?x))\n  (:action a :parameters (?x)\n"
                "    :precondition (q ?x) :effect (p ?x)))\n"
            )
        kb = start_kb(bad, capture=True)
        output, _ = kb.communicate(timeout=60)
        self.assertEqual(kb.returncode, 1)
        self.assertIn(f"{bad}:4: undeclared predicate 'q'", output)


if __name__ == "__main__":
    rospy.init_node("knowledge_base_persistence_tests")
    rostest.rosrun("plp_rosplan", "knowledge_base_persistence", Persistence)
