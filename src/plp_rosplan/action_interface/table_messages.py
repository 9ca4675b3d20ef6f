"""The messages of a table (:mod:`plp_rosplan.plp.message_table`): each entry's fields written into
an instance of its genpy class, as ``rostopic pub`` fills a message from YAML (no ROS master)."""

from __future__ import annotations

import importlib
from typing import Any

import genpy

from plp_rosplan.plp.message_table import Table, TableEntry, TableError


def message_class(type_name: str) -> type:
    """``pkg/Type`` -> the genpy class ``pkg.msg.Type``; raises ValueError saying why not."""
    package, slash, name = type_name.partition("/")
    if not slash or not package or not name:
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


def entry_message(table: Table, entry: TableEntry) -> Any:
    try:
        message = message_class(entry.type_name)()
        genpy.message.fill_message_args(message, [dict(entry.fields)])
    except (ValueError, genpy.MessageException) as error:
        raise TableError(f"{table.path}:{entry.line}: entry '{entry.name}': {error}") from None
    return message


def table_messages(table: Table) -> list[tuple[str, Any]]:
    """``(object name, message)`` per entry; raises :class:`TableError` for the first bad entry."""
    return [(entry.name, entry_message(table, entry)) for entry in table.entries]
