"""ROS topics: a trigger is a published message, values stream in on subscriptions, nothing answers."""

from __future__ import annotations

from typing import Any

from plp_rosplan.plp.glue import Channel, ChannelKind, MessagePart, TypeName
from plp_rosplan.runs.channel_transport import ModulePort, Transport
from plp_rosplan.runs.message_types import ChannelTypes, MessageTypeError, import_class


class TopicTransport(Transport):
    kind = ChannelKind.TOPIC
    sent_part = MessagePart.MESSAGE
    streamed = True

    def classes(self, channel: Channel, type_name: TypeName) -> ChannelTypes:
        cls = import_class(type_name.module, type_name.name)
        if not hasattr(cls, "_slot_types"):
            raise MessageTypeError(f"{type_name} is not a ROS message class")
        return ChannelTypes(channel, cls, {MessagePart.MESSAGE: cls})

    def send(self, port: ModulePort, channel: Channel, message: Any, ticket: int) -> None:
        port.publish(channel, message)
