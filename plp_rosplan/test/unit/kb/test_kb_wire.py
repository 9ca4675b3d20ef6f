"""The fast KB wire codec writes and reads exactly genpy's bytes (needs the built messages)."""

import random
from io import BytesIO

import pytest

msgs = pytest.importorskip("rosplan_knowledge_msgs.msg")
srvs = pytest.importorskip("rosplan_knowledge_msgs.srv")

from plp_rosplan.kb.convert import item_from_msg, item_to_msg
from plp_rosplan.kb.items import KnowledgeItem
from plp_rosplan.kb.wire import (
    ITEMS_CLIENT_SERVICE,
    ItemsAnswer,
    ItemsRequest,
    ItemsResponse,
    ItemsUpdate,
    QueryRequest,
    QueryResponse,
    UpdateRequest,
    WireError,
    decode_items,
    encode_items,
)
from plp_rosplan.pddl.rosplan_formulas import ExprToken, FormulaRef, Inequality


def genpy_bytes(message) -> bytes:
    buffer = BytesIO()
    message.serialize(buffer)
    return buffer.getvalue()


def random_items(seed: int, count: int) -> list[KnowledgeItem]:
    rng = random.Random(seed)
    words = ["", "p", "robot_at", "Wp0", "ünïcode", "x" * 40]

    def word():
        return rng.choice(words)

    def pairs(n):
        return tuple((word(), word()) for _ in range(n))

    def tokens():
        return tuple(
            ExprToken(
                rng.randrange(4),
                rng.choice([0.0, 1.5, -2e9]),
                FormulaRef(word(), pairs(rng.randrange(3))),
                rng.randrange(5),
                rng.randrange(3),
            )
            for _ in range(rng.randrange(4))
        )

    items = []
    for _ in range(count):
        plain = rng.random() < 0.5
        items.append(
            KnowledgeItem(
                rng.randrange(5),
                rng.choice([0, 1, 1_700_000_000_123_456_789]),
                rng.random() < 0.5,
                word(),
                word(),
                word(),
                pairs(rng.randrange(4)),
                rng.choice([0.0, 3.25, -1e-9]),
                rng.randrange(6),
                "" if plain else word(),
                () if plain else tokens(),
                Inequality()
                if plain
                else Inequality(rng.randrange(5), tokens(), tokens(), rng.random() < 0.5),
            )
        )
    return items


def test_encoding_is_genpys_byte_for_byte():
    items = random_items(1, 300)
    expected = genpy_bytes(srvs.GetAttributeServiceResponse([item_to_msg(i) for i in items]))
    assert genpy_bytes(ItemsResponse(items)) == expected


def test_decoding_reads_genpys_bytes():
    items = random_items(2, 300)
    data = genpy_bytes(srvs.KnowledgeQueryServiceRequest([item_to_msg(i) for i in items]))
    decoded, _spans, end = decode_items(data, 0)
    assert end == len(data)
    assert decoded == [item_from_msg(item_to_msg(i)) for i in items]
    request = QueryRequest().deserialize(data)
    assert request.items == decoded


def test_request_classes():
    item = random_items(3, 1)[0]
    data = genpy_bytes(srvs.KnowledgeUpdateServiceRequest(3, item_to_msg(item)))
    request = UpdateRequest().deserialize(data)
    assert (request.update_type, request.item) == (3, item_from_msg(item_to_msg(item)))
    items = random_items(4, 5)
    data = genpy_bytes(srvs.KnowledgeUpdateServiceArrayRequest([0, 2, 1], [item_to_msg(i) for i in items]))
    request = ItemsRequest().deserialize(data)
    assert list(request.update_type) == [0, 2, 1] and len(request.items) == 5


def test_the_clients_update_array_request_is_genpys_byte_for_byte():
    items = random_items(8, 200)
    kinds = [i % 3 for i in range(len(items))]
    expected = genpy_bytes(srvs.KnowledgeUpdateServiceArrayRequest(kinds, [item_to_msg(i) for i in items]))
    assert genpy_bytes(ItemsUpdate(list(zip(kinds, items)))) == expected


def test_the_clients_listing_answer_reads_genpys_bytes():
    items = random_items(9, 200)
    data = genpy_bytes(srvs.GetAttributeServiceResponse([item_to_msg(i) for i in items]))
    assert ItemsAnswer().deserialize(data).items == [item_from_msg(item_to_msg(i)) for i in items]
    assert (ITEMS_CLIENT_SERVICE._type, ITEMS_CLIENT_SERVICE._md5sum) == (
        srvs.GetAttributeService._type,
        srvs.GetAttributeService._md5sum,
    )
    with pytest.raises(WireError, match="malformed GetAttributeService answer"):
        ItemsAnswer().deserialize(data[:-3])


def test_query_response_echoes_false_items():
    items = random_items(5, 4)
    request = QueryRequest().deserialize(
        genpy_bytes(srvs.KnowledgeQueryServiceRequest([item_to_msg(i) for i in items]))
    )
    data = genpy_bytes(QueryResponse(request, [True, False, True, False]))
    reply = srvs.KnowledgeQueryServiceResponse()
    reply.deserialize(data)
    assert (reply.all_true, list(reply.results)) == (False, [True, False, True, False])
    assert [item_from_msg(m) for m in reply.false_knowledge] == [request.items[1], request.items[3]]
    everything = srvs.KnowledgeQueryServiceResponse()
    everything.deserialize(genpy_bytes(QueryResponse(request, [True] * 4)))
    assert everything.all_true and everything.false_knowledge == []


def test_truncated_bytes_are_a_wire_error():
    data = genpy_bytes(srvs.KnowledgeQueryServiceRequest([item_to_msg(i) for i in random_items(6, 3)]))
    with pytest.raises(WireError, match="malformed KnowledgeQueryService request"):
        QueryRequest().deserialize(data[:-7])


def test_encode_then_decode():
    items = random_items(7, 50)
    assert decode_items(encode_items(items), 0)[0] == items


def test_prebuilt_success_answers():
    from plp_rosplan.kb.wire import UPDATE_ARRAY_RESPONSES, UPDATE_RESPONSES

    for responses, cls in (
        (UPDATE_RESPONSES, srvs.KnowledgeUpdateServiceResponse),
        (UPDATE_ARRAY_RESPONSES, srvs.KnowledgeUpdateServiceArrayResponse),
    ):
        for value in (True, False):
            assert isinstance(responses[value], cls)
            assert genpy_bytes(responses[value]) == genpy_bytes(cls(value))
