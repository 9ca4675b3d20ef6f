"""The configuration and the value bookkeeping of ROSPlan's sensing interface, without ``eval``.

``~topics`` and ``~services`` map a predicate or function name to a source, or to a list of sources.
A source has ``params`` (one per predicate parameter: an object, or ``*`` / ``_`` for every instance
of the parameter's type), ``topic`` (a name or a list) and ``msg_type`` (``pkg/Msg``), or ``service``,
``srv_type`` and ``time_between_calls`` (s) with an optional ``request`` (field path → value), and an
``operation``: an expression over ``msg`` (or ``res``) and ``params`` in plp_rosplan's expression
language (Python's ``==`` is read as ``=``).  Without ``operation`` the script function named after
the predicate computes the value.  A result is a bool (a fact), a number (a function), or a list of
``("a:b", value)`` pairs naming the arguments.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from plp_rosplan.plp.evaluation import Environment, EvaluationError, evaluate
from plp_rosplan.plp.expression_tree import Expr, ParseError
from plp_rosplan.plp.expressions import parse_expression

WILDCARDS = ("*", "_")
_QUOTED = re.compile(r"('[^']*'|\"[^\"]*\")")

Arguments = tuple[str, ...]
Value = bool | float


class SensingConfigError(ValueError):
    """A source that cannot be used; the message names the predicate and the field."""


@dataclass(frozen=True)
class Source:
    predicate: str
    kind: str  # topic or service
    channels: tuple[str, ...]  # topic names, or the one service name
    ros_type: str
    params: tuple[str, ...] | None  # None: not given (a predicate without parameters)
    operation: Expr | None
    period: float = 0.0  # services: seconds between calls
    request: Mapping[str, Any] | None = None


def read_sources(topics: Any, services: Any) -> list[Source]:
    if not topics and not services:
        raise SensingConfigError("give ~topics or ~services (or both): predicates and where to sense them")
    sources = []
    for kind, table in (("topic", topics), ("service", services)):
        if not table:
            continue
        if not isinstance(table, Mapping):
            raise SensingConfigError(f"~{kind}s must map predicate names to sources")
        for predicate, entries in table.items():
            for entry in entries if isinstance(entries, list) else [entries]:
                sources.append(_read_source(kind, str(predicate), entry))
    return sources


def _read_source(kind: str, predicate: str, entry: Any) -> Source:
    where = f"~{kind}s/{predicate}"
    if not isinstance(entry, Mapping):
        raise SensingConfigError(f"{where}: a source is a mapping ({kind}, type, params, operation)")
    type_key = "msg_type" if kind == "topic" else "srv_type"
    channel = entry.get(kind)
    channels = tuple(channel) if isinstance(channel, list) else (channel,)
    if not channels or not all(isinstance(c, str) and c for c in channels):
        raise SensingConfigError(f"{where}: '{kind}' is missing")
    ros_type = entry.get(type_key)
    if not isinstance(ros_type, str) or "/" not in ros_type:
        raise SensingConfigError(f"{where}: '{type_key}' must be pkg/Name, not {ros_type!r}")
    params = entry.get("params")
    if params is not None and not isinstance(params, list):
        raise SensingConfigError(f"{where}: 'params' must be a list (objects, or * for all)")
    operation = entry.get("operation")
    request = entry.get("request")
    if request is not None and not isinstance(request, Mapping):
        raise SensingConfigError(
            f"{where}: 'request' must map request field paths to values (no Python expressions are run); "
            f"or write a function req_{predicate}() in the ~functions script"
        )
    return Source(
        predicate,
        kind,
        channels,
        ros_type,
        None if params is None else tuple(str(p) for p in params),
        None if operation is None else parse_operation(str(operation), where),
        float(entry.get("time_between_calls", 1.0)) if kind == "service" else 0.0,
        request,
    )


def parse_operation(text: str, where: str = "operation") -> Expr:
    """An ``operation`` string as an expression; Python's ``==`` outside quotes becomes ``=``."""
    pieces = _QUOTED.split(text)
    python_free = "".join(p if i % 2 else p.replace("==", "=") for i, p in enumerate(pieces))
    try:
        return parse_expression(python_free)
    except ParseError as error:
        raise SensingConfigError(f"{where}: operation '{text}': {error}") from None


def groundings(
    source: Source, parameter_types: Sequence[str], instances: Callable[[str], Sequence[str]]
) -> list[Arguments]:
    """Every argument tuple the source's ``params`` stand for; SensingConfigError when they do not fit."""
    params = source.params if source.params is not None else ()
    if len(params) != len(parameter_types):
        raise SensingConfigError(
            f"{source.predicate}: {len(params)} params for a predicate of {len(parameter_types)} parameters"
        )
    choices = []
    for value, type_name in zip(params, parameter_types):
        known = instances(type_name)
        if value in WILDCARDS:
            choices.append(list(known))
        elif value in known:
            choices.append([value])
        else:
            raise SensingConfigError(
                f"{source.predicate}: '{value}' is not an instance of type {type_name} in the knowledge base"
            )
    return [tuple(combination) for combination in itertools.product(*choices)]


def compute(source: Source, message: Any, params: Sequence[Sequence[str]]) -> Any:
    """The value of the source's operation for a received message (or service response)."""
    if source.operation is None:
        raise SensingConfigError(f"{source.predicate}: no operation")
    name = "msg" if source.kind == "topic" else "res"
    try:
        return evaluate(source.operation, Environment({name: message, "params": list(params)}))
    except EvaluationError as error:
        raise SensingConfigError(f"{source.predicate}: operation failed: {error}") from None


def sensed_values(source: Source, result: Any, grounded: Sequence[Arguments]) -> dict[Arguments, Value]:
    """What a result says: a bool or number for every grounding, or ``("a:b", value)`` pairs."""
    if isinstance(result, (bool, int, float)):
        value: Value = result if isinstance(result, bool) else float(result)
        return {arguments: value for arguments in grounded}
    if isinstance(result, (list, tuple)):
        values: dict[Arguments, Value] = {}
        for pair in result:
            if not (isinstance(pair, (list, tuple)) and len(pair) == 2 and isinstance(pair[0], str)):
                raise SensingConfigError(f"{source.predicate}: a result pair is ('a:b', value), not {pair!r}")
            arguments = tuple(a for a in pair[0].split(":") if a) if pair[0] else ()
            value = pair[1] if isinstance(pair[1], bool) else float(pair[1])
            values[arguments] = value
        return values
    raise SensingConfigError(
        f"{source.predicate}: a result is a bool, a number or a list of pairs, not {type(result).__name__}"
    )


class SensedCache:
    """The last value of every sensed (name, arguments), and which ones the KB has not been sent yet."""

    def __init__(self) -> None:
        self._values: dict[tuple[str, Arguments], Value] = {}
        self._unsent: set[tuple[str, Arguments]] = set()

    def update(self, name: str, values: Mapping[Arguments, Value]) -> None:
        for arguments, value in values.items():
            key = (name, arguments)
            if self._values.get(key) != value or key not in self._values:
                self._values[key] = value
                self._unsent.add(key)

    def resend_all(self) -> None:
        """Another client changed the KB: what it wrote may contradict the sensed values."""
        self._unsent.update(self._values)

    def take_unsent(self) -> list[tuple[str, Arguments, Value]]:
        taken = [
            (name, arguments, self._values[(name, arguments)]) for name, arguments in sorted(self._unsent)
        ]
        self._unsent.clear()
        return taken
