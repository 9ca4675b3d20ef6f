"""What the monitor listens to for each PLP, derived from its glue through the dispatcher's wiring
(:func:`plp_rosplan.runs.wiring.wire`), so monitor and dispatcher read a glue file alike.

A module starts when a message arrives on its trigger topic, or an actionlib goal on
``<action>/goal``; the actionlib result (``<action>/result``) ends it, ``<action>/cancel`` and the
glue's ``stop`` message on a topic preempt it (on the trigger topic itself, the stop is told from a
start by its constant fields).  **A service call cannot be seen** by a third node in ROS 1: a module
started through a service is seen only when a dispatcher drives it, from the dispatcher's
``ACTION_ENABLED`` feedback (its parameters are then those of the ``action_dispatch`` message);
a script that calls the service directly goes unseen.  Likewise values in a service response.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from plp_rosplan.plp.evaluation import Environment, EvaluationError, evaluate, read_path
from plp_rosplan.plp.glue import Channel, ChannelCall, Glue
from plp_rosplan.plp.library_loader import Library
from plp_rosplan.plp.plp_model import PLP, Parameter
from plp_rosplan.plp.robot_scope import for_robot, is_templated, robot_parameter
from plp_rosplan.runs.transports import transport
from plp_rosplan.runs.wiring import Route, Trigger, Wiring, wire


@dataclass(frozen=True)
class Watch:
    """The channels of one PLP the monitor follows."""

    plp: PLP
    wiring: Wiring
    seen_triggers: tuple[Trigger, ...]
    """Triggers on channels where the monitor sees a start (topics, actions)."""
    unseen_triggers: tuple[Trigger, ...]
    """Triggers it cannot see (service calls)."""
    stop: ChannelCall | None
    """The glue's stop, when it is a message the monitor can see (on a topic)."""

    @property
    def seen_only_through_dispatcher(self) -> bool:
        """Whether the module's start cannot be observed on ROS (it is started by a service)."""
        return bool(self.unseen_triggers) and not self.seen_triggers

    @property
    def triggered_parameters(self) -> frozenset[Parameter]:
        return frozenset(r.parameter for t in self.seen_triggers for r in t.writings)


def watch(plp: PLP, glue: Glue | None) -> Watch:
    wiring = wire(plp, glue)
    seen = tuple(t for t in wiring.triggers if transport(t.channel).seen_by_monitor)
    unseen = tuple(t for t in wiring.triggers if not transport(t.channel).seen_by_monitor)
    stop = wiring.stop
    if stop is not None and not (
        transport(stop.channel).seen_by_monitor and transport(stop.channel).streamed
    ):
        stop = None
    return Watch(plp, wiring, seen, unseen, stop)


def robot_watches(library: Library, robots: Sequence[str]) -> list[tuple[str, str | None, Watch]]:
    """(PLP, robot, watch) for every module to follow: a per-robot PLP whose glue places its module
    in the robot's namespace once per robot of ``robots``, on that robot's channels; any other
    once, with no robot."""
    found: list[tuple[str, str | None, Watch]] = []
    for name, plp in library.plps.items():
        glue = library.glue_for(name)
        if robots and glue is not None and robot_parameter(plp) is not None and is_templated(glue):
            found += [(name, robot, watch(plp, for_robot(glue, robot))) for robot in robots]
        else:
            found.append((name, None, watch(plp, glue)))
    return found


def is_stop(stop: ChannelCall | None, channel: Channel, message: Any) -> bool:
    """Whether ``message`` on ``channel`` is the glue's stop message: its channel, with the stop's
    constant fields (a command topic may carry both starts and stops, e.g. ``data: 'stop'``)."""
    if stop is None or stop.channel != channel:
        return False
    for constant in stop.field_values:
        try:
            if read_path(message, constant.path) != evaluate(constant.value, Environment()):
                return False
        except EvaluationError:
            return False
    return True


def arguments(routes: tuple[Route, ...], message: Any) -> tuple[dict[Parameter, Any], list[str]]:
    """The execution parameters a trigger message carries, and what could not be read from it."""
    values, problems = {}, []
    for route in routes:
        path = route.location.field.path if route.location.field is not None else None
        try:
            values[route.parameter] = message if path is None else read_path(message, path)
        except EvaluationError as error:
            problems.append(f"{route.parameter.ref} from {route.channel.name}: {error}")
    return values, problems


def dispatched_arguments(
    plp: PLP, pddl_parameters: Mapping[str, str], dispatch: Mapping[str, str]
) -> dict[Parameter, Any]:
    """Execution parameters from an ``action_dispatch`` message's parameters (PDDL name ->
    object), through the compiler's mapping of PDDL parameter names to PLP parameter names."""
    values = {}
    for key, value in dispatch.items():
        parameter = plp.parameter(pddl_parameters.get(key, key))
        if parameter is not None and parameter in plp.execution_parameters:
            values[parameter] = value
    return values
