"""The messages of a table (:mod:`plp_rosplan.plp.message_table`): each entry's fields written into
an instance of its genpy class, as ``rostopic pub`` fills a message from YAML (no ROS master)."""

from __future__ import annotations

import importlib
import io
import re
import struct
from typing import Any

import genpy

from plp_rosplan.plp.glue import is_ros_message_module
from plp_rosplan.plp.message_table import Table, TableEntry, TableError


def message_class(type_name: str) -> type:
    """``pkg/Type`` -> the genpy class ``pkg.msg.Type``; raises ValueError saying why not."""
    package, slash, name = type_name.partition("/")
    if not slash or not is_ros_message_module(f"{package}.msg") or not name.isidentifier():
        raise ValueError(f"'{type_name}' is not a message type such as geometry_msgs/Pose2D")
    try:
        module = importlib.import_module(f"{package}.msg")
    except Exception as error:  # a broken or missing third-party package is reported, not raised through
        raise ValueError(
            f"cannot import {package}.msg ({type(error).__name__}: {error}); is it built and sourced?"
        ) from None
    cls = getattr(module, name, None)
    if not isinstance(cls, type) or not hasattr(cls, "_slot_types"):
        raise ValueError(f"{package}.msg has no message type {name}")
    return cls


# How genpy names the field it could not fill or write: "field x must be ...", "No field name [z]",
# "when writing 'x: ...".
_FIELD_NAMED = re.compile(r"field ([A-Za-z_]\w*)|\[([A-Za-z_]\w*)\]|writing '([A-Za-z_]\w*):")
_DETAIL_LENGTH = 160
# What genpy raises for fields of the wrong name, type or size (it does not check them all itself).
_FIELD_ERRORS = (
    ValueError,
    TypeError,
    KeyError,
    AttributeError,
    OverflowError,
    struct.error,
    genpy.MessageException,
    genpy.SerializationError,
)


def entry_message(table: Table, entry: TableEntry) -> Any:
    """The entry's message, its fields checked by writing it once, as the store will."""
    try:
        message = message_class(entry.type_name)()
    except ValueError as error:
        raise TableError(table.path, entry.line, f"entry '{entry.name}': {error}") from None
    try:
        _check_nested(message, entry.fields, "")
        genpy.message.fill_message_args(message, [dict(entry.fields)])
        message.serialize(io.BytesIO())
    except _FIELD_ERRORS as error:
        detail = " ".join(str(error).split())
        if len(detail) > _DETAIL_LENGTH:
            detail = detail[:_DETAIL_LENGTH] + "..."
        named = _FIELD_NAMED.search(detail)
        field = next((g for g in named.groups() if g), "") if named else ""
        raise TableError(
            table.path,
            entry.field_lines.get(field, entry.line),
            f"entry '{entry.name}': {detail or type(error).__name__}; write the fields as "
            f"{entry.type_name} has them (rosmsg show {entry.type_name})",
        ) from None
    return message


def _check_nested(message: Any, fields: Any, prefix: str) -> None:
    """A field holding a message must be given as a mapping (or genpy's list of its fields): genpy
    would report a plain value as a missing key named after the value."""
    if not isinstance(fields, dict):
        return
    for name, value in fields.items():
        current = getattr(message, str(name), None)
        if not isinstance(current, genpy.Message):
            continue
        if isinstance(value, dict):
            _check_nested(current, value, f"{prefix}{name}.")
        elif not isinstance(value, list):
            raise ValueError(
                f"field {prefix}{name} is a {current._type}: write its fields as a mapping, not {value!r}"
            )


def table_messages(table: Table) -> list[tuple[str, Any]]:
    """``(object name, message)`` per entry; raises :class:`TableError` for the first bad entry."""
    return [(entry.name, entry_message(table, entry)) for entry in table.entries]
