#!/usr/bin/env python3
"""ROSPlan's KnowledgeBaseTests (ROSPlan's own knowledge-base test suite), assertion for assertion.

The original gtest suite runs its tests in order on one KB, each finding what the ones before left.
Here the domain and state queries read a KB that nothing changes (the amazon problem as loaded), and
each test that changes a KB starts from an empty second one and makes what it checks itself.
"""

import unittest

import rospy
from diagnostic_msgs.msg import KeyValue
from rosplan_knowledge_msgs import srv
from rosplan_knowledge_msgs.msg import KnowledgeItem
from std_srvs.srv import Empty

import rostest

KB = "/rosplan_knowledge_base/"
CHANGED_KB = "/changed_knowledge_base/"  # the same domain and problem, for the tests that change it


def call(name, service_type, *args, kb=KB):
    rospy.wait_for_service(kb + name, timeout=20)
    return rospy.ServiceProxy(kb + name, service_type)(*args)


def change(name, service_type, *args):
    return call(name, service_type, *args, kb=CHANGED_KB)


def instance(type_name, name):
    return KnowledgeItem(knowledge_type=KnowledgeItem.INSTANCE, instance_type=type_name, instance_name=name)


class KnowledgeBaseTests(unittest.TestCase):
    def test_domain_name(self):
        self.assertEqual(call("domain/name", srv.GetDomainNameService).domain_name, "driverlog-simple")

    def test_domain_functions(self):
        self.assertEqual(call("domain/functions", srv.GetDomainAttributeService).items, [])

    def test_domain_predicates(self):
        items = call("domain/predicates", srv.GetDomainAttributeService).items
        self.assertEqual([p.name for p in items], ["at", "in", "link", "path"])
        self.assertEqual(
            [(kv.key, kv.value) for kv in items[0].typed_parameters],
            [("item", "locatable"), ("loc", "place")],
        )

    def test_domain_operators(self):
        operators = call("domain/operators", srv.GetDomainOperatorService).operators
        self.assertEqual(
            [o.name for o in operators],
            ["load-truck", "unload-truck", "board-truck", "get-out", "drive-truck", "walk"],
        )

    def test_domain_types(self):
        reply = call("domain/types", srv.GetDomainTypeService)
        self.assertEqual(reply.types, ["place", "locatable", "driver", "truck", "item"])
        self.assertEqual(reply.super_types, ["object", "object", "locatable", "locatable", "locatable"])

    def test_operator_details(self):
        reply = call("domain/operator_details", srv.GetDomainOperatorDetailsService, "load-truck")
        self.assertEqual(reply.op.formula.name, "load-truck")

    def test_predicate_details(self):
        reply = call("domain/predicate_details", srv.GetDomainPredicateDetailsService, "path")
        self.assertEqual(reply.predicate.name, "path")

    def test_instances(self):
        reply = call("state/instances", srv.GetInstanceService, "place", False, False)
        self.assertEqual(reply.instances, ["home", "amazon", "london", "myhouse"])

    def test_functions(self):
        self.assertEqual(call("state/functions", srv.GetAttributeService, "link").attributes, [])

    def test_propositions(self):
        attributes = call("state/propositions", srv.GetAttributeService, "link").attributes
        self.assertEqual(len(attributes), 4)
        self.assertTrue(all(a.attribute_name == "link" for a in attributes))

    def test_goals_ignore_the_filter(self):
        for name in ("at", "", "dgfhfhjfgh"):
            goals = call("state/goals", srv.GetAttributeService, name).attributes
            self.assertEqual(goals[0].attribute_name, "at")

    def test_metric(self):
        self.assertEqual(call("state/metric", srv.GetMetricService).metric.attribute_name, "")

    def test_timed_knowledge(self):
        self.assertEqual(call("state/timed_knowledge", srv.GetAttributeService, "at").attributes, [])

    # The tests below change CHANGED_KB, and start by emptying it.

    def add(self, *items):
        add = srv.KnowledgeUpdateServiceArrayRequest.ADD_KNOWLEDGE
        return change("update_array", srv.KnowledgeUpdateServiceArray, [add] * len(items), list(items))

    def test_clear(self):
        change("clear", Empty)
        goal = KnowledgeItem(
            knowledge_type=KnowledgeItem.FACT,
            attribute_name="at",
            values=[KeyValue("item", "truck"), KeyValue("loc", "home")],
        )
        self.assertTrue(self.add(instance("truck", "truck"), instance("place", "home")).success)
        add_goal = srv.KnowledgeUpdateServiceRequest.ADD_GOAL
        self.assertTrue(change("update", srv.KnowledgeUpdateService, add_goal, goal).success)
        self.assertEqual(len(change("state/goals", srv.GetAttributeService, "").attributes), 1)
        change("clear", Empty)
        self.assertEqual(change("state/goals", srv.GetAttributeService, "").attributes, [])
        self.assertEqual(change("state/instances", srv.GetInstanceService, "", False, False).instances, [])

    def test_update_instance(self):
        change("clear", Empty)
        reply = change(
            "update",
            srv.KnowledgeUpdateService,
            srv.KnowledgeUpdateServiceRequest.ADD_KNOWLEDGE,
            instance("driver", "martin"),
        )
        self.assertTrue(reply.success)
        self.assertEqual(
            change("state/instances", srv.GetInstanceService, "driver", False, False).instances, ["martin"]
        )

    def test_update_array(self):
        change("clear", Empty)
        reply = self.add(instance("driver", "Martin"), instance("place", "home"), instance("place", "london"))
        self.assertTrue(reply.success)
        self.assertEqual(
            change("state/instances", srv.GetInstanceService, "place", False, False).instances,
            ["home", "london"],
        )

    def test_query_state(self):
        change("clear", Empty)
        self.assertTrue(self.add(instance("driver", "Martin"), instance("place", "home")).success)
        reply = change(
            "query_state",
            srv.KnowledgeQueryService,
            [instance("driver", "Martin"), instance("place", "home"), instance("driver", "Jonas")],
        )
        self.assertFalse(reply.all_true)
        self.assertEqual(list(reply.results), [True, True, False])
        self.assertEqual(reply.false_knowledge[0].instance_name, "Jonas")


if __name__ == "__main__":
    rospy.init_node("knowledge_base_tests")
    rostest.rosrun("plp_rosplan", "knowledge_base_tests", KnowledgeBaseTests)
