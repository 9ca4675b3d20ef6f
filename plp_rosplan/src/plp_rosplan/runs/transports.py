"""The transport of each glue channel kind (:mod:`plp_rosplan.runs.channel_transport`), and the
channel classes imported through it."""

from __future__ import annotations

from plp_rosplan.plp.glue import Channel, ChannelKind, Glue
from plp_rosplan.runs.action_transport import ActionTransport
from plp_rosplan.runs.channel_transport import Transport
from plp_rosplan.runs.message_types import ChannelTypes, MessageTypeError
from plp_rosplan.runs.service_transport import ServiceTransport
from plp_rosplan.runs.topic_transport import TopicTransport

TRANSPORTS: dict[ChannelKind, Transport] = {
    t.kind: t for t in (TopicTransport(), ServiceTransport(), ActionTransport())
}


def transport(channel: Channel) -> Transport:
    """The transport of ``channel``'s kind."""
    return TRANSPORTS[channel.kind]


def channel_types(glue: Glue, channel: Channel) -> ChannelTypes:
    """Imports the classes of ``channel``; :class:`MessageTypeError` says what is missing."""
    type_name = glue.resolve_type(channel)
    if type_name is None:
        raise MessageTypeError(
            f"type '{channel.type_name}' of {channel.name} is not imported: add "
            f'<import from="package.msg"><python_class>{channel.type_name}'
            "</python_class></import> or write it as package/Type"
        )
    return transport(channel).classes(channel, type_name)
