#!/usr/bin/env python3
"""Services of the KB on ROSPlan's turtlebot domain, and this package's message store."""

import contextlib
import queue
import unittest

import rospy
from diagnostic_msgs.msg import KeyValue
from geometry_msgs.msg import Point, Pose, Quaternion
from rosplan_knowledge_msgs import srv
from rosplan_knowledge_msgs.msg import KnowledgeItem, StatusUpdate

import rostest
from plp_rosplan import srv as store_srv
from plp_rosplan.kb.convert import deserialize_message, serialize_message

KB = "/rosplan_knowledge_base/"
ADD = srv.KnowledgeUpdateServiceRequest.ADD_KNOWLEDGE
REMOVE = srv.KnowledgeUpdateServiceRequest.REMOVE_KNOWLEDGE


def proxy(name, service_type):
    rospy.wait_for_service(KB + name, timeout=20)
    return rospy.ServiceProxy(KB + name, service_type)


def call(name, service_type, *args):
    return proxy(name, service_type)(*args)


def fact(name, *values, negative=False, stamp=None):
    item = KnowledgeItem(
        knowledge_type=KnowledgeItem.FACT,
        attribute_name=name,
        is_negative=negative,
        values=[KeyValue(k, v) for k, v in values],
    )
    if stamp is not None:
        item.initial_time = stamp
    return item


def pairs(formulas):
    return [(f.name, [(kv.key, kv.value) for kv in f.typed_parameters]) for f in formulas]


def propositions(name=""):
    return [
        (a.attribute_name, [kv.value for kv in a.values], a.is_negative)
        for a in call("state/propositions", srv.GetAttributeService, name).attributes
    ]


class KnowledgeBaseServices(unittest.TestCase):
    def test_operator_details_of_goto_waypoint(self):
        op = call("domain/operator_details", srv.GetDomainOperatorDetailsService, "goto_waypoint").op
        self.assertEqual(
            pairs([op.formula]),
            [("goto_waypoint", [("v", "robot"), ("from", "waypoint"), ("to", "waypoint")])],
        )
        self.assertEqual(
            pairs(op.at_start_simple_condition),
            [("robot_at", [("v", "robot"), ("from", "waypoint")]), ("localised", [("v", "robot")])],
        )
        self.assertEqual(pairs(op.over_all_simple_condition), [("undocked", [("v", "robot")])])
        self.assertEqual(
            pairs(op.at_start_del_effects), [("robot_at", [("v", "robot"), ("from", "waypoint")])]
        )
        self.assertEqual(
            pairs(op.at_end_add_effects),
            [("visited", [("to", "waypoint")]), ("robot_at", [("v", "robot"), ("to", "waypoint")])],
        )
        for empty in (
            "at_start_add_effects",
            "at_end_del_effects",
            "at_end_simple_condition",
            "at_start_neg_condition",
            "at_start_comparison",
            "at_start_assign_effects",
        ):
            self.assertEqual(getattr(op, empty), [], empty)

    def test_unknown_names_fail_the_call(self):
        with self.assertRaises(rospy.ServiceException):
            call("domain/operator_details", srv.GetDomainOperatorDetailsService, "Goto_Waypoint")
        with self.assertRaises(rospy.ServiceException):
            call("domain/predicate_details", srv.GetDomainPredicateDetailsService, "nothing")

    def test_types_without_super_type(self):
        reply = call("domain/types", srv.GetDomainTypeService)
        self.assertEqual((reply.types, reply.super_types), (["waypoint", "robot"], ["", ""]))

    def test_sensed_predicates(self):
        details = proxy("domain/predicate_details", srv.GetDomainPredicateDetailsService)
        self.assertFalse(details("localised").is_sensed)
        self.assertTrue(call("update_sensed_predicates", srv.SetNamedBool, "localised", True).success)
        self.assertTrue(details("localised").is_sensed)

    def test_matching_is_case_insensitive_with_wildcards(self):
        reply = call(
            "query_state",
            srv.KnowledgeQueryService,
            [
                fact("ROBOT_AT", ("v", "Kenny"), ("wp", "WP0")),
                fact("robot_at", ("", ""), ("", "wp0")),
                fact("docked", ("v", "kenny"), negative=True),
            ],
        )
        self.assertEqual(list(reply.results), [True, True, False])
        self.assertEqual(reply.false_knowledge[0].attribute_name, "docked")

    def test_refused_update_changes_nothing(self):
        before = propositions()
        update = proxy("update", srv.KnowledgeUpdateService)
        self.assertFalse(update(ADD, fact("robot_at", ("v", "kenny"))).success)  # wrong arity
        self.assertFalse(update(ADD, fact("robot_is", ("v", "kenny"), ("wp", "wp1"))).success)
        bad_type = KnowledgeItem(
            knowledge_type=KnowledgeItem.INSTANCE, instance_type="robt", instance_name="r2"
        )
        self.assertFalse(update(ADD, bad_type).success)
        array = proxy("update_array", srv.KnowledgeUpdateServiceArray)
        self.assertFalse(
            array([REMOVE, ADD], [fact("docked", ("v", "kenny")), fact("dockd", ("v", "kenny"))]).success
        )
        self.assertEqual(propositions(), before)

    def test_update_array_publishes_the_caller(self):
        updates = queue.Queue()
        subscriber = rospy.Subscriber(KB + "status/update", StatusUpdate, updates.put)
        array = proxy("update_array", srv.KnowledgeUpdateServiceArray)
        deadline = rospy.Time.now() + rospy.Duration(10)
        message = None
        while message is None and rospy.Time.now() < deadline:  # until the subscription is connected
            self.assertTrue(array([ADD], [fact("visited", ("wp", "wp3"))]).success)
            with contextlib.suppress(queue.Empty):
                message = updates.get(timeout=0.5)
        subscriber.unregister()
        self.assertIsNotNone(message)
        self.assertEqual(message.last_update_client, rospy.get_name())
        self.assertIn(("visited", ["wp3"], False), propositions("visited"))

    def test_timed_knowledge_fires(self):
        stamp = rospy.Time.now() + rospy.Duration(0.5)
        self.assertTrue(
            call(
                "update", srv.KnowledgeUpdateService, ADD, fact("visited", ("wp", "wp4"), stamp=stamp)
            ).success
        )
        pending = call("state/timed_knowledge", srv.GetAttributeService, "visited").attributes
        self.assertEqual([(a.attribute_name, a.initial_time) for a in pending], [("visited", stamp)])
        deadline = rospy.Time.now() + rospy.Duration(10)
        while ("visited", ["wp4"], False) not in propositions("visited") and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        self.assertIn(("visited", ["wp4"], False), propositions("visited"))
        self.assertEqual(call("state/timed_knowledge", srv.GetAttributeService, "").attributes, [])

    def test_message_store_round_trip(self):
        pose = Pose(Point(1.5, -2.0, 0.0), Quaternion(0.0, 0.0, 0.7071, 0.7071))
        put = call("message_store/put", store_srv.MessageStorePut, "door1", *serialize_message(pose))
        self.assertTrue(put.success, put.message)
        got = call("message_store/get", store_srv.MessageStoreGet, "door1", "")
        self.assertTrue(got.found, got.message)
        again = deserialize_message(got.type, got.md5sum, got.data)
        self.assertIsInstance(again, Pose)
        self.assertEqual(again, pose)
        wrong = call("message_store/get", store_srv.MessageStoreGet, "door1", "std_msgs/String")
        self.assertFalse(wrong.found)
        self.assertIn("geometry_msgs/Pose", wrong.message)
        listed = call("message_store/list", store_srv.MessageStoreList, "")
        self.assertEqual((listed.names, listed.types), (["door1"], ["geometry_msgs/Pose"]))
        self.assertTrue(call("message_store/delete", store_srv.MessageStoreDelete, "door1").success)
        self.assertFalse(call("message_store/get", store_srv.MessageStoreGet, "door1", "").found)


if __name__ == "__main__":
    rospy.init_node("knowledge_base_services_tests")
    rostest.rosrun("plp_rosplan", "knowledge_base_services", KnowledgeBaseServices)
