"""Tables of messages by object name: the places of a navigation, the poses of the shelves.

A table is a YAML (or JSON) file shipped beside the PLPs, named by a glue's ``<message_table>``,
loaded into the KB's message store by ``plp load-table`` (``dispatchers.launch`` does it at launch)
and read by the glue's ``stored(object)``::

    # every entry is a geometry_msgs/Pose2D, written as its fields
    type: geometry_msgs/Pose2D
    messages:
      wp1: {x: 1.0, y: 0.5, theta: 0.0}
      wp2: {x: 3.0, y: 2.0, theta: 1.57}
      dock: {type: geometry_msgs/Point, fields: {x: 0.0, y: 0.0}}   # an entry of its own type

Object names are matched as the KB matches them, without case.  This module reads the file and
says, with its line, what is wrong; turning the fields into messages is the ROS side's job.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml


class TableError(ValueError):
    """A table that cannot be read; the message starts with ``file:line:``."""


@dataclass(frozen=True)
class TableEntry:
    name: str
    type_name: str
    fields: Mapping[str, Any]
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Table:
    path: Path
    entries: tuple[TableEntry, ...]

    def entry(self, name: str) -> TableEntry | None:
        return next((e for e in self.entries if e.name.lower() == name.lower()), None)


def _line(node: yaml.Node) -> int:
    return node.start_mark.line + 1


def _mapping(node: yaml.Node, path: Path, what: str) -> list[tuple[yaml.Node, yaml.Node]]:
    if not isinstance(node, yaml.MappingNode):
        raise TableError(f"{path}:{_line(node)}: {what} must be a mapping (name: value, ...)")
    return list(node.value)


def read_table(path: str | Path) -> Table:
    """The table in ``path``; raises :class:`TableError` (or OSError when it cannot be read)."""
    path = Path(path)
    text = path.read_text(encoding="utf-8")
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        line = mark.line + 1 if mark is not None else 1
        raise TableError(f"{path}:{line}: not YAML or JSON: {getattr(error, 'problem', error)}") from None
    if root is None:
        raise TableError(f"{path}:1: the table is empty; write 'type:' and 'messages:'")
    top = {k.value: v for k, v in _mapping(root, path, "the table")}
    unknown = sorted(set(top) - {"type", "messages"})
    if unknown:
        raise TableError(
            f"{path}:{_line(root)}: unknown key(s) {', '.join(unknown)}; a table has type and messages"
        )
    if "messages" not in top:
        raise TableError(f"{path}:{_line(root)}: no 'messages:' (the entries by object name)")
    default_type = str(top["type"].value) if "type" in top else ""
    entries: list[TableEntry] = []
    seen: dict[str, int] = {}
    for key, value in _mapping(top["messages"], path, "messages"):
        name, line = str(key.value), _line(key)
        if name.lower() in seen:
            raise TableError(
                f"{path}:{line}: a second entry '{name}' (the first is at line {seen[name.lower()]})"
            )
        seen[name.lower()] = line
        data = yaml.safe_load(yaml.serialize(value)) if value is not None else {}
        if not isinstance(data, dict):
            raise TableError(f"{path}:{line}: entry '{name}' must be a mapping of the message's fields")
        type_name = default_type
        if set(data) == {"type", "fields"}:
            type_name, data = str(data["type"]), data["fields"] or {}
        if not type_name:
            raise TableError(
                f"{path}:{line}: entry '{name}' has no type: write 'type: pkg/Type' at the top "
                "or give the entry 'type:' and 'fields:'"
            )
        entries.append(TableEntry(name, type_name, data, line))
    return Table(path, tuple(entries))
