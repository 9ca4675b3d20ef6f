"""ROS wire codec for the KB's busy services: serialized bytes <-> core items, without genpy objects.

genpy builds a full message object tree for every ``KnowledgeItem`` it decodes (an ``ExprComposite``
and a ``DomainInequality`` with two more each), which makes it, not the KB, the cost of
``update_array`` and ``state/propositions``: decoding 1,000 items takes genpy about 15 ms, this codec
a fraction of that.  The request and response classes below subclass the generated ones (same
``_type`` and ``_md5sum``, so clients see no difference) and replace only ``deserialize`` /
``serialize``; rospy creates requests with ``request_class()`` and writes responses with
``serialize(buffer)``, which is all these classes implement.  The client's side has the mirror
image: an ``update_array`` request written from core updates and a ``GetAttributeService`` answer
read into core items (:mod:`plp_rosplan.kb.kb_client`).  ``test_kb_wire`` checks the bytes against
genpy's for every field.

Layout (ROS serialization, little-endian): ``KnowledgeItem`` = uint8 knowledge_type, time (uint32
secs, uint32 nsecs), bool is_negative, string instance_type, string instance_name, string
attribute_name, KeyValue[] values, float64 function_value, uint8 assign_op, string optimization,
ExprComposite expr, DomainInequality ineq (uint8, ExprComposite, ExprComposite, bool).  A string or
array is a uint32 length followed by its content; strings are UTF-8.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Iterable, Sequence
from typing import IO, Any, TypeVar

from rosplan_knowledge_msgs.srv import (
    GetAttributeService,
    GetAttributeServiceResponse,
    KnowledgeQueryServiceRequest,
    KnowledgeQueryServiceResponse,
    KnowledgeUpdateServiceArrayRequest,
    KnowledgeUpdateServiceArrayResponse,
    KnowledgeUpdateServiceRequest,
    KnowledgeUpdateServiceResponse,
)

from plp_rosplan.kb.items import KnowledgeItem
from plp_rosplan.pddl.rosplan_formulas import ExprToken, FormulaRef, Inequality

_NS = 1_000_000_000
_HEAD = struct.Struct("<BIIB")  # knowledge_type, secs, nsecs, is_negative
_HEAD_LEN = struct.Struct("<BIIBI")  # the same + the length of instance_type
_U32 = struct.Struct("<I")
_VALUE_OP = struct.Struct("<dB")  # function_value, assign_op
_TOKEN_HEAD = struct.Struct("<Bd")  # expr_type, constant
_TOKEN_TAIL = struct.Struct("<BB")  # op, special_type
_DEFAULT_INEQUALITY = Inequality()
# optimization "", expr [], ineq (0, [], [], false): the tail of nearly every FACT and FUNCTION.
_PLAIN_TAIL = bytes(4 + 4 + 1 + 4 + 4 + 1)
_PLAIN = len(_PLAIN_TAIL)
_EMPTY = b"\x00\x00\x00\x00"


_Unpack = Callable[[bytes, int], tuple[Any, ...]]
_Request = TypeVar("_Request")


class WireError(ValueError):
    """Bytes that are not a serialized message of the expected type."""


# ---------------------------------------------------------------- decoding


def _string(data: bytes, pos: int) -> tuple[str, int]:
    (size,) = _U32.unpack_from(data, pos)
    pos += 4
    end = pos + size
    if end > len(data):
        raise WireError(f"string of {size} bytes runs past the end of the message")
    return (data[pos:end].decode("utf-8", "replace") if size else ""), end


def _pairs(data: bytes, pos: int) -> tuple[tuple[tuple[str, str], ...], int]:
    (count,) = _U32.unpack_from(data, pos)
    pos += 4
    out = []
    for _ in range(count):
        key, pos = _string(data, pos)
        value, pos = _string(data, pos)
        out.append((key, value))
    return tuple(out), pos


def _tokens(data: bytes, pos: int) -> tuple[tuple[ExprToken, ...], int]:
    (count,) = _U32.unpack_from(data, pos)
    pos += 4
    out = []
    for _ in range(count):
        kind, constant = _TOKEN_HEAD.unpack_from(data, pos)
        name, pos = _string(data, pos + 9)
        params, pos = _pairs(data, pos)
        op, special = _TOKEN_TAIL.unpack_from(data, pos)
        pos += 2
        out.append(ExprToken(kind, constant, FormulaRef(name, params), op, special))
    return tuple(out), pos


def decode_item(
    data: bytes,
    pos: int,
    _u32: _Unpack = _U32.unpack_from,
    _head: _Unpack = _HEAD_LEN.unpack_from,
    _value_op: _Unpack = _VALUE_OP.unpack_from,
) -> tuple[KnowledgeItem, int]:
    # Strings are read inline: this runs once per item of every busy request.  A length that runs
    # past the end leaves pos beyond the data, and the next fixed-size read raises.
    kind, secs, nsecs, negative, size = _head(data, pos)
    pos += 14
    if size == 0 and data[pos : pos + 4] == _EMPTY:  # no instance_type / instance_name: a FACT or FUNCTION
        itype = iname = ""
        pos += 4
    else:
        itype = data[pos : pos + size].decode("utf-8", "replace")
        pos += size
        (size,) = _u32(data, pos)
        pos += 4
        iname = data[pos : pos + size].decode("utf-8", "replace")
        pos += size
    (size,) = _u32(data, pos)
    pos += 4
    attribute = data[pos : pos + size].decode("utf-8", "replace")
    pos += size
    (count,) = _u32(data, pos)
    pos += 4
    values = []
    for _ in range(count):
        (size,) = _u32(data, pos)
        pos += 4
        key = data[pos : pos + size].decode("utf-8", "replace") if size else ""
        pos += size
        (size,) = _u32(data, pos)
        pos += 4
        values.append((key, data[pos : pos + size].decode("utf-8", "replace") if size else ""))
        pos += size
    value, op = _value_op(data, pos)
    pos += 9
    expr: tuple[ExprToken, ...]
    if data[pos : pos + _PLAIN] == _PLAIN_TAIL:
        optimization, expr, ineq = "", (), _DEFAULT_INEQUALITY
        pos += _PLAIN
    else:
        optimization, pos = _string(data, pos)
        expr, pos = _tokens(data, pos)
        comparison = data[pos]
        lhs, pos = _tokens(data, pos + 1)
        rhs, pos = _tokens(data, pos)
        grounded = bool(data[pos])
        pos += 1
        ineq = (
            Inequality(comparison, lhs, rhs, grounded)
            if (comparison or lhs or rhs or grounded)
            else _DEFAULT_INEQUALITY
        )
    return KnowledgeItem(
        kind,
        secs * _NS + nsecs,
        bool(negative),
        itype,
        iname,
        attribute,
        tuple(values),
        value,
        op,
        optimization,
        expr,
        ineq,
    ), pos


def decode_items(data: bytes, pos: int) -> tuple[list[KnowledgeItem], list[tuple[int, int]], int]:
    """A ``KnowledgeItem[]``: the items, the byte span of each (to echo them back), the end."""
    (count,) = _U32.unpack_from(data, pos)
    pos += 4
    items, spans = [], []
    for _ in range(count):
        item, end = decode_item(data, pos)
        items.append(item)
        spans.append((pos, end))
        pos = end
    return items, spans, pos


def _decoding(
    what: str,
) -> Callable[[Callable[[_Request, bytes], _Request]], Callable[[_Request, bytes], _Request]]:
    """Turn the struct/index errors of truncated or garbled bytes into one WireError."""

    def wrap(function: Callable[[_Request, bytes], _Request]) -> Callable[[_Request, bytes], _Request]:
        def decode(self: _Request, data: bytes) -> _Request:
            try:
                return function(self, data)
            except (struct.error, IndexError, WireError) as exc:
                raise WireError(f"malformed {what}: {exc}") from exc

        return decode

    return wrap


# ---------------------------------------------------------------- encoding


def _put_string(out: list, text: str) -> None:
    if text:
        raw = text.encode("utf-8")
        out.append(_U32.pack(len(raw)))
        out.append(raw)
    else:
        out.append(_EMPTY)


def _put_pairs(out: list, pairs: Sequence[tuple[str, str]]) -> None:
    out.append(_U32.pack(len(pairs)))
    for key, value in pairs:
        _put_string(out, key)
        _put_string(out, value)


def _put_tokens(out: list, tokens: Sequence[ExprToken]) -> None:
    out.append(_U32.pack(len(tokens)))
    for tok in tokens:
        out.append(_TOKEN_HEAD.pack(tok.expr_type, tok.constant))
        _put_string(out, tok.function.name)
        _put_pairs(out, tok.function.typed_parameters)
        out.append(_TOKEN_TAIL.pack(tok.op, tok.special_type))


def encode_item(out: list, item: KnowledgeItem) -> None:
    stamp = item.initial_time
    out.append(_HEAD.pack(item.knowledge_type, stamp // _NS, stamp % _NS, item.is_negative))
    _put_string(out, item.instance_type)
    _put_string(out, item.instance_name)
    _put_string(out, item.attribute_name)
    _put_pairs(out, item.values)
    out.append(_VALUE_OP.pack(item.function_value, item.assign_op))
    if not item.optimization and not item.expr and item.ineq == _DEFAULT_INEQUALITY:
        out.append(_PLAIN_TAIL)
        return
    _put_string(out, item.optimization)
    _put_tokens(out, item.expr)
    ineq = item.ineq
    out.append(bytes((ineq.comparison_type,)))
    _put_tokens(out, ineq.lhs)
    _put_tokens(out, ineq.rhs)
    out.append(b"\x01" if ineq.grounded else b"\x00")


def encode_items(items: Sequence[KnowledgeItem]) -> bytes:
    out: list = [_U32.pack(len(items))]
    for item in items:
        encode_item(out, item)
    return b"".join(out)


# ---------------------------------------------------------------- request / response classes


class UpdateRequest(KnowledgeUpdateServiceRequest):
    """``KnowledgeUpdateService`` request decoded to ``update_type`` and a core ``item``."""

    __slots__ = ("item",)

    def __init__(self) -> None:  # rospy makes one per request; the generated one builds unused defaults
        pass

    @_decoding("KnowledgeUpdateService request")
    def deserialize(self, data: bytes) -> UpdateRequest:
        # update_type is a slot of the generated base class, which mypy cannot see (genpy ships no types)
        self.update_type = data[0]  # type: ignore[misc]
        self.item, _ = decode_item(data, 1)
        return self


class ItemsRequest(KnowledgeUpdateServiceArrayRequest):
    """``KnowledgeUpdateServiceArray`` request: ``update_type`` (bytes) and core ``items``."""

    __slots__ = ("items",)

    def __init__(self) -> None:
        pass

    @_decoding("KnowledgeUpdateServiceArray request")
    def deserialize(self, data: bytes) -> ItemsRequest:
        (count,) = _U32.unpack_from(data, 0)
        # update_type is a slot of the generated base class, which mypy cannot see (genpy ships no types)
        self.update_type = data[4 : 4 + count]  # type: ignore[misc]
        self.items, _, _ = decode_items(data, 4 + count)
        return self


class QueryRequest(KnowledgeQueryServiceRequest):
    """``KnowledgeQueryService`` request: core ``items``, plus the raw bytes to echo false ones."""

    __slots__ = ("items", "raw", "spans")

    def __init__(self) -> None:
        pass

    @_decoding("KnowledgeQueryService request")
    def deserialize(self, data: bytes) -> QueryRequest:
        self.raw = data
        self.items, self.spans, _ = decode_items(data, 0)
        return self


class QueryResponse(KnowledgeQueryServiceResponse):
    """Answer of ``query_state``; false items are copied byte for byte from the request."""

    __slots__ = ("_raw",)

    def __init__(self, request: QueryRequest, results: Sequence[bool]):
        false = [request.raw[start:end] for (start, end), ok in zip(request.spans, results) if not ok]
        self._raw = b"".join(
            [
                b"\x00" if false else b"\x01",
                _U32.pack(len(results)),
                bytes(bytearray(results)),
                _U32.pack(len(false)),
                *false,
            ]
        )

    def serialize(self, buff: IO[bytes]) -> None:
        buff.write(self._raw)


class ItemsResponse(GetAttributeServiceResponse):
    """``GetAttributeService`` answer written straight from core items."""

    __slots__ = ("_raw",)

    def __init__(self, items: Iterable[KnowledgeItem]):
        self._raw = encode_items(list(items))

    def serialize(self, buff: IO[bytes]) -> None:
        buff.write(self._raw)


def _success_responses(response_class: type) -> dict[bool, object]:
    """Immutable ``bool success`` answers, made once: the busiest reply needs no construction."""
    raw_class = type(
        "Raw" + response_class.__name__,
        (response_class,),
        {
            "__slots__": ("_raw",),
            "__init__": lambda self, raw: setattr(self, "_raw", raw),
            "serialize": lambda self, buff: buff.write(self._raw),
        },
    )
    return {True: raw_class(b"\x01"), False: raw_class(b"\x00")}


UPDATE_RESPONSES = _success_responses(KnowledgeUpdateServiceResponse)
UPDATE_ARRAY_RESPONSES = _success_responses(KnowledgeUpdateServiceArrayResponse)


class ItemsUpdate(KnowledgeUpdateServiceArrayRequest):
    """``KnowledgeUpdateServiceArray`` request written straight from ``(update_type, item)`` pairs."""

    __slots__ = ("_raw",)

    def __init__(self, updates: Sequence[tuple[int, KnowledgeItem]]) -> None:
        kinds = bytes(kind for kind, _ in updates)
        self._raw = _U32.pack(len(kinds)) + kinds + encode_items([item for _, item in updates])

    def serialize(self, buff: IO[bytes]) -> None:
        buff.write(self._raw)


class ItemsAnswer(GetAttributeServiceResponse):
    """``GetAttributeService`` answer decoded to core ``items`` (the ``state/*`` listings)."""

    __slots__ = ("items",)

    def __init__(self) -> None:
        pass

    @_decoding("GetAttributeService answer")
    def deserialize(self, data: bytes) -> ItemsAnswer:
        self.items, _, _ = decode_items(data, 0)
        return self


def fast_service(
    service_class: Any, request_class: type | None = None, response_class: type | None = None
) -> type:
    """A service class for ``rospy.Service`` or ``rospy.ServiceProxy`` whose requests or answers
    are read with the given classes instead of the generated ones."""
    return type(
        service_class.__name__,
        (),
        {
            "_type": service_class._type,
            "_md5sum": service_class._md5sum,
            "_request_class": request_class or service_class._request_class,
            "_response_class": response_class or service_class._response_class,
        },
    )


# The client's state/* listings, read with the codec.
ITEMS_CLIENT_SERVICE = fast_service(GetAttributeService, response_class=ItemsAnswer)
