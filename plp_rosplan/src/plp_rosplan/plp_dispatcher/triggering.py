"""Starting and stopping a module through its glue channels: the messages, and sending them.

A trigger message is the channel's empty message (topic message, service request, action goal)
with the glue's constants written first and the execution parameters after them, each converted to
its field's ROS type (a PDDL object name is text; ``"3"`` fills a float64 field as 3.0).  Stopping
sends the glue's ``<stop>`` (a message or a service call with constant fields); without one, an
action trigger is stopped by cancelling its goal.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from plp_rosplan.plp.evaluation import Environment, EvaluationError, evaluate, write_path
from plp_rosplan.plp.glue import Channel
from plp_rosplan.plp.plp_model import Parameter
from plp_rosplan.plp.value_sources import Lookups, SourceEnvironment
from plp_rosplan.runs.channel_transport import ModulePort
from plp_rosplan.runs.message_types import (
    ChannelTypes,
    MessageTypeError,
    convert_value,
    field_type,
)
from plp_rosplan.runs.transports import transport
from plp_rosplan.runs.values import ParameterValues
from plp_rosplan.runs.wiring import Trigger, Wiring

__all__ = ["ModuleDriver", "ModulePort", "TriggerError"]


class TriggerError(ValueError):
    """A trigger or stop message that cannot be built (the message says which field and why)."""


class ModuleDriver:
    def __init__(
        self,
        wiring: Wiring,
        types: Mapping[Channel, ChannelTypes],
        unavailable: Mapping[Channel, str],
        port: ModulePort,
    ):
        self.wiring, self.types, self.unavailable, self.port = wiring, types, unavailable, port
        self._tickets = 0
        self._constant_paths = {c.path for t in wiring.triggers for c in t.constants}

    # ------------------------------------------------------------ what the parameters need

    def expected_type(self, parameter: Parameter) -> str | None:
        """The ROS type the trigger's field for ``parameter`` holds (None when unknown)."""
        for route in self.wiring.routes_of(parameter):
            types = self.types.get(route.channel)
            if types is None:
                continue
            try:
                cls = types.part_class(route.part)
                if route.location.field is None:
                    return getattr(cls, "_type", None)
                return field_type(cls, route.location.field.path)
            except MessageTypeError:
                continue
        return None

    def set_by_glue(self, parameter: Parameter) -> bool:
        """Whether a constant of the glue's trigger fills ``parameter``'s field."""
        return any(
            r.location.field is not None and r.location.field.path in self._constant_paths
            for r in self.wiring.routes_of(parameter)
        )

    def unavailable_triggers(self) -> list[str]:
        return [self.unavailable[t.channel] for t in self.wiring.triggers if t.channel in self.unavailable]

    # ------------------------------------------------------------ starting

    def messages(self, values: ParameterValues, lookups: Lookups | None = None) -> list[tuple[Trigger, Any]]:
        """One message per trigger; raises :class:`TriggerError` naming every field that fails.
        ``lookups`` answer the glue's values from data (:mod:`plp_rosplan.plp.value_sources`)."""
        built, problems = [], []
        env = SourceEnvironment.over(values.environment(), lookups, values.plp.declared_names)
        for trigger in self.wiring.triggers:
            try:
                built.append((trigger, self._build(trigger, env, values)))
            except (ValueError, MessageTypeError, EvaluationError) as error:
                problems.append(f"cannot fill the {trigger.part.value} of {trigger.channel.name}: {error}")
        if problems:
            raise TriggerError("; ".join(problems))
        return built

    def _build(self, trigger: Trigger, env: Environment, values: ParameterValues | None) -> Any:
        types = self.types[trigger.channel]
        message = types.new(trigger.part)
        cls = types.part_class(trigger.part)
        for constant in trigger.constants:
            try:
                value = evaluate(constant.value, env)
            except EvaluationError as error:
                raise EvaluationError(f"{constant.path}: {error}") from None
            write_path(message, constant.path, convert_value(value, field_type(cls, constant.path)))
        if values is None:
            return message
        for route in trigger.writings:
            try:
                value = values.value(route.parameter)
            except EvaluationError:
                continue  # a glue constant fills it (the resolution made sure)
            if route.location.field is None:
                message = convert_value(value, getattr(cls, "_type", ""))
                continue
            try:
                write_path(
                    message,
                    route.location.field.path,
                    convert_value(value, field_type(cls, route.location.field.path)),
                )
            except ValueError as error:
                raise ValueError(f"{route.parameter.ref} into {route.location.field.path}: {error}") from None
        return message

    def send(self, messages: list[tuple[Trigger, Any]]) -> int | None:
        """Sends the messages; returns the ticket of the call or goal whose answer ends the run
        (None when the module is only sent topic messages)."""
        ticket = None
        for trigger, message in messages:
            sending = transport(trigger.channel)
            if sending.answer_part is not None:
                self._tickets += 1
                ticket = self._tickets
            sending.send(self.port, trigger.channel, message, self._tickets)
        return ticket

    def unheard(self, messages: list[tuple[Trigger, Any]]) -> list[str]:
        """The topics among ``messages`` that nobody subscribed to when they were published."""
        return [
            trigger.channel.name
            for trigger, _ in messages
            if transport(trigger.channel).answer_part is None and self.port.subscribers(trigger.channel) == 0
        ]

    # ------------------------------------------------------------ stopping

    def stop(self, goal_active: bool) -> str:
        """Stops the module; returns "" or why it could not be stopped."""
        call = self.wiring.stop
        if call is not None and not transport(call.channel).stopped_by_cancelling:
            if call.channel in self.unavailable:
                return f"cannot stop the module: {self.unavailable[call.channel]}"
            try:
                message = self._build(Trigger(call.channel, call.field_values), Environment(), None)
            except (ValueError, MessageTypeError, EvaluationError) as error:
                return f"cannot build the stop message: {error}"
            stopping = transport(call.channel)
            if stopping.answer_part is not None:
                self._tickets += 1  # nobody waits for the stop call's answer
            stopping.send(self.port, call.channel, message, self._tickets)
        elif self.wiring.cancels_action and goal_active:
            cancelled = self.wiring.cancellable_trigger
            channel = call.channel if call is not None else cancelled.channel if cancelled else None
            if channel is not None:
                self.port.cancel_goal(channel)
        return ""
