"""A robot in the PDDL, a namespace in ROS: how one PLP library drives several robots.

A PLP is *per robot* when one of its execution parameters has the PDDL type ``robot`` (its *robot
parameter*).  Its glue says where that robot's module lives, in either of two ways::

    <!-- every channel name of the file is prefixed: /move_base becomes /robot1/move_base -->
    <plps:code_generator_glue xmlns:plps="PLP-schemas" namespace="/${robot}">

    <!-- or per channel, anywhere in the name -->
    <ROS_action name="/${robot}/move_base" action_type="move_base_msgs/MoveBaseAction">

``${name}`` stands for the object the planner passes for the execution parameter ``name``, and
must name the robot parameter: one dispatcher runs per robot (the README says why), so a
dispatcher's channels depend on its robot only.  :func:`check_templates` reports every other use
with its line; :func:`for_robot` gives the glue of one robot's modules.
"""

from __future__ import annotations

import re
from dataclasses import replace

from plp_rosplan.plp.diagnostics import DiagnosticSink
from plp_rosplan.plp.glue import Channel, ChannelCall, Glue
from plp_rosplan.plp.plp_model import PLP, Parameter

ROBOT_TYPE = "robot"
_TEMPLATE = re.compile(r"\$\{([^}]*)\}")


def robot_parameter(plp: PLP) -> Parameter | None:
    """The execution parameter that names the robot running ``plp``'s module, if it has one."""
    return next(
        (
            p
            for p in plp.execution_parameters
            if not p.fields and p.type is not None and p.type.strip().lower() == ROBOT_TYPE
        ),
        None,
    )


def template_names(text: str) -> list[str]:
    """The parameter names ``${...}`` in ``text`` refers to, in order."""
    return [m.group(1).strip() for m in _TEMPLATE.finditer(text)]


def is_templated(glue: Glue | None) -> bool:
    """Whether some channel name of ``glue`` depends on the robot."""
    if glue is None:
        return False
    return bool(glue.namespace) or any("$" in c.name for c in glue.channels())


def sourced_by_namespace(glue: Glue, plp: PLP) -> frozenset[str]:
    """The robot parameter of ``plp`` when ``glue``'s templates place the module under the robot's
    namespace: the module learns its robot from where it runs, not from a parameter_location."""
    robot = robot_parameter(plp)
    return frozenset({robot.name}) if robot is not None and is_templated(glue) else frozenset()


def _named_texts(glue: Glue) -> list[tuple[str, str, int]]:
    """Every text that may hold templates: (what, text, line), each written occurrence once."""
    texts = [("namespace", glue.namespace, glue.line)] if glue.namespace is not None else []
    channels = [loc.channel for loc in glue.parameter_locations]
    channels += [call.channel for call in (glue.trigger, glue.stop) if call is not None]
    seen: set[tuple[str, int]] = set()
    for channel in channels:
        if (channel.name, channel.line) not in seen:
            seen.add((channel.name, channel.line))
            texts.append((f"{channel.kind.value} name", channel.name, channel.line))
    return texts


def check_templates(glue: Glue, plp: PLP, sink: DiagnosticSink) -> None:
    """Errors for templates that name no robot parameter of ``plp``; ``sink`` is the glue file's."""
    robot = robot_parameter(plp)
    for what, text, line in _named_texts(glue):
        if what == "namespace" and not text.strip():
            sink.error(line, 'namespace is empty: write namespace="/${robot}" or leave it out')
        if _TEMPLATE.sub("", text).count("$"):
            sink.error(line, f'{what} "{text}" has a "$" outside a template: write ${{parameter}}')
        for name in template_names(text):
            declared = plp.parameter(name)
            if declared is None or declared not in plp.execution_parameters:
                known = ", ".join(p.name for p in plp.execution_parameters) or "none"
                what_it_is = "not a parameter" if declared is None else f"an {declared.group.value} parameter"
                sink.error(
                    line,
                    f'{what} "{text}" names ${{{name}}}, which is {what_it_is} of {plp.name} '
                    f"(its execution parameters: {known}); templates name the robot parameter",
                )
            elif declared != robot:
                sink.error(
                    line,
                    f'{what} "{text}" names ${{{name}}}, which is not {plp.name}\'s robot parameter: '
                    f"a template names the execution parameter of type {ROBOT_TYPE} "
                    "(one dispatcher runs per robot)",
                )


def namespaced(name: str, namespace: str) -> str:
    """``name`` inside ``namespace`` (``/move_base`` in ``/robot1`` is ``/robot1/move_base``)."""
    prefix = namespace.strip().strip("/")
    if not prefix:
        return name
    return f"/{prefix}/{name.lstrip('/')}"


def expand(text: str, robot: str) -> str:
    """``text`` with every template replaced by the robot's object name."""
    return _TEMPLATE.sub(robot, text)


def for_robot(glue: Glue, robot: str) -> Glue:
    """The glue of ``robot``'s module: every template and the namespace resolved.  Channels keep
    their lines, so errors about them still point at the glue file."""
    namespace = expand(glue.namespace, robot) if glue.namespace else ""

    def channel(c: Channel) -> Channel:
        return replace(c, name=namespaced(expand(c.name, robot), namespace))

    def call(c: ChannelCall | None) -> ChannelCall | None:
        return replace(c, channel=channel(c.channel)) if c is not None else None

    return replace(
        glue,
        parameter_locations=tuple(
            replace(loc, channel=channel(loc.channel)) for loc in glue.parameter_locations
        ),
        trigger=call(glue.trigger),
        stop=call(glue.stop),
        namespace=None,
    )


def dispatched_robot(plp: PLP, pddl_keys: dict[str, str], bindings: dict[str, str]) -> str | None:
    """The robot a dispatched action of ``plp`` is for: the object of its robot parameter."""
    robot = robot_parameter(plp)
    if robot is None:
        return None
    key = pddl_keys.get(robot.name)
    return bindings.get(key) if key is not None else None
