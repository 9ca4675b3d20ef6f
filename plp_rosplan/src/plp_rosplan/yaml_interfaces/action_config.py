"""The YAML configuration of ROSPlan's Python action interface (``rosplan_action_interface``), read without
``eval``: each entry of ``~actions`` maps a PDDL operator onto an actionlib goal or a service call.

An entry has ``name``, ``interface_type`` (``actionlib`` or ``service``) and the defaults
``default_actionlib_topic``, ``default_actionlib_msg_type`` (``pkg/Name``), ``default_actionlib_goal``
(field path → value) and ``default_actionlib_result`` (field path → expected value), or
``default_service``, ``default_service_type``, ``default_service_request`` and
``default_service_response``.  ``pddl_parameters`` (operator parameter names) with
``parameter_values`` (a list of ``{values: [...], actionlib_goal: ..., service: ..., ...}``) override
the defaults when the dispatched values of those parameters equal ``values``.

Values may embed ``($pddlparam KEY)`` (the dispatched value of that parameter) and
``($rosparam NAME)`` (a parameter-server value), nested, e.g.
``($rosparam /waypoints/($pddlparam to))[0]``: a term alone keeps its type, ``[N]`` after it takes an
element, and text around terms makes the whole a string.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from plp_rosplan.plp.evaluation import EvaluationError, read_path, write_path
from plp_rosplan.plp.expression_tree import ParseError
from plp_rosplan.plp.expressions import parse_field_path

INTERFACE_TYPES = ("actionlib", "service")
# The parts of each kind, as suffixes of the entry keys: name, type, message to send, expected reply
_PARTS = {
    "actionlib": ("topic", "msg_type", "goal", "result"),
    "service": ("", "type", "request", "response"),
}


class ConfigError(ValueError):
    """A configuration entry that cannot be used; the message names the entry and the field."""


@dataclass(frozen=True)
class Target:
    """Where one dispatched action goes: an action server or a service, and the message contents."""

    kind: str  # actionlib or service
    name: str  # action server namespace or service name
    ros_type: str  # pkg/Name of the action or service
    fill: Mapping[str, Any] = field(default_factory=dict)  # goal or request fields
    expect: Mapping[str, Any] = field(default_factory=dict)  # result or response fields


@dataclass(frozen=True)
class Override:
    values: tuple[str, ...]
    parts: Mapping[str, Any]


@dataclass(frozen=True)
class ActionConfig:
    name: str
    kind: str
    defaults: Mapping[str, Any]
    pddl_parameters: tuple[str, ...] = ()
    overrides: tuple[Override, ...] = ()

    def target(self, bindings: Mapping[str, str]) -> Target:
        """The target for a dispatch with these parameter values (the first matching override wins)."""
        parts = dict(self.defaults)
        chosen = tuple(bindings.get(key, "") for key in self.pddl_parameters)
        for override in self.overrides:
            if override.values == chosen:
                parts.update(override.parts)
                break
        first, second, fill, expect = _PARTS[self.kind]
        return Target(self.kind, str(parts[first]), str(parts[second]), parts[fill], parts[expect])


def _part_key(kind: str, suffix: str) -> str:
    base = "service" if kind == "service" else "actionlib"
    return f"{base}_{suffix}" if suffix else base


def read_actions(entries: Any) -> list[ActionConfig]:
    """The ``~actions`` list, checked; ConfigError says which entry and field is wrong."""
    if not isinstance(entries, list) or not entries:
        raise ConfigError("~actions must be a non-empty list of action entries")
    configs = [_read_entry(index, entry) for index, entry in enumerate(entries)]
    names = [c.name for c in configs]
    for name in names:
        if names.count(name) > 1:
            raise ConfigError(f"~actions: operator '{name}' is configured twice")
    return configs


def _read_entry(index: int, entry: Any) -> ActionConfig:
    where = f"~actions[{index}]"
    if not isinstance(entry, Mapping):
        raise ConfigError(f"{where}: an entry is a mapping with name and interface_type")
    name = entry.get("name")
    if not isinstance(name, str) or not name:
        raise ConfigError(f"{where}: 'name' (the PDDL operator) is missing")
    where = f"{where} ({name})"
    kind = entry.get("interface_type")
    if kind not in INTERFACE_TYPES:
        raise ConfigError(
            f"{where}: interface_type is {kind!r}; plp_rosplan supports {' and '.join(INTERFACE_TYPES)}"
        )
    defaults: dict[str, Any] = {}
    for position, suffix in enumerate(_PARTS[kind]):
        key = _part_key(kind, suffix)
        value = entry.get(f"default_{key}")
        if position < 2:
            if not isinstance(value, str) or not value:
                raise ConfigError(f"{where}: 'default_{key}' is missing")
            if position == 1 and "/" not in value:
                raise ConfigError(f"{where}: 'default_{key}' is '{value}'; write the type as pkg/Name")
        else:
            value = _field_map(value, f"{where}: default_{key}")
        defaults[_PARTS[kind][position]] = value
    parameters = entry.get("pddl_parameters", [])
    if not isinstance(parameters, list) or not all(isinstance(p, str) for p in parameters):
        raise ConfigError(f"{where}: pddl_parameters must be a list of operator parameter names")
    overrides = []
    for number, override in enumerate(entry.get("parameter_values", []) or []):
        label = f"{where}: parameter_values[{number}]"
        if not isinstance(override, Mapping) or not isinstance(override.get("values"), list):
            raise ConfigError(f"{label}: needs 'values', a list as long as pddl_parameters")
        values = tuple(str(v) for v in override["values"])
        if len(values) != len(parameters):
            raise ConfigError(f"{label}: {len(values)} values for {len(parameters)} pddl_parameters")
        parts: dict[str, Any] = {}
        for position, suffix in enumerate(_PARTS[kind]):
            key = _part_key(kind, suffix)
            if key in override:
                value = override[key]
                parts[suffix] = _field_map(value, f"{label}: {key}") if position >= 2 else str(value)
        overrides.append(Override(values, parts))
    return ActionConfig(name, kind, defaults, tuple(parameters), tuple(overrides))


def _field_map(value: Any, where: str) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise ConfigError(f"{where} must map message field paths to values")
    for path in value:
        try:
            parse_field_path(str(path))
        except ParseError as error:
            raise ConfigError(f"{where}: '{path}' is not a field path: {error}") from None
    return {str(k): v for k, v in value.items()}


# ---------------------------------------------------------------- substitution

RosParam = Callable[[str], Any]


def substitute(value: Any, bindings: Mapping[str, str], rosparam: RosParam) -> Any:
    """``value`` with every ``($pddlparam KEY)`` and ``($rosparam NAME)`` replaced (see the module doc)."""
    if not isinstance(value, str) or "($" not in value:
        return value
    pieces = _Substitution(value, bindings, rosparam).pieces()
    if len(pieces) == 1:
        return pieces[0]
    return "".join(str(piece) for piece in pieces)


class _Substitution:
    def __init__(self, text: str, bindings: Mapping[str, str], rosparam: RosParam):
        self.text = text
        self.bindings = bindings
        self.rosparam = rosparam
        self.position = 0

    def pieces(self, closing: bool = False) -> list[Any]:
        """Literal text and term values up to the end (or up to the ``)`` closing a term)."""
        pieces: list[Any] = []
        literal = ""
        while self.position < len(self.text):
            if self.text.startswith("($", self.position):
                if literal:
                    pieces.append(literal)
                    literal = ""
                pieces.append(self._term())
                continue
            character = self.text[self.position]
            if closing and character == ")":
                break
            literal += character
            self.position += 1
        if literal:
            pieces.append(literal)
        return pieces

    def _term(self) -> Any:
        start = self.position
        self.position += 2
        word_end = self.position
        while word_end < len(self.text) and self.text[word_end].isalpha():
            word_end += 1
        word = self.text[self.position : word_end]
        if word not in ("pddlparam", "rosparam"):
            raise ConfigError(f"'{self.text}': unknown substitution '($ {word}'; use $pddlparam or $rosparam")
        self.position = word_end
        argument = "".join(str(p) for p in self.pieces(closing=True)).strip()
        if self.position >= len(self.text):
            raise ConfigError(f"'{self.text}': the term at {start} has no closing ')'")
        self.position += 1
        if word == "pddlparam":
            if argument not in self.bindings:
                raise ConfigError(f"'{self.text}': the action has no parameter '{argument}'")
            value: Any = self.bindings[argument]
        else:
            try:
                value = self.rosparam(argument)
            except KeyError:
                raise ConfigError(f"'{self.text}': no ROS parameter '{argument}'") from None
        return self._indexed(value)

    def _indexed(self, value: Any) -> Any:
        while self.text.startswith("[", self.position):
            end = self.text.find("]", self.position)
            index_text = self.text[self.position + 1 : end] if end > 0 else ""
            if end < 0 or not index_text.strip().lstrip("-").isdigit():
                raise ConfigError(f"'{self.text}': an element is taken with [N], N a whole number")
            try:
                value = value[int(index_text)]
            except (IndexError, KeyError, TypeError):
                raise ConfigError(f"'{self.text}': {value!r} has no element {index_text}") from None
            self.position = end + 1
        return value


# ---------------------------------------------------------------- messages


def fill_message(message: Any, fields: Mapping[str, Any]) -> None:
    """Sets each field path of ``message`` to its value, converted to the field's type."""
    for path_text, value in fields.items():
        path = parse_field_path(path_text)
        try:
            current = read_path(message, path)
            write_path(message, path, _as_type_of(current, value, path_text))
        except EvaluationError as error:
            raise ConfigError(f"field '{path_text}': {error}") from None


def message_matches(message: Any, expected: Mapping[str, Any]) -> str | None:
    """None when every expected field holds its value; else what differs."""
    for path_text, value in expected.items():
        try:
            actual = read_path(message, parse_field_path(path_text))
            wanted = _as_type_of(actual, value, path_text)
        except (EvaluationError, ConfigError) as error:
            return str(error)
        if actual != wanted:
            return f"'{path_text}' is {actual!r}, expected {wanted!r}"
    return None


def _as_type_of(current: Any, value: Any, where: str) -> Any:
    try:
        if isinstance(current, bool):
            return value if isinstance(value, bool) else str(value).strip().lower() in ("true", "1")
        if isinstance(current, int):
            return int(value)
        if isinstance(current, float):
            return float(value)
        if isinstance(current, str):
            return str(value)
    except (TypeError, ValueError):
        raise ConfigError(f"field '{where}' holds a {type(current).__name__}, not {value!r}") from None
    return value
