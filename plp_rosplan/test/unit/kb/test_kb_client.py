"""The typed KB client over fake service proxies: what it sends, what it returns, when it tries again
(rospy and the messages are needed, no master)."""

from dataclasses import replace
from io import BytesIO

import pytest

rospy = pytest.importorskip("rospy")

import roslib.message
from rosplan_knowledge_msgs import srv as ks
from rospy.exceptions import TransportTerminated
from std_msgs.msg import Float64

from plp_rosplan import srv as ps
from plp_rosplan.kb import kb_client
from plp_rosplan.kb.convert import details_to_msg, item_to_msg, serialize_message
from plp_rosplan.kb.items import ADD_KNOWLEDGE, REMOVE_KNOWLEDGE, fact, function
from plp_rosplan.kb.kb_client import KnowledgeBaseClient
from plp_rosplan.kb.kb_services import KnowledgeBaseError
from plp_rosplan.pddl.details import operator_details
from plp_rosplan.pddl.model import Constant, Variable
from plp_rosplan.pddl.reader import read_domain

SHOP = """
(define (domain Shop)
  (:requirements :strips :typing)
  (:types robot place)
  (:constants Dock - place)
  (:predicates (at ?r - robot ?p - place) (charged ?r - robot))
  (:action recharge
     :parameters (?r - robot)
     :precondition (at ?r Dock)
     :effect (charged ?r)))
"""


def wire(message) -> bytes:
    buffer = BytesIO()
    message.serialize(buffer)
    return buffer.getvalue()


class FakeServices:
    """Stands in for ``rospy.ServiceProxy``: each service answers with a handler of the test.  Requests
    and answers travel as bytes, read as the KB and the client read them, so the wire codec is used."""

    def __init__(self):
        self.handlers = {}
        self.requests: list[tuple[str, tuple]] = []
        self.opened: list[str] = []
        self.closed: list[str] = []

    def __call__(self, name, service_class, persistent=False):
        assert persistent, "every KB connection is persistent"
        self.opened.append(name)
        services = self
        generated = roslib.message.get_service_class(service_class._type)

        class Proxy:
            def __call__(self, *args):
                given = args[0] if len(args) == 1 and hasattr(args[0], "_md5sum") else None
                request = given if given is not None else service_class._request_class(*args)
                received = generated._request_class().deserialize(wire(request))
                fields = tuple(getattr(received, slot) for slot in received.__slots__)
                services.requests.append((name, fields))
                answer = services.handlers[name](*fields)
                return service_class._response_class().deserialize(wire(answer))

            def close(self):
                services.closed.append(name)

        return Proxy()


@pytest.fixture
def services(monkeypatch):
    fake = FakeServices()
    monkeypatch.setattr(kb_client.rospy, "ServiceProxy", fake)
    return fake


@pytest.fixture
def kb(services):
    return KnowledgeBaseClient("/shop_kb/", replace(kb_client.ROS_RETRY, deadline=1.0))


def refusal(name: str) -> rospy.ServiceException:
    return rospy.ServiceException(f"service [{name}] responded with an error: b'error processing request'")


def test_operator_details_come_back_with_their_constants(kb, services):
    details = operator_details(read_domain(SHOP, "shop.pddl"), "recharge")
    services.handlers["/shop_kb/domain/operator_details"] = lambda name: (
        ks.GetDomainOperatorDetailsServiceResponse(details_to_msg(details))
    )
    got = kb.operator("recharge")
    assert services.requests == [("/shop_kb/domain/operator_details", ("recharge",))]
    (condition,) = got.at_start_simple_condition
    assert condition.name == "at"
    assert condition.terms == (Variable("?r"), Constant("dock"))


def test_an_unknown_operator_is_a_refusal_asked_once(kb, services):
    def unknown(name):
        raise refusal("/shop_kb/domain/operator_details")

    services.handlers["/shop_kb/domain/operator_details"] = unknown
    with pytest.raises(KnowledgeBaseError) as caught:
        kb.operator("fly")
    assert caught.value.refused
    assert caught.value.service == "/shop_kb/domain/operator_details"
    assert len(services.requests) == 1


def test_update_array_sends_kinds_and_items_and_raises_when_refused(kb, services):
    answers = iter([True, False])
    services.handlers["/shop_kb/update_array"] = lambda kinds, items: ks.KnowledgeUpdateServiceArrayResponse(
        next(answers)
    )
    updates = [(REMOVE_KNOWLEDGE, fact("at", "kenny", "Dock")), (ADD_KNOWLEDGE, fact("charged", "kenny"))]
    kb.update_array(updates)
    kinds, items = services.requests[0][1]
    assert list(kinds) == [REMOVE_KNOWLEDGE, ADD_KNOWLEDGE]
    assert items == [item_to_msg(item) for _, item in updates]
    with pytest.raises(KnowledgeBaseError) as caught:
        kb.update_array(updates)
    assert caught.value.refused
    assert str(caught.value) == (
        "/shop_kb/update_array: 2 update(s) refused, nothing changed (the knowledge base logs why)"
    )


def test_a_refused_single_update_says_which_item(kb, services):
    services.handlers["/shop_kb/update"] = lambda kind, item: ks.KnowledgeUpdateServiceResponse(False)
    with pytest.raises(KnowledgeBaseError, match=r"\(charged kenny\) refused"):
        kb.update(ADD_KNOWLEDGE, fact("charged", "kenny"))


def test_goals_and_queries_speak_core_items(kb, services):
    goal = fact("charged", ("r", "kenny"))
    services.handlers["/shop_kb/state/goals"] = lambda name: ks.GetAttributeServiceResponse(
        [item_to_msg(goal)]
    )
    services.handlers["/shop_kb/query_state"] = lambda items: ks.KnowledgeQueryServiceResponse(
        False, [False] * len(items), items
    )
    assert kb.goals() == [goal]
    assert kb.query(kb.goals()) == [False]
    assert services.requests[-1] == ("/shop_kb/query_state", ([item_to_msg(goal)],))


def test_instances_send_rosplans_request_defaults_unless_asked(kb, services):
    services.handlers["/shop_kb/state/instances"] = lambda *request: ks.GetInstanceServiceResponse(["kenny"])
    assert kb.instances("robot") == ["kenny"]
    kb.instances("robot", include_constants=True, include_subtypes=True)
    assert [args for _, args in services.requests] == [("robot", False, False), ("robot", True, True)]


def test_function_values_are_core_items(kb, services):
    energy = function("energy", ("r", "kenny"), value=7.5)
    services.handlers["/shop_kb/state/functions"] = lambda name: ks.GetAttributeServiceResponse(
        [item_to_msg(energy)]
    )
    assert kb.function_values("energy") == [energy]


def test_the_message_store_round_trips_a_message(kb, services):
    stored: dict[str, tuple[str, str, bytes]] = {}

    def put(name, type_name, md5sum, data):
        stored[name] = (type_name, md5sum, data)
        return ps.MessageStorePutResponse(True, "")

    def get(name, type_name):
        if name not in stored:
            return ps.MessageStoreGetResponse(False, "", "", b"", f"nothing stored under '{name}'")
        return ps.MessageStoreGetResponse(True, *stored[name], "")

    services.handlers["/shop_kb/message_store/put"] = put
    services.handlers["/shop_kb/message_store/get"] = get
    services.handlers["/shop_kb/message_store/list"] = lambda type_name: ps.MessageStoreListResponse(
        list(stored), [t for t, _, _ in stored.values()]
    )
    services.handlers["/shop_kb/message_store/delete"] = lambda name: ps.MessageStoreDeleteResponse(
        stored.pop(name, None) is not None
    )
    kb.put_message("battery", Float64(0.8))
    assert stored["battery"] == serialize_message(Float64(0.8))
    assert kb.get_message("battery") == Float64(0.8)
    assert kb.get_message("nothing") is None
    assert kb.list_messages() == [("battery", "std_msgs/Float64")]
    assert kb.delete_message("battery") and not kb.delete_message("battery")


def test_a_refused_put_carries_the_stores_reason(kb, services):
    services.handlers["/shop_kb/message_store/put"] = lambda *request: ps.MessageStorePutResponse(
        False, "disk full"
    )
    with pytest.raises(KnowledgeBaseError, match="message_store/put: disk full"):
        kb.put_message("battery", Float64(0.8))


def test_a_broken_connection_is_dropped_and_the_call_made_again(kb, services):
    answers = iter(["lost", "answer"])

    def restarting(*request):
        if next(answers) == "lost":
            try:
                raise TransportTerminated("connection closed by the KB")
            except TransportTerminated as error:
                raise rospy.ServiceException(f"transport error completing service call: {error}")  # noqa: B904
        return ks.GetDomainNameServiceResponse("shop")

    services.handlers["/shop_kb/domain/name"] = restarting
    assert kb.domain_name() == "shop"
    assert services.opened == ["/shop_kb/domain/name"] * 2
    assert services.closed == ["/shop_kb/domain/name"]


def test_later_calls_reuse_the_connection(kb, services):
    services.handlers["/shop_kb/domain/name"] = lambda: ks.GetDomainNameServiceResponse("shop")
    kb.domain_name()
    kb.domain_name()
    assert services.opened == ["/shop_kb/domain/name"]


def test_a_real_call_without_a_master_is_tried_until_the_deadline(monkeypatch):
    """rospy's own exception chain (a failed master lookup), not a fake: classified transient."""
    monkeypatch.setenv("ROS_MASTER_URI", "http://127.0.0.1:9")  # nothing listens on the discard port
    kb = KnowledgeBaseClient("nowhere_kb", replace(kb_client.ROS_RETRY, deadline=0.3))
    with pytest.raises(KnowledgeBaseError) as caught:
        kb.domain_name()
    assert not caught.value.refused
    assert caught.value.service == "/nowhere_kb/domain/name"
    assert caught.value.reason.startswith("no answer within 0.3 s, is the knowledge base running?")
