"""ROS services: a trigger is a request, its response answers it; a third node cannot see a call."""

from __future__ import annotations

from typing import Any

from plp_rosplan.plp.glue import Channel, ChannelKind, MessagePart, TypeName
from plp_rosplan.runs.channel_transport import ModulePort, Transport
from plp_rosplan.runs.message_types import ChannelTypes, MessageTypeError, import_class


class ServiceTransport(Transport):
    kind = ChannelKind.SERVICE
    sent_part = MessagePart.REQUEST
    answer_part = MessagePart.RESPONSE
    seen_by_monitor = False  # ROS 1 shows no service call to a third node

    def classes(self, channel: Channel, type_name: TypeName) -> ChannelTypes:
        module = (
            type_name.module.replace(".msg", ".srv")
            if type_name.module.endswith(".msg")
            else type_name.module
        )
        cls: Any = import_class(module, type_name.name)  # genpy's generated classes are untyped
        if not hasattr(cls, "_request_class"):
            raise MessageTypeError(f"{module}.{type_name.name} is not a ROS service class")
        return ChannelTypes(
            channel, cls, {MessagePart.REQUEST: cls._request_class, MessagePart.RESPONSE: cls._response_class}
        )

    def send(self, port: ModulePort, channel: Channel, message: Any, ticket: int) -> None:
        port.call(channel, message, ticket)
