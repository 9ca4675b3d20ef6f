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

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from plp_rosplan.plp.diagnostics import Diagnostic, Severity

# 1 MiB holds some 24 000 entries, and PyYAML takes some 7 s and 170 MB to read it; the tables shipped
# are 2 kB.  The bound keeps a wrong file (a log, a map) from costing minutes and gigabytes.
MAX_TABLE_BYTES = 1 << 20
# A message's fields nest a few levels; deeper values are not a table (and would exhaust the stack).
_MAX_DEPTH = 64
_STRING = "tag:yaml.org,2002:str"


class TableError(ValueError):
    """A table that cannot be read: its file and 1-based line, what is wrong and what to do."""

    def __init__(self, path: str | Path, line: int, reason: str):
        self.path, self.line, self.reason = Path(path), max(line, 1), reason
        super().__init__(f"{self.path}:{self.line}: {reason}")

    @property
    def diagnostic(self) -> Diagnostic:
        return Diagnostic(str(self.path), self.line, Severity.ERROR, self.reason)


@dataclass(frozen=True)
class TableEntry:
    name: str
    type_name: str
    fields: Mapping[str, Any]
    line: int = field(default=0, compare=False)
    field_lines: Mapping[str, int] = field(default_factory=dict, compare=False)  # line of each field


@dataclass(frozen=True)
class Table:
    path: Path
    entries: tuple[TableEntry, ...]

    def entry(self, name: str) -> TableEntry | None:
        return next((e for e in self.entries if e.name.lower() == name.lower()), None)


class _TooDeep(Exception):
    def __init__(self, line: int):
        self.line = line


class _Loader(yaml.SafeLoader):
    """The safe loader, refusing values nested deeper than any message (PyYAML composes recursively)."""

    _depth = 0

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node | None:
        self._depth += 1
        try:
            if self._depth > _MAX_DEPTH:
                raise _TooDeep(self.peek_event().start_mark.line + 1)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _line(node: yaml.Node) -> int:
    return node.start_mark.line + 1


def _kind(node: yaml.Node) -> str:
    if isinstance(node, yaml.MappingNode):
        return "mapping"
    if isinstance(node, yaml.SequenceNode):
        return "list"
    return "null" if node.tag == "tag:yaml.org,2002:null" else f"value '{node.value}'"


def _mapping(node: yaml.Node, path: Path, what: str) -> list[tuple[str, int, yaml.Node]]:
    """(key, line of the key, value node) of a mapping whose keys are plain names."""
    if not isinstance(node, yaml.MappingNode):
        raise TableError(
            path, _line(node), f"{what} must be a mapping (name: value, ...), not a {_kind(node)}"
        )
    items = []
    for key, value in node.value:
        if not isinstance(key, yaml.ScalarNode) or not key.value:
            raise TableError(path, _line(key), f"a key of {what} must be a plain name, not a {_kind(key)}")
        items.append((str(key.value), _line(key), value))
    return items


def _value(node: yaml.Node, path: Path, name: str) -> Any:
    """The plain data of an entry; a tag naming a Python object (or anything beyond YAML's own
    types) is refused, never constructed."""
    loader = _Loader("")
    try:
        return loader.construct_document(node)
    except yaml.constructor.ConstructorError as error:
        mark = error.problem_mark
        raise TableError(
            path,
            mark.line + 1 if mark is not None else _line(node),
            f"entry '{name}': {error.problem}; write plain YAML values (numbers, strings, lists, mappings)",
        ) from None
    finally:
        loader.dispose()


def _read_text(path: Path) -> str:
    try:
        with open(path, "rb") as file:
            data = file.read(MAX_TABLE_BYTES + 1)
            size = max(len(data), os.fstat(file.fileno()).st_size)
    except OSError as error:
        raise TableError(
            path, 1, f"cannot read the table: {error.strerror or error}; check the path"
        ) from None
    if len(data) > MAX_TABLE_BYTES:
        raise TableError(
            path,
            1,
            f"the table is {size / 2**20:.1f} MB; the limit is {MAX_TABLE_BYTES / 2**20:g} MB: "
            "split it into several tables",
        )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        raise TableError(
            path, line, f"not UTF-8 text (byte 0x{data[error.start]:02x}); save the file as UTF-8"
        ) from None


def _compose(text: str, path: Path) -> yaml.Node | None:
    try:
        return yaml.compose(text, Loader=_Loader)
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        line = mark.line + 1 if mark is not None else 1
        raise TableError(path, line, f"not YAML or JSON: {getattr(error, 'problem', error)}") from None
    except _TooDeep as error:
        raise TableError(
            path,
            error.line,
            f"values nested more than {_MAX_DEPTH} deep; a message's fields nest a few levels",
        ) from None


def read_table(path: str | Path) -> Table:
    """The table in ``path``; raises :class:`TableError` for a file that cannot be read or used."""
    path = Path(path)
    root = _compose(_read_text(path), path)
    if root is None:
        raise TableError(path, 1, "the table is empty; write 'type:' and 'messages:'")
    top = {key: value for key, _, value in _mapping(root, path, "the table")}
    unknown = sorted(set(top) - {"type", "messages"})
    if unknown:
        raise TableError(
            path, _line(root), f"unknown key(s) {', '.join(unknown)}; a table has type and messages"
        )
    if "messages" not in top:
        raise TableError(path, _line(root), "no 'messages:' (the entries by object name)")
    default_type = ""
    if "type" in top:
        node = top["type"]
        if not isinstance(node, yaml.ScalarNode) or node.tag != _STRING:
            raise TableError(
                path,
                _line(node),
                f"'type' must be a message type such as geometry_msgs/Pose2D, not a {_kind(node)}",
            )
        default_type = str(node.value)
    entries: list[TableEntry] = []
    seen: dict[str, int] = {}
    for name, line, value in _mapping(top["messages"], path, "messages"):
        if name.lower() in seen:
            raise TableError(
                path, line, f"a second entry '{name}' (the first is at line {seen[name.lower()]})"
            )
        seen[name.lower()] = line
        entries.append(_entry(path, name, line, value, default_type))
    return Table(path, tuple(entries))


def _entry(path: Path, name: str, line: int, node: yaml.Node, default_type: str) -> TableEntry:
    data = _value(node, path, name)
    if not isinstance(data, dict):
        raise TableError(
            path,
            line,
            f"entry '{name}' must be a mapping of the message's fields ({{}} for all defaults), "
            f"not a {_kind(node)}",
        )
    type_name = default_type
    fields_node: yaml.Node | None = node
    if set(data) == {"type", "fields"}:  # an entry of its own type
        type_name, fields = data["type"], data["fields"]
        if not isinstance(type_name, str):
            raise TableError(
                path, line, f"entry '{name}': 'type' must be a message type such as geometry_msgs/Point"
            )
        if fields is not None and not isinstance(fields, dict):
            raise TableError(
                path, line, f"entry '{name}': 'fields' must be a mapping of the message's fields"
            )
        data = fields or {}
        own_keys = node.value if isinstance(node, yaml.MappingNode) else []
        fields_node = next((v for k, v in own_keys if k.value == "fields"), None)
    if not type_name:
        raise TableError(
            path,
            line,
            f"entry '{name}' has no type: write 'type: pkg/Type' at the top or give the entry "
            "'type:' and 'fields:'",
        )
    field_lines = (
        {str(k.value): _line(k) for k, _ in fields_node.value}
        if isinstance(fields_node, yaml.MappingNode)
        else {}
    )
    return TableEntry(name, type_name, data, line, field_lines)
