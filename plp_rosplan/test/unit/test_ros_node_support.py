"""Waiting for services at start-up, against a stand-in master speaking the master's XML-RPC
lookupService (no ROS master needed): it returns once the master knows every service, and names
those still missing when it gives up."""

from __future__ import annotations

import threading
from xmlrpc.server import SimpleXMLRPCServer

import pytest
import rospy

from plp_rosplan import ros_node_support


class StandInMaster:
    """Knows a service once it has been asked about it ``unknown_for`` times."""

    def __init__(self, unknown_for: dict[str, int]) -> None:
        self.unknown_for = unknown_for
        self.asked: list[str] = []
        self.server = SimpleXMLRPCServer(("127.0.0.1", 0), logRequests=False, allow_none=True)
        self.server.register_function(self.lookupService, "lookupService")
        self.uri = f"http://127.0.0.1:{self.server.server_address[1]}/"
        threading.Thread(target=self.server.serve_forever, daemon=True).start()

    def lookupService(self, caller: str, service: str):  # the master API's name
        self.asked.append(service)
        if self.unknown_for.get(service, 0) > 0:
            self.unknown_for[service] -= 1
            return -1, f"no provider for {service}", ""
        return 1, "", "rosrpc://somewhere:1234"


@pytest.fixture
def master(monkeypatch):
    started: list[StandInMaster] = []

    def make(unknown_for: dict[str, int]) -> StandInMaster:
        stand_in = StandInMaster(unknown_for)
        monkeypatch.setenv("ROS_MASTER_URI", stand_in.uri)
        started.append(stand_in)
        return stand_in

    yield make
    for stand_in in started:
        stand_in.server.shutdown()
        stand_in.server.server_close()


def test_it_returns_once_every_service_is_registered(master):
    stand_in = master({"/planner/plan": 3, "/kb/query": 1})
    ros_node_support.wait_for_services(["/planner/plan", "/kb/query"], timeout=10.0)
    assert stand_in.asked.count("/planner/plan") == 4
    assert stand_in.asked.count("/kb/query") == 2, "a service found is not asked about again"


def test_it_names_the_services_still_missing_when_it_gives_up(master):
    master({"/planner/plan": 10**6})
    with pytest.raises(
        rospy.ROSException, match=r"^timeout after 0.1 s waiting for the services /planner/plan$"
    ):
        ros_node_support.wait_for_services(["/planner/plan", "/kb/query"], timeout=0.1)
