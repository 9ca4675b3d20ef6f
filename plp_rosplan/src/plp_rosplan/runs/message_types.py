"""The ROS types behind glue channels: which genpy classes they are, what their fields hold.

A glue file names a channel's type loosely (an imported class, ``pkg/Type``, ``pkg.msg.Type`` or a
std_msgs name); :meth:`Glue.resolve_type` says where the class should be, the channel's transport
(:mod:`plp_rosplan.runs.transports`) imports it, and this module
reads the generated classes' own description of their fields (``__slots__`` and ``_slot_types``), so
that a field path is checked against the message definition, not guessed.  genpy classes are plain
Python: nothing here needs a ROS master or rospy.
"""

from __future__ import annotations

import difflib
import importlib
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from plp_rosplan.plp.expression_tree import FieldPath
from plp_rosplan.plp.glue import Channel, MessagePart, is_ros_message_module

NUMERIC_TYPES = frozenset(
    {
        "int8",
        "uint8",
        "int16",
        "uint16",
        "int32",
        "uint32",
        "int64",
        "uint64",
        "float32",
        "float64",
        "byte",
        "char",
    }
)
BUILTIN_TYPES = NUMERIC_TYPES | {"bool", "string", "time", "duration"}
_ARRAY = re.compile(r"^(?P<element>[^\[]+)\[(?P<size>\d*)\]$")


class MessageTypeError(ValueError):
    """A channel type that cannot be imported, or a field path its messages do not have."""


@dataclass(frozen=True)
class ChannelTypes:
    """The classes of one channel: ``handle`` is what rospy/actionlib are given (the message class
    of a topic, the service class, the ``…Action`` class), ``parts`` the class of each message part."""

    channel: Channel
    handle: type
    parts: Mapping[MessagePart, type] = field(default_factory=dict)

    def part_class(self, part: MessagePart) -> type:
        try:
            return self.parts[part]
        except KeyError:
            have = ", ".join(p.value for p in self.parts)
            raise MessageTypeError(
                f"{self.channel.kind.value} {self.channel.name} has no {part.value} (it has {have})"
            ) from None

    def new(self, part: MessagePart) -> Any:
        """An empty message of ``part`` (every field at its default)."""
        return self.part_class(part)()


def import_class(module: str, name: str) -> type:
    """The class ``name`` of ``module``; :class:`MessageTypeError` says why it cannot be had.  Only
    a ROS package's ``msg`` or ``srv`` module is imported: any other would run code a glue file
    chose."""
    if not is_ros_message_module(module):
        raise MessageTypeError(f"{module} is not the msg or srv module of a ROS package")
    try:
        imported = importlib.import_module(module)
    except Exception as error:  # a broken third-party package is reported, not raised through
        raise MessageTypeError(
            f"cannot import {module}: {type(error).__name__}: {error}; is its package built and sourced?"
        ) from None
    found = getattr(imported, name, None)
    if not isinstance(found, type):
        raise MessageTypeError(f"{module} has no type {name}")
    return found


def check_action_name(module: str, written: str, base: str) -> None:
    """One clear error for a misspelt action type, naming the actions the package has."""
    if not is_ros_message_module(module):
        return  # reported by import_class
    try:
        imported = importlib.import_module(module)
    except Exception:  # reported by import_class with the reason
        return
    if isinstance(getattr(imported, f"{base}Action", None), type):
        return
    actions = sorted(
        n[: -len("Action")]
        for n in dir(imported)
        if n.endswith("Action") and isinstance(getattr(imported, n[: -len("Action")] + "Goal", None), type)
    )
    close = difflib.get_close_matches(base, actions, n=1)
    hint = f"; did you mean {close[0]}Action?" if close else ""
    have = ", ".join(f"{a}Action" for a in actions) or "none"
    raise MessageTypeError(f"{module} has no action type {written} (its actions: {have}){hint}")


def message_class(ros_type: str) -> type:
    """The class of a ROS message type written ``pkg/Type`` (``Header`` is std_msgs')."""
    if ros_type == "Header":
        ros_type = "std_msgs/Header"
    package, _, name = ros_type.partition("/")
    if not name:
        raise MessageTypeError(f"'{ros_type}' is not a message type (pkg/Type)")
    return import_class(f"{package}.msg", name)


def field_type(cls: type, path: FieldPath) -> str:
    """The ROS type (``float64``, ``geometry_msgs/Pose``, ``string[]``) at ``path`` in ``cls``."""
    ros_type = getattr(cls, "_type", cls.__name__)
    slots: Mapping[str, str] | None = _slot_types(cls)
    where = ""
    for step in path.steps:
        if isinstance(step, int):
            array = _ARRAY.match(ros_type)
            if array is None:
                raise MessageTypeError(f"'{where}' is a {ros_type}, not an array: [{step}] cannot index it")
            ros_type, where = array.group("element"), f"{where}[{step}]"
        else:
            if ros_type in BUILTIN_TYPES or _ARRAY.match(ros_type):
                raise MessageTypeError(f"'{where}' is a {ros_type}: it has no field '{step}'")
            if slots is None:
                slots = _slot_types(message_class(ros_type))
            if step not in slots:
                inside = f" (in '{where}')" if where else ""
                raise MessageTypeError(
                    f"{ros_type} has no field '{step}'{inside}; its fields: {', '.join(slots) or 'none'}"
                )
            ros_type, where = slots[step], f"{where}.{step}" if where else step
        slots = None
    return ros_type


def _slot_types(cls: type) -> Mapping[str, str]:
    return dict(zip(getattr(cls, "__slots__", ()), getattr(cls, "_slot_types", ())))


def convert_value(value: Any, ros_type: str) -> Any:
    """``value`` as a ``ros_type`` field wants it; a PDDL object name is text, so numbers and
    booleans are parsed from it.  :class:`ValueError` says why a value does not fit."""
    if ros_type == "string":
        if isinstance(value, str):
            return value
        if hasattr(value, "data") and isinstance(value.data, str):
            return value.data
        raise ValueError(f"a string field cannot hold {_describe(value)}")
    if ros_type == "bool":
        if isinstance(value, bool):
            return value
        if isinstance(value, str) and value.lower() in ("true", "false"):
            return value.lower() == "true"
        raise ValueError(f"a bool field cannot hold {_describe(value)}")
    if ros_type in NUMERIC_TYPES:
        integer = not ros_type.startswith("float")
        if isinstance(value, bool):
            raise ValueError(f"a {ros_type} field cannot hold a boolean")
        if isinstance(value, (int, float)):
            return int(value) if integer else float(value)
        if isinstance(value, str):
            try:
                return int(value) if integer else float(value)
            except ValueError:
                raise ValueError(f"a {ros_type} field cannot hold the text '{value}'") from None
        raise ValueError(f"a {ros_type} field cannot hold {_describe(value)}")
    if _ARRAY.match(ros_type):
        if isinstance(value, (list, tuple)):
            return list(value)
        raise ValueError(f"a {ros_type} field needs a list, not {_describe(value)}")
    if getattr(value, "_type", None) == ros_type or (
        ros_type == "Header" and getattr(value, "_type", "") == "std_msgs/Header"
    ):
        return value
    raise ValueError(f"a {ros_type} field cannot hold {_describe(value)}")


def _describe(value: Any) -> str:
    ros_type = getattr(value, "_type", None)
    if ros_type:
        return f"a {ros_type} message"
    if isinstance(value, str):
        return f"the text '{value}'"
    return f"a value of type {type(value).__name__}"


def ros_type_of(value: Any) -> str | None:
    """The ROS type name of a message value (``geometry_msgs/Pose``), None for plain values."""
    return getattr(value, "_type", None)
