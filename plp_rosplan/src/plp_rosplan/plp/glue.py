"""Glue files: where a PLP's parameters live in ROS, and how its module is started and stopped.

The original format is unchanged: ``import`` elements (``from`` module, ``python_class`` names) and
``parameter_location`` elements pairing a ``param`` (with its index ``field``s, matched against the
PLP's declaration) with a ``ROS_topic`` and an optional ``field_in_message``.  Extensions::

    <plps:code_generator_glue xmlns:plps="PLP-schemas">
      <import from="move_base_msgs.msg"><python_class>MoveBaseAction</python_class></import>

      <!-- a parameter in an actionlib goal, result or feedback (or a service request/response) -->
      <parameter_location>
        <param name="target_pose"/>
        <ROS_action name="/move_base" action_type="MoveBaseAction">
          <field_in_message field_name="target_pose.pose" part="goal"/>
        </ROS_action>
      </parameter_location>

      <!-- any parameter may sit at a field path inside its message; field_type is optional -->
      <parameter_location>
        <param name="x"/>
        <ROS_topic name="/odom" message_type="nav_msgs/Odometry">
          <field_in_message field_name="pose.pose.position.x"/>
        </ROS_topic>
      </parameter_location>

      <!-- a PLP variable computed from parameters, so no dispatcher needs hand-written code -->
      <variable_binding variable="distance_to_wall">
        <expression value="min(laser_scan.ranges)"/>
      </variable_binding>

      <!-- what starts the module; by default, the channels that carry its execution parameters -->
      <trigger><ROS_action name="/move_base" action_type="MoveBaseAction"/></trigger>

      <!-- goal fields from data (see plp_rosplan.plp.value_sources): the message stored under the
           object's name, a KB function of the arguments, a ROS parameter keyed by them -->
      <trigger><ROS_action name="/go_to_point" action_type="course_msgs/GoToPointAction">
        <field_value field_name="x" value="stored(destination).x"/>
        <field_value field_name="y" value="y_of(destination)"/>
        <field_value field_name="theta" value="ros_param('/waypoints', destination, 'theta')"/>
      </ROS_action></trigger>

      <!-- a table of messages by object name, loaded into the message store at launch; checked
           against a problem by plp validate/generate --problem -->
      <message_table file="waypoints.yaml"/>

      <!-- a parameter only the planner needs: the module does not take it (no warning) -->
      <planning_only><param name="origin"/></planning_only>

      <!-- a module that answers nothing (a topic command without a reply topic): its command
           succeeds once published and settle_time seconds (default 1) have passed with no failure
           condition holding, unless the PLP's own success condition is decidably false then; a
           command published while no node but the PLP monitor subscribes to the topic fails
           ("no_subscriber") -->
      <done_when_sent settle_time="0.5"/>

      <!-- what stops it: a message or service call with constant fields; for an action, a cancel -->
      <stop>
        <ROS_topic name="/walk_cmd" message_type="String">
          <field_value field_name="data" value="'stop'"/>
        </ROS_topic>
      </stop>
    </plps:code_generator_glue>

``part`` defaults to ``request``/``goal`` for execution parameters and to ``response``/``result`` for
the others.  A message type is a class named by an ``import``, a ROS name (``pkg/Type``), a dotted
Python name (``pkg.msg.Type``) or a std_msgs type (``String``, as the original toolchain assumed).
Binding and ``field_value`` expressions use the PLP expression language; there, strings are quoted.

``done_when_sent`` is for a module whose trigger is only published (every trigger channel a topic):
without it, such a run ends only when the PLP's goal or success termination condition is seen to
hold, and a goal that is a predicate the action itself writes is never seen, so every run would time
out.  The dispatcher and the monitor end the run the same way (:mod:`plp_rosplan.runs.termination`);
the dispatcher's success feedback says the module did not confirm it.  Its settle time is the time
the module needs to act on the command before the plan goes on; a trigger that answers (a service
or action) is an error beside it, since its answer ends the run.

Names are held to ROS's grammars when the file is read (:func:`check_names`), because they reach
the files ``plp generate`` writes and the names the dispatcher registers: a channel name is a ROS
graph resource name (``/move_base/result``, ``~cmd``, ``/${robot}/arm``), a type ``pkg/Type``, a
Python name in a package's ``msg`` or ``srv`` module or a class name, an import such a module (no
other module is ever imported for a glue file), a message table's file name has
no ``$`` (roslaunch, which loads the table, would read ``$(...)`` as a substitution).
"""

from __future__ import annotations

import dataclasses
import importlib
import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path

from lxml import etree

from plp_rosplan.plp.conditions import ParameterRef
from plp_rosplan.plp.diagnostics import DiagnosticSink
from plp_rosplan.plp.expression_tree import Expr, FieldPath, ParseError, names_used
from plp_rosplan.plp.expressions import parse_field_path
from plp_rosplan.plp.model_builder import ExpressionReader
from plp_rosplan.plp.plp_model import PLP, ParameterGroup
from plp_rosplan.plp.value_sources import parameters_read
from plp_rosplan.plp.xmlio import Document, attribute, child, children, line_of, required_child


class ChannelKind(str, Enum):
    """How a value travels; the value is the XML element name."""

    TOPIC = "ROS_topic"
    SERVICE = "ROS_service"
    ACTION = "ROS_action"


TYPE_ATTRIBUTE = {
    ChannelKind.TOPIC: "message_type",
    ChannelKind.SERVICE: "service_type",
    ChannelKind.ACTION: "action_type",
}


class MessagePart(str, Enum):
    """Which message of a channel holds a field: a topic has one, a service two, an action three."""

    MESSAGE = "message"
    REQUEST = "request"
    RESPONSE = "response"
    GOAL = "goal"
    RESULT = "result"
    FEEDBACK = "feedback"


ANSWERING_KINDS = frozenset({ChannelKind.SERVICE, ChannelKind.ACTION})
"""Channels whose answer to a trigger ends the run (the transports' ``answer_part``)."""
_SENT_PARTS = frozenset({MessagePart.REQUEST, MessagePart.GOAL})
_CHANNEL_PARTS = {
    ChannelKind.SERVICE: (MessagePart.REQUEST, MessagePart.RESPONSE),
    ChannelKind.ACTION: (MessagePart.GOAL, MessagePart.RESULT, MessagePart.FEEDBACK),
}

STD_MSGS_TYPES = frozenset(
    {
        "Bool",
        "Byte",
        "ByteMultiArray",
        "Char",
        "ColorRGBA",
        "Duration",
        "Empty",
        "Float32",
        "Float32MultiArray",
        "Float64",
        "Float64MultiArray",
        "Header",
        "Int16",
        "Int16MultiArray",
        "Int32",
        "Int32MultiArray",
        "Int64",
        "Int64MultiArray",
        "Int8",
        "Int8MultiArray",
        "MultiArrayDimension",
        "MultiArrayLayout",
        "String",
        "Time",
        "UInt16",
        "UInt16MultiArray",
        "UInt32",
        "UInt32MultiArray",
        "UInt64",
        "UInt64MultiArray",
        "UInt8",
        "UInt8MultiArray",
    }
)
"""Message types the glue may name without importing them (the original always imported String)."""


@dataclass(frozen=True)
class Channel:
    """A topic, service or action server, with its type as written in the glue file."""

    kind: ChannelKind
    name: str
    type_name: str
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class MessageField:
    """Where in the channel's message a value is; ``part`` None means the default part."""

    path: FieldPath
    field_type: str | None = None
    part: MessagePart | None = None
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class ParameterLocation:
    """A parameter read from (or, for an execution parameter, sent on) a channel."""

    parameter: ParameterRef
    channel: Channel
    field: MessageField | None = None
    # `field` above hides dataclasses.field inside this class body.
    line: int = dataclasses.field(default=0, compare=False)

    def part(self, group: ParameterGroup) -> MessagePart:
        """The message part holding the value, for a parameter of ``group``."""
        if self.field is not None and self.field.part is not None:
            return self.field.part
        sent = group is ParameterGroup.EXECUTION
        return {
            ChannelKind.TOPIC: MessagePart.MESSAGE,
            ChannelKind.SERVICE: MessagePart.REQUEST if sent else MessagePart.RESPONSE,
            ChannelKind.ACTION: MessagePart.GOAL if sent else MessagePart.RESULT,
        }[self.channel.kind]


@dataclass(frozen=True)
class FieldValue:
    """A constant written into a trigger or stop message."""

    path: FieldPath
    value: Expr
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class ChannelCall:
    """A message to publish, a service to call or an action goal to send (or cancel, for stop)."""

    channel: Channel
    field_values: tuple[FieldValue, ...] = ()
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class VariableBinding:
    """``variable := expression`` over the PLP's parameters, evaluated when they change."""

    variable: str
    expression: Expr
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class PythonImport:
    """``from module import classes`` (the module may be omitted, as in the original format)."""

    module: str | None
    classes: tuple[str, ...]
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class TypeName:
    """A Python class by module and name, e.g. ``nav_msgs.msg`` and ``Odometry``."""

    module: str
    name: str

    def __str__(self) -> str:
        return f"{self.module}.{self.name}"


@dataclass(frozen=True)
class MessageTable:
    """A table of messages by object name (:mod:`plp_rosplan.plp.message_table`); ``path`` is
    resolved against the glue file's folder."""

    path: Path
    line: int = field(default=0, compare=False)


DEFAULT_SETTLE_TIME = 1.0


@dataclass(frozen=True)
class DoneWhenSent:
    """The module's command succeeds once published, after ``settle_time`` seconds."""

    settle_time: float = DEFAULT_SETTLE_TIME
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, kw_only=True)
class Glue:
    """The model of one glue file."""

    source: Path | None = field(default=None, compare=False)
    line: int = field(default=0, compare=False)
    imports: tuple[PythonImport, ...] = ()
    parameter_locations: tuple[ParameterLocation, ...] = ()
    variable_bindings: tuple[VariableBinding, ...] = ()
    trigger: ChannelCall | None = None
    stop: ChannelCall | None = None
    message_tables: tuple[MessageTable, ...] = ()
    planning_only: tuple[ParameterRef, ...] = ()
    done_when_sent: DoneWhenSent | None = None
    # the root's namespace attribute: a prefix of every channel name (plp.robot_scope)
    namespace: str | None = None

    def is_planning_only(self, parameter: ParameterRef) -> bool:
        return any(p.name == parameter.name for p in self.planning_only)

    def location(self, parameter: ParameterRef) -> ParameterLocation | None:
        return next((p for p in self.parameter_locations if p.parameter == parameter), None)

    def binding(self, variable: str) -> VariableBinding | None:
        return next((b for b in self.variable_bindings if b.variable == variable), None)

    def trigger_channels(self, plp: PLP) -> tuple[Channel, ...]:
        """What starts the module: the explicit trigger, else the execution parameters' channels."""
        if self.trigger is not None:
            return (self.trigger.channel,)
        located = (self.location(p.ref) for p in plp.execution_parameters)
        return tuple(dict.fromkeys(loc.channel for loc in located if loc is not None))

    def resolve_type(self, channel: Channel) -> TypeName | None:
        """The Python class of a channel's type, or None when the glue does not say where it is."""
        written = channel.type_name.strip()
        if "/" in written:
            package, _, name = written.partition("/")
            suffix = "srv" if channel.kind is ChannelKind.SERVICE else "msg"
            return TypeName(f"{package}.{suffix}", name)
        if "." in written:
            module, _, name = written.rpartition(".")
            return TypeName(module, name)
        for imported in self.imports:
            if imported.module and written in imported.classes:
                return TypeName(imported.module, written)
        if channel.kind is ChannelKind.TOPIC and written in STD_MSGS_TYPES:
            return TypeName("std_msgs.msg", written)
        return None

    def channels(self) -> tuple[Channel, ...]:
        calls = [c.channel for c in (self.trigger, self.stop) if c is not None]
        return tuple(dict.fromkeys([*(p.channel for p in self.parameter_locations), *calls]))


# ---------------------------------------------------------------- reading


class GlueReader(ExpressionReader):
    """Reads one glue document into a :class:`Glue`."""

    def __init__(self, document: Document, sink: DiagnosticSink):
        super().__init__(sink, None)
        self.document = document

    def path(self, element: etree._Element) -> FieldPath:
        text = element.get("field_name", "")
        try:
            return parse_field_path(text)
        except ParseError as error:
            self.sink.error(
                line_of(element),
                f'field_name "{text}" is not a field path such as '
                f"pose.position.x or ranges[0]: {error.detail}",
            )
            return FieldPath((text,))

    @staticmethod
    def channel(element: etree._Element) -> Channel:
        kind = ChannelKind(element.tag)
        return Channel(
            kind, attribute(element, "name"), attribute(element, TYPE_ATTRIBUTE[kind]), line_of(element)
        )

    def location(self, element: etree._Element) -> ParameterLocation:
        param = required_child(element, "param")
        where = next(c for c in children(element) if c.tag != "param")
        message_field = child(where, "field_in_message")
        part = message_field.get("part") if message_field is not None else None
        return ParameterLocation(
            ParameterRef(
                attribute(param, "name"),
                tuple(attribute(f, "value").strip() for f in children(param, "field")),
                line_of(param),
            ),
            self.channel(where),
            MessageField(
                self.path(message_field),
                message_field.get("field_type"),
                MessagePart(part) if part else None,
                line_of(message_field),
            )
            if message_field is not None
            else None,
            line_of(element),
        )

    def call(self, element: etree._Element) -> ChannelCall:
        target = children(element)[0]
        return ChannelCall(
            self.channel(target),
            tuple(
                FieldValue(self.path(v), self.expression(v), line_of(v))
                for v in children(target, "field_value")
            ),
            line_of(element),
        )

    def single_call(self, root: etree._Element, tag: str) -> ChannelCall | None:
        elements = children(root, tag)
        for extra in elements[1:]:
            self.sink.error(
                line_of(extra),
                f"a second <{tag}> (the first is at line "
                f"{line_of(elements[0])}); a glue file has at most one",
            )
        return self.call(elements[0]) if elements else None

    def done_when_sent(self, root: etree._Element) -> DoneWhenSent | None:
        elements = children(root, "done_when_sent")
        for extra in elements[1:]:
            self.sink.error(
                line_of(extra),
                f"a second <done_when_sent> (the first is at line {line_of(elements[0])}); "
                "a glue file has at most one",
            )
        if not elements:
            return None
        written = elements[0].get("settle_time")
        # The schema holds settle_time to a non-negative decimal.
        settle = float(written) if written is not None else DEFAULT_SETTLE_TIME
        return DoneWhenSent(settle, line_of(elements[0]))

    def read(self) -> Glue:
        base = self.document.path.parent if self.document.path is not None else Path()
        # Built once per distinct file content and folder (message tables are found from it).
        glue = self.built(("glue", base), self.document.root, lambda root: self.content(root, base))
        return dataclasses.replace(glue, source=self.document.path)

    def content(self, root: etree._Element, base: Path) -> Glue:
        locations = tuple(self.location(e) for e in children(root, "parameter_location"))
        bindings = tuple(
            VariableBinding(
                attribute(e, "variable"), self.expression(required_child(e, "expression")), line_of(e)
            )
            for e in children(root, "variable_binding")
        )
        _report_repeats(
            ((str(loc.parameter), loc.line) for loc in locations), "parameter_location for", self.sink
        )
        _report_repeats(((b.variable, b.line) for b in bindings), "variable_binding for", self.sink)
        return Glue(
            message_tables=tuple(
                MessageTable(base / e.get("file", "").strip(), line_of(e))
                for e in children(root, "message_table")
            ),
            planning_only=tuple(
                ParameterRef(
                    p.get("name", ""),
                    tuple((f.get("value") or "").strip() for f in children(p, "field")),
                    line_of(p),
                )
                for e in children(root, "planning_only")
                for p in children(e, "param")
            ),
            line=line_of(root),
            imports=tuple(
                PythonImport(
                    e.get("from"),
                    tuple((c.text or "").strip() for c in children(e, "python_class")),
                    line_of(e),
                )
                for e in children(root, "import")
            ),
            parameter_locations=locations,
            variable_bindings=bindings,
            trigger=self.single_call(root, "trigger"),
            stop=self.single_call(root, "stop"),
            done_when_sent=self.done_when_sent(root),
            namespace=root.get("namespace"),
        )


def _report_repeats(items: Iterable[tuple[str, int]], what: str, sink: DiagnosticSink) -> None:
    first: dict[str, int] = {}
    for key, line in items:
        if key in first:
            sink.error(line, f"a second {what} '{key}' (the first is at line {first[key]})")
        else:
            first[key] = line


def read_glue(document: Document, sink: DiagnosticSink, *, check_imports: bool = False) -> Glue:
    """The model of a schema-valid glue document, with the checks that need no PLP."""
    glue = GlueReader(document, sink).read()
    check_names(glue, sink)
    check_types(glue, sink, check_imports=check_imports)
    return glue


# ---------------------------------------------------------------- names

ROS_NAME_RULE = (
    'a ROS name starts with a letter, "/" or "~" and goes on with letters, digits, "_" and "/", '
    'with no "//" and no "/" at its end (e.g. /move_base/result or ~cmd); ${robot} may stand for a part'
)
MESSAGE_TYPE_RULE = (
    'write package/Type (a package of letters, digits and "_" starting with a letter, e.g. '
    "geometry_msgs/PoseStamped), a Python name (geometry_msgs.msg.PoseStamped) or the name of a "
    "class the glue imports"
)
_GRAPH_NAME = re.compile(r"[~/A-Za-z][A-Za-z0-9_/]*")
_ROBOT_TEMPLATE = re.compile(r"\$\{\s*[A-Za-z_][A-Za-z0-9_]*\s*\}")
_IDENTIFIER = r"[A-Za-z_][A-Za-z0-9_]*"
# Python names of types and imports are those of a ROS package's generated message or service module:
# importing any other module would run whatever code it holds.
_ROS_MODULE = r"[A-Za-z][A-Za-z0-9_]*\.(msg|srv)"
_MESSAGE_TYPE = re.compile(
    rf"[A-Za-z][A-Za-z0-9_]*/[A-Za-z][A-Za-z0-9_]*|{_ROS_MODULE}\.{_IDENTIFIER}|{_IDENTIFIER}"
)
_PYTHON_MODULE = re.compile(_ROS_MODULE)
_FIELD_TYPE = re.compile(r"[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)?(\[[0-9]*\])?")


def is_ros_name(text: str, *, namespace: bool = False) -> bool:
    """Whether ``text`` is a ROS graph resource name (a namespace may end with ``/``); the robot
    templates of :mod:`plp_rosplan.plp.robot_scope` count as a name's part."""
    name = _ROBOT_TEMPLATE.sub("x", text)
    if _GRAPH_NAME.fullmatch(name) is None or "//" in name:
        return False
    return namespace or not (name.endswith("/") or name == "~")


def is_ros_message_module(module: str) -> bool:
    """Whether ``module`` is a ROS package's generated ``msg`` or ``srv`` module, the only modules a
    glue file may have imported."""
    return _PYTHON_MODULE.fullmatch(module) is not None


def is_message_type(text: str) -> bool:
    """Whether ``text`` (surrounding blanks aside) is ``pkg/Type``, ``pkg.msg.Type`` or ``Type``."""
    return _MESSAGE_TYPE.fullmatch(text.strip()) is not None


def shown(text: str) -> str:
    """``text`` quoted for a one-line message: control and non-ASCII characters as escapes."""
    return '"' + text.encode("unicode_escape").decode("ascii").replace('"', '\\"') + '"'


def check_names(glue: Glue, sink: DiagnosticSink) -> None:
    """Errors for every name that is not in its ROS or Python grammar, at the line it is written."""
    if (
        glue.namespace is not None
        and glue.namespace.strip()
        and not is_ros_name(glue.namespace, namespace=True)
    ):
        sink.error(glue.line, f"namespace {shown(glue.namespace)} is not a ROS namespace: {ROS_NAME_RULE}")
    channels = [location.channel for location in glue.parameter_locations]
    channels += [call.channel for call in (glue.trigger, glue.stop) if call is not None]
    for channel in dict.fromkeys((c, c.line) for c in channels):
        _check_channel(channel[0], sink)
    for location in glue.parameter_locations:
        written = location.field.field_type if location.field is not None else None
        if written is not None and _FIELD_TYPE.fullmatch(written.strip()) is None:
            sink.error(
                location.field.line if location.field else location.line,
                f"field_type {shown(written)} is not a type name such as float64, string or "
                "geometry_msgs/Pose (with [] after it for an array)",
            )
    for imported in glue.imports:
        if imported.module and _PYTHON_MODULE.fullmatch(imported.module.strip()) is None:
            sink.error(
                imported.line,
                f"import from {shown(imported.module)} is not the message or service module of a ROS "
                "package, such as geometry_msgs.msg or std_srvs.srv",
            )
        for name in imported.classes:
            if name and re.fullmatch(_IDENTIFIER, name) is None:
                sink.error(
                    imported.line, f"python_class {shown(name)} is not a Python class name such as Odometry"
                )
    for table in glue.message_tables:
        if "$" in str(table.path):
            sink.error(
                table.line,
                f'message_table file {shown(str(table.path))} holds a "$": roslaunch, which loads the '
                "table, would read $(...) there as a substitution; rename the file",
            )


def _check_channel(channel: Channel, sink: DiagnosticSink) -> None:
    if not is_ros_name(channel.name):
        sink.error(
            channel.line,
            f"{channel.kind.value} name {shown(channel.name)} is not a ROS name: {ROS_NAME_RULE}",
        )
    if not is_message_type(channel.type_name):
        sink.error(
            channel.line,
            f"{TYPE_ATTRIBUTE[channel.kind]} {shown(channel.type_name)} of {shown(channel.name)} is not a "
            f"message type: {MESSAGE_TYPE_RULE}",
        )


# ---------------------------------------------------------------- checks


def check_types(glue: Glue, sink: DiagnosticSink, *, check_imports: bool) -> None:
    """Warns about types the glue cannot place and, with ``check_imports``, those that fail to
    import (never fatal: a machine without ROS just reports them)."""
    resolved: dict[TypeName, int] = {}
    for channel in glue.channels():
        type_name = glue.resolve_type(channel)
        if type_name is None:
            sink.warning(
                channel.line,
                f"type '{channel.type_name}' of {channel.name} is not "
                f'imported: add <import from="package.msg"><python_class>'
                f"{channel.type_name}</python_class></import> or write it "
                "as package/Type",
            )
        else:
            resolved.setdefault(type_name, channel.line)
    for imported in glue.imports:
        for name in imported.classes:
            if imported.module:
                resolved.setdefault(TypeName(imported.module, name), imported.line)
    if check_imports:
        for type_name, line in resolved.items():
            problem = _import_problem(type_name)
            if problem:
                sink.warning(line, f"cannot import {type_name}: {problem}")


def _import_problem(type_name: TypeName) -> str | None:
    if not is_ros_message_module(type_name.module):
        return None  # check_names reports it; importing it would run it
    try:
        module = importlib.import_module(type_name.module)
    except Exception as error:  # any failure of a third-party import is only reported
        return f"{type(error).__name__}: {error}"
    return None if hasattr(module, type_name.name) else f"{type_name.module} has no {type_name.name}"


def check_against_plp(
    glue: Glue, plp: PLP, sink: DiagnosticSink, *, sourced: frozenset[str] = frozenset()
) -> None:
    """Cross-checks a glue file with its PLP; ``sink`` belongs to the glue file.  ``sourced``: the
    execution parameters the module gets another way (a per-robot PLP's robot is its namespace)."""
    for location in glue.parameter_locations:
        _check_location(location, plp, sink)
    for binding in glue.variable_bindings:
        if plp.variable(binding.variable) is None:
            what = "a parameter" if plp.parameter(binding.variable) else "declared nowhere"
            sink.error(
                binding.line,
                f"variable_binding for '{binding.variable}', which is {what} "
                f"in {plp.name}; bindings compute the PLP's <var>s",
            )
        for name in names_used(binding.expression):
            if name not in plp.declared_names:
                sink.warning(
                    binding.line,
                    f"binding of '{binding.variable}' uses '{name}', which {plp.name} does not declare",
                )
    read_by_trigger = _read_by_trigger(glue, plp, sink)
    for ref in glue.planning_only:
        declared = plp.parameter(ref.name)
        if declared is None or declared not in plp.execution_parameters:
            sink.error(ref.line, f"planning_only '{ref}' is not an execution parameter of {plp.name}")
        elif glue.location(declared.ref) is not None or ref.name in read_by_trigger:
            sink.error(
                ref.line,
                f"'{ref}' is marked planning_only, but the glue also sends it to the module; "
                "remove one of the two",
            )
    for parameter in plp.execution_parameters:
        if (
            glue.location(parameter.ref) is None
            and parameter.name not in read_by_trigger
            and parameter.name not in sourced
            and not glue.is_planning_only(parameter.ref)
        ):
            sink.warning(
                glue.line,
                f"execution parameter '{parameter.ref}' of {plp.name} (line "
                f"{parameter.line}) has no source: no parameter_location sends it and no trigger "
                "field_value reads it; if only the planner needs it, add "
                f'<planning_only><param name="{parameter.name}"/></planning_only>',
            )
    if not glue.trigger_channels(plp):
        sink.warning(
            glue.line, f"nothing starts {plp.name}: locate its execution parameters or add a <trigger>"
        )
    if glue.done_when_sent is not None:
        for channel in glue.trigger_channels(plp):
            if channel.kind in ANSWERING_KINDS:
                sink.error(
                    glue.done_when_sent.line,
                    f"<done_when_sent> is for a module that answers nothing, but {plp.name} is "
                    f"started on the {channel.kind.value} {channel.name}, whose answer ends the run: "
                    "remove <done_when_sent>",
                )


def _read_by_trigger(glue: Glue, plp: PLP, sink: DiagnosticSink) -> set[str]:
    """The parameters the trigger's field values read; warns about names the PLP does not declare."""
    read: set[str] = set()
    for value in glue.trigger.field_values if glue.trigger is not None else ():
        for name in parameters_read(value.value):
            if name in plp.declared_names:
                read.add(name)
            else:
                sink.warning(
                    value.line,
                    f"field_value '{value.path}' reads '{name}', which {plp.name} does not declare",
                )
    return read


def _check_location(location: ParameterLocation, plp: PLP, sink: DiagnosticSink) -> None:
    ref = location.parameter
    declared = plp.parameter(ref.name)
    if declared is None:
        sink.error(location.line, f"parameter_location for '{ref}', which is not a parameter of {plp.name}")
        return
    if declared.fields != ref.fields:
        sink.error(
            location.line,
            f"parameter_location for '{ref}', but {plp.name} declares "
            f"'{declared.ref}' (line {declared.line}); the fields must match",
        )
        return
    part = location.part(declared.group)
    sent = declared.group is ParameterGroup.EXECUTION
    if part is not MessagePart.MESSAGE and (part in _SENT_PARTS) != sent:
        allowed = [p.value for p in _CHANNEL_PARTS[location.channel.kind] if (p in _SENT_PARTS) == sent]
        role = "is sent to the module" if sent else "is read from the module"
        sink.error(
            location.field.line if location.field else location.line,
            f"'{ref}' ({declared.group.value}) {role}, so it belongs in the "
            f"{' or '.join(allowed)} of {location.channel.name}, not in the {part.value}",
        )
