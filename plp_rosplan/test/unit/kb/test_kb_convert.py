"""Message <-> core conversions and the message-store codec (needs the built messages, no master)."""

import pytest

msgs = pytest.importorskip("rosplan_knowledge_msgs.msg")

from geometry_msgs.msg import Point, Pose, Quaternion
from kb_fixtures import fixture

from plp_rosplan.kb.convert import (
    deserialize_message,
    details_to_msg,
    item_from_msg,
    item_to_msg,
    operator_details_from_msg,
    serialize_message,
)
from plp_rosplan.kb.items import EXPRESSION, INEQUALITY, KnowledgeItem, fact
from plp_rosplan.pddl.details import operator_details
from plp_rosplan.pddl.reader import read_domain_file
from plp_rosplan.pddl.rosplan_formulas import (
    CONSTANT,
    FUNCTION,
    GREATER,
    OPERATOR,
    SUB,
    ExprToken,
    FormulaRef,
    Inequality,
)


@pytest.mark.parametrize(
    "item",
    [
        fact(
            "robot_at", ("v", "kenny"), ("wp", "wp0"), negative=True, initial_time=1_700_000_000_123_456_789
        ),
        KnowledgeItem(
            INEQUALITY,
            ineq=Inequality(
                GREATER,
                (
                    ExprToken(OPERATOR, op=SUB),
                    ExprToken(FUNCTION, function=FormulaRef("f", (("r", "a"),))),
                    ExprToken(CONSTANT, constant=2.5),
                ),
                (ExprToken(CONSTANT, constant=1.0),),
            ),
        ),
        KnowledgeItem(EXPRESSION, optimization="minimize", expr=(ExprToken(CONSTANT, constant=3.0),)),
        KnowledgeItem(2, attribute_name="energy", values=(("r", "r1"),), function_value=4.5, assign_op=3),
    ],
)
def test_items_survive_a_round_trip_through_messages(item):
    msg = item_to_msg(item)
    assert isinstance(msg, msgs.KnowledgeItem)
    from io import BytesIO

    buffer = BytesIO()
    msg.serialize(buffer)  # the fast constructor builds a complete message
    decoded = msgs.KnowledgeItem()
    decoded.deserialize(buffer.getvalue())
    assert item_from_msg(decoded) == item


def test_stamps_are_exact_nanoseconds():
    msg = item_to_msg(fact("p", initial_time=1_700_000_000_999_999_999))
    assert (msg.initial_time.secs, msg.initial_time.nsecs) == (1_700_000_000, 999_999_999)


def test_operator_details_message_round_trip():
    domain = read_domain_file(fixture("rich/domain.pddl"))
    for action in domain.actions:
        details = operator_details(domain, action.name)
        msg = details_to_msg(details)
        assert msg.formula.name == action.name
        back = operator_details_from_msg(msg)
        lists = [n for n in msgs.DomainOperator.__slots__ if n != "formula"]
        assert {n: getattr(back, n) for n in lists} == {n: getattr(details, n) for n in lists}


def test_a_ppddl_operator_carries_its_outcomes_over_ros():
    domain = read_domain_file(fixture("../planning_corpus/ppddl_doors/domain.ppddl"))
    details = operator_details(domain, "goto_waypoint")
    msg = details_to_msg(details)
    assert [p.probability.tokens[0].constant for p in msg.probabilistic_effects] == [0.9, 0.1]
    assert [f.name for f in msg.probabilistic_effects[0].add_effects] == ["robot_at", "visited"]
    assert msg.probabilistic_effects[1].del_effects[0].name == "battery_ok"
    assert operator_details_from_msg(msg).probabilistic_effects == details.probabilistic_effects


def test_message_store_codec_keeps_type_and_md5():
    pose = Pose(Point(1.0, 2.0, 3.0), Quaternion(0.0, 0.0, 0.0, 1.0))
    type_name, md5, data = serialize_message(pose)
    assert type_name == "geometry_msgs/Pose" and md5 == Pose._md5sum
    again = deserialize_message(type_name, md5, data)
    assert isinstance(again, Pose) and again == pose
    with pytest.raises(ValueError, match="local definition has"):
        deserialize_message(type_name, "0" * 32, data)
    with pytest.raises(ValueError, match="unknown message type 'nowhere_msgs/Thing'"):
        deserialize_message("nowhere_msgs/Thing", md5, data)
    with pytest.raises(ValueError, match="not a valid"):
        deserialize_message(type_name, md5, data[:10])
