"""Values from data in glue expressions: a place named by the planner becomes numbers for the module.

A glue ``field_value`` (in the ``<trigger>``) is an expression in the PLP language over the PLP's
parameters, where a dispatched PDDL argument is its object's name.  Three lookups bring in data:

- ``stored(destination)``: the message the KB's message store holds under the object's name (load a
  table of them with ``plp load-table`` or the ``message_tables`` of ``dispatchers.launch``); its
  fields are read as usual, ``stored(destination).x``;
- ``ros_param('/waypoints', destination, 'x')``: the ROS parameter whose name is the arguments
  joined by ``/`` (here ``/waypoints/wp3/x``);
- any other indexed name that the PLP does not declare, ``x_of(destination)``: the value of that KB
  function for the objects, as ROSPlan users store coordinates (``(= (x_of wp3) 2.0)``).

The interpreter is the PLP one (:func:`plp_rosplan.plp.evaluation.evaluate`); these lookups are an
:class:`~plp_rosplan.plp.evaluation.Environment` that answers indexed names it does not hold by
asking its :class:`Lookups`, so a glue file can read data but cannot run code.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from enum import Enum
from typing import Any, Protocol

from plp_rosplan.plp.evaluation import Environment, EvaluationError, UnboundName
from plp_rosplan.plp.expression_tree import Expr, Indexed, Name, String, walk

STORED = "stored"
ROS_PARAM = "ros_param"


class SourceKind(str, Enum):
    MESSAGE_STORE = "message store"
    ROS_PARAMETER = "ROS parameter"
    KB_FUNCTION = "KB function"


@dataclass(frozen=True)
class SourceUse:
    """One lookup in an expression: its kind, the KB function's name, and its argument expressions."""

    kind: SourceKind
    name: str
    args: tuple[Expr, ...]


class Lookups(Protocol):
    """Where the data lives at run time (the dispatcher's ROS edge answers these)."""

    def stored(self, name: str) -> Any | None:
        """The message stored under ``name``, None when there is none."""

    def ros_parameter(self, name: str) -> Any | None:
        """The value of ROS parameter ``name``, None when it is not set."""

    def kb_function(self, function: str, args: tuple[str, ...]) -> float | None:
        """The value of ``(function args...)`` in the KB, None when it has none."""


def ros_parameter_name(parts: tuple[Any, ...]) -> str:
    """``('/waypoints', 'wp3', 'x')`` -> ``/waypoints/wp3/x``."""
    joined = "/".join(str(p).strip("/") for p in parts if str(p).strip("/"))
    return "/" + joined


def source_uses(expr: Expr, declared: Collection[str]) -> tuple[SourceUse, ...]:
    """The lookups ``expr`` makes; ``declared`` are the PLP's names (an indexed parameter of the PLP
    is a value, not a KB function)."""
    uses = []
    for node in walk(expr):
        if not isinstance(node, Indexed) or node.name in declared:
            continue
        if node.name == STORED:
            uses.append(SourceUse(SourceKind.MESSAGE_STORE, STORED, node.args))
        elif node.name == ROS_PARAM:
            uses.append(SourceUse(SourceKind.ROS_PARAMETER, ROS_PARAM, node.args))
        else:
            uses.append(SourceUse(SourceKind.KB_FUNCTION, node.name, node.args))
    return tuple(uses)


def parameters_read(expr: Expr) -> tuple[str, ...]:
    """The plain names an expression reads (the parameters whose values it needs), once each."""
    return tuple(dict.fromkeys(n.name for n in walk(expr) if isinstance(n, Name)))


def argument_parameter(arg: Expr) -> str | None:
    """The parameter a lookup argument names, when it is a bare parameter name."""
    return arg.name if isinstance(arg, Name) else None


def constant_text(arg: Expr) -> str | None:
    return arg.value if isinstance(arg, String) else None


@dataclass(frozen=True)
class SourceEnvironment(Environment):
    """An environment that answers the lookups of :func:`source_uses` from ``lookups``."""

    lookups: Lookups | None = None
    declared: frozenset[str] = field(default_factory=frozenset)

    @classmethod
    def over(cls, env: Environment, lookups: Lookups | None, declared: Collection[str]) -> SourceEnvironment:
        return cls(env.values, env.at_start, lookups, frozenset(declared))

    def lookup_indexed(self, name: str, index: tuple[Any, ...]) -> Any:
        if name in self.values or name in self.declared:
            return super().lookup_indexed(name, index)
        if self.lookups is None:
            raise EvaluationError(f"{name}(...) needs the knowledge base or the ROS parameters")
        if name == STORED:
            if len(index) != 1:
                raise EvaluationError(f"{STORED}() takes one name, got {len(index)}")
            found = self.lookups.stored(str(index[0]))
            if found is None:
                raise UnboundName(name, f"the message store has nothing under '{index[0]}'")
            return found
        if name == ROS_PARAM:
            parameter = ros_parameter_name(index)
            found = self.lookups.ros_parameter(parameter)
            if found is None:
                raise UnboundName(name, f"ROS parameter {parameter} is not set")
            return found
        objects = tuple(str(i) for i in index)
        value = self.lookups.kb_function(name, objects)
        if value is None:
            raise UnboundName(name, f"the knowledge base has no value for ({' '.join((name, *objects))})")
        return value


def describe_use(use: SourceUse, values: Mapping[str, str]) -> str:
    """A lookup as the user would look it up by hand, with the known objects put in."""

    def shown(arg: Expr) -> str:
        name = argument_parameter(arg)
        if name is not None:
            return values.get(name, f"<{name}>")
        text = constant_text(arg)
        return text if text is not None else "?"

    parts = tuple(shown(a) for a in use.args)
    if use.kind is SourceKind.MESSAGE_STORE:
        return f"the message store entry '{parts[0] if parts else ''}'"
    if use.kind is SourceKind.ROS_PARAMETER:
        return f"ROS parameter {ros_parameter_name(parts)}"
    return f"({' '.join((use.name, *parts))})"
