#!/usr/bin/env python3
"""Nodes roslaunch started through the fork server (node_start.test): the node process is a child
of the fork server, not of roslaunch, and still has the namespace, remapping and parameters its
launch file gave it; the node told to start in its own process was not forked."""

import unittest
import xmlrpc.client
from pathlib import Path

import rosgraph
import rospy
from rosplan_knowledge_msgs.srv import GetDomainNameService

import rostest

FORK_SERVER = "plp_rosplan.node_start.fork_server"


def node_pid(name: str) -> int:
    uri = rosgraph.Master("/node_start_client").lookupNode(name)
    code, message, pid = xmlrpc.client.ServerProxy(uri).getPid("/node_start_client")
    assert code == 1, message
    return int(pid)


def parent_command(pid: int) -> str:
    parent = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1]
    return Path(f"/proc/{parent}/cmdline").read_bytes().replace(b"\0", b" ").decode()


class NodeStartTests(unittest.TestCase):
    def test_a_launched_node_is_forked_by_the_fork_server(self):
        rospy.wait_for_service("/renamed/domain_name", timeout=30)
        self.assertIn(FORK_SERVER, parent_command(node_pid("/robot1/rosplan_knowledge_base")))

    def test_the_forked_node_has_its_namespace_remapping_and_parameters(self):
        rospy.wait_for_service("/renamed/domain_name", timeout=30)
        reply = rospy.ServiceProxy("/renamed/domain_name", GetDomainNameService)()
        self.assertEqual(reply.domain_name, "driverlog-simple")
        services = {name for name, _ in rosgraph.Master("/node_start_client").getSystemState()[2]}
        self.assertIn("/robot1/rosplan_knowledge_base/domain/types", services)
        self.assertNotIn("/robot1/rosplan_knowledge_base/domain/name", services)

    def test_the_node_told_to_start_in_its_own_process_is_not_forked(self):
        rospy.wait_for_service("/kb_in_its_own_process/domain/name", timeout=30)
        reply = rospy.ServiceProxy("/kb_in_its_own_process/domain/name", GetDomainNameService)()
        self.assertEqual(reply.domain_name, "turtlebot")
        command = parent_command(node_pid("/kb_in_its_own_process"))
        self.assertNotIn(FORK_SERVER, command)
        self.assertRegex(command, r"/(roslaunch|rostest) ", "started by the launch itself")


if __name__ == "__main__":
    rospy.init_node("node_start_client")
    rostest.rosrun("plp_rosplan", "node_start_client", NodeStartTests)
