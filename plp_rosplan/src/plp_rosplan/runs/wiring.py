"""Which ROS channels a PLP's dispatcher uses, and for what, derived once from the PLP and its glue.

- *Triggers* start the module: the glue's ``<trigger>``, else every channel that carries an execution
  parameter (the original toolchain's rule: one message per topic, fields filled from parameters).
- *Writings* put execution parameters into the trigger messages (a topic message, a service request,
  an action goal).
- *Readings* take parameter values out of messages the module sends: subscribed topics, the trigger
  service's response, the trigger action's result and feedback.
- *Stop* is the glue's ``<stop>``; without one an action trigger is stopped by cancelling its goal.

The same wiring feeds the generator's checks and the running dispatcher, so both see one meaning.
"""

from __future__ import annotations

from dataclasses import dataclass

from plp_rosplan.plp.glue import (
    Channel,
    ChannelCall,
    FieldValue,
    Glue,
    MessagePart,
    ParameterLocation,
)
from plp_rosplan.plp.plp_model import PLP, Parameter, ParameterGroup
from plp_rosplan.runs.transports import transport


@dataclass(frozen=True)
class Route:
    """A parameter and the place in a channel's message that holds it."""

    parameter: Parameter
    location: ParameterLocation
    part: MessagePart

    @property
    def channel(self) -> Channel:
        return self.location.channel


@dataclass(frozen=True)
class Trigger:
    """One message that starts the module: its channel, constants, and parameters to fill in."""

    channel: Channel
    constants: tuple[FieldValue, ...] = ()
    writings: tuple[Route, ...] = ()

    @property
    def part(self) -> MessagePart:
        return transport(self.channel).sent_part


@dataclass(frozen=True)
class Wiring:
    triggers: tuple[Trigger, ...] = ()
    readings: tuple[Route, ...] = ()
    stop: ChannelCall | None = None
    unrouted: tuple[Route, ...] = ()  # located where the dispatcher can neither send nor read

    @property
    def subscriptions(self) -> tuple[Channel, ...]:
        """Channels to subscribe to (topics), each once."""
        return tuple(dict.fromkeys(r.channel for r in self.readings if transport(r.channel).streamed))

    def readings_from(self, channel: Channel, part: MessagePart) -> tuple[Route, ...]:
        return tuple(r for r in self.readings if r.channel == channel and r.part is part)

    @property
    def cancellable_trigger(self) -> Trigger | None:
        """The trigger whose sending is withdrawn to stop the module (an action goal)."""
        return next((t for t in self.triggers if transport(t.channel).stopped_by_cancelling), None)

    def routes_of(self, parameter: Parameter) -> tuple[Route, ...]:
        return tuple(r for t in self.triggers for r in t.writings if r.parameter == parameter)

    @property
    def cancels_action(self) -> bool:
        """Whether stopping means cancelling the trigger action's goal."""
        if self.stop is not None:
            return transport(self.stop.channel).stopped_by_cancelling
        return self.cancellable_trigger is not None


def wire(plp: PLP, glue: Glue | None) -> Wiring:
    """The wiring of ``plp``; a PLP without glue has none (it can only be monitored, not started)."""
    if glue is None:
        return Wiring()
    trigger_channels = glue.trigger_channels(plp)
    routes = [
        Route(p, loc, loc.part(p.group))
        for p in plp.parameters
        if p.group is not ParameterGroup.NON_OBSERVABLE and (loc := glue.location(p.ref)) is not None
    ]
    triggers = []
    for channel in trigger_channels:
        constants = glue.trigger.field_values if glue.trigger is not None else ()
        writings = tuple(r for r in routes if r.channel == channel and r.part is transport(channel).sent_part)
        triggers.append(Trigger(channel, constants, writings))
    readings, unrouted = [], []
    for route in routes:
        sent = route.part is transport(route.channel).sent_part
        if route.parameter.group is ParameterGroup.EXECUTION:
            if not (sent and route.channel in trigger_channels):
                unrouted.append(route)
        elif transport(route.channel).streamed or (route.channel in trigger_channels and not sent):
            readings.append(route)
        else:
            unrouted.append(route)
    return Wiring(tuple(triggers), tuple(readings), glue.stop, tuple(unrouted))
