#!/usr/bin/env python3
"""ROSPlan's KnowledgeBaseTests (ROSPlan's own knowledge-base test suite), assertion for assertion.

The tests run in order and share the KB's state, as the original gtest suite does.
"""

import unittest

import rospy
from rosplan_knowledge_msgs import srv
from rosplan_knowledge_msgs.msg import KnowledgeItem
from std_srvs.srv import Empty

import rostest

KB = "/rosplan_knowledge_base/"


def call(name, service_type, *args):
    rospy.wait_for_service(KB + name, timeout=20)
    return rospy.ServiceProxy(KB + name, service_type)(*args)


def instance(type_name, name):
    return KnowledgeItem(knowledge_type=KnowledgeItem.INSTANCE, instance_type=type_name, instance_name=name)


class KnowledgeBaseTests(unittest.TestCase):
    def test_01_domain_name(self):
        self.assertEqual(call("domain/name", srv.GetDomainNameService).domain_name, "driverlog-simple")

    def test_02_domain_functions(self):
        self.assertEqual(call("domain/functions", srv.GetDomainAttributeService).items, [])

    def test_03_domain_predicates(self):
        items = call("domain/predicates", srv.GetDomainAttributeService).items
        self.assertEqual([p.name for p in items], ["at", "in", "link", "path"])
        self.assertEqual(
            [(kv.key, kv.value) for kv in items[0].typed_parameters],
            [("item", "locatable"), ("loc", "place")],
        )

    def test_04_domain_operators(self):
        operators = call("domain/operators", srv.GetDomainOperatorService).operators
        self.assertEqual(
            [o.name for o in operators],
            ["load-truck", "unload-truck", "board-truck", "get-out", "drive-truck", "walk"],
        )

    def test_05_domain_types(self):
        reply = call("domain/types", srv.GetDomainTypeService)
        self.assertEqual(reply.types, ["place", "locatable", "driver", "truck", "item"])
        self.assertEqual(reply.super_types, ["object", "object", "locatable", "locatable", "locatable"])

    def test_06_operator_details(self):
        reply = call("domain/operator_details", srv.GetDomainOperatorDetailsService, "load-truck")
        self.assertEqual(reply.op.formula.name, "load-truck")

    def test_07_predicate_details(self):
        reply = call("domain/predicate_details", srv.GetDomainPredicateDetailsService, "path")
        self.assertEqual(reply.predicate.name, "path")

    def test_08_instances(self):
        reply = call("state/instances", srv.GetInstanceService, "place", False, False)
        self.assertEqual(reply.instances, ["home", "amazon", "london", "myhouse"])

    def test_09_functions(self):
        self.assertEqual(call("state/functions", srv.GetAttributeService, "link").attributes, [])

    def test_10_propositions(self):
        attributes = call("state/propositions", srv.GetAttributeService, "link").attributes
        self.assertEqual(len(attributes), 4)
        self.assertTrue(all(a.attribute_name == "link" for a in attributes))

    def test_11_goals_ignore_the_filter(self):
        for name in ("at", "", "dgfhfhjfgh"):
            goals = call("state/goals", srv.GetAttributeService, name).attributes
            self.assertEqual(goals[0].attribute_name, "at")

    def test_12_metric(self):
        self.assertEqual(call("state/metric", srv.GetMetricService).metric.attribute_name, "")

    def test_13_timed_knowledge(self):
        self.assertEqual(call("state/timed_knowledge", srv.GetAttributeService, "at").attributes, [])

    def test_14_clear(self):
        call("clear", Empty)
        self.assertEqual(call("state/goals", srv.GetAttributeService, "").attributes, [])

    def test_15_update_instance(self):
        reply = call(
            "update",
            srv.KnowledgeUpdateService,
            srv.KnowledgeUpdateServiceRequest.ADD_KNOWLEDGE,
            instance("driver", "martin"),
        )
        self.assertTrue(reply.success)
        self.assertEqual(
            call("state/instances", srv.GetInstanceService, "driver", False, False).instances, ["martin"]
        )

    def test_16_update_array(self):
        add = srv.KnowledgeUpdateServiceArrayRequest.ADD_KNOWLEDGE
        reply = call(
            "update_array",
            srv.KnowledgeUpdateServiceArray,
            [add, add, add],
            [instance("driver", "Martin"), instance("place", "home"), instance("place", "london")],
        )
        self.assertTrue(reply.success)

    def test_17_query_state(self):
        reply = call(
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
