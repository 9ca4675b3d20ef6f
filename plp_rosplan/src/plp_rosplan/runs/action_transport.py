"""actionlib actions: a trigger is a goal, its result answers it, feedback streams in on the way,
and stopping means cancelling the goal."""

from __future__ import annotations

from typing import Any

from plp_rosplan.plp.glue import Channel, ChannelKind, MessagePart, TypeName
from plp_rosplan.runs.channel_transport import ModulePort, Transport
from plp_rosplan.runs.message_types import ChannelTypes, check_action_name, import_class


class ActionTransport(Transport):
    kind = ChannelKind.ACTION
    sent_part = MessagePart.GOAL
    answer_part = MessagePart.RESULT
    answer_ends_work = True
    stopped_by_cancelling = True

    def classes(self, channel: Channel, type_name: TypeName) -> ChannelTypes:
        base = type_name.name[: -len("Action")] if type_name.name.endswith("Action") else type_name.name
        module = type_name.module.replace(".srv", ".msg")
        check_action_name(module, type_name.name, base)
        action = import_class(module, f"{base}Action")
        return ChannelTypes(
            channel,
            action,
            {
                MessagePart.GOAL: import_class(module, f"{base}Goal"),
                MessagePart.RESULT: import_class(module, f"{base}Result"),
                MessagePart.FEEDBACK: import_class(module, f"{base}Feedback"),
            },
        )

    def send(self, port: ModulePort, channel: Channel, message: Any, ticket: int) -> None:
        port.send_goal(channel, message, ticket)
