"""One transport per glue channel kind: what each sends, what answers it, how it is stopped."""

from plp_rosplan.plp.glue import Channel, ChannelKind, MessagePart
from plp_rosplan.runs.transports import TRANSPORTS, transport


class Port:
    def __init__(self):
        self.sent: list[tuple[str, str, object, int | None]] = []

    def publish(self, channel, message):
        self.sent.append(("publish", channel.name, message, None))

    def call(self, channel, request, ticket):
        self.sent.append(("call", channel.name, request, ticket))

    def send_goal(self, channel, goal, ticket):
        self.sent.append(("send_goal", channel.name, goal, ticket))

    def cancel_goal(self, channel):
        self.sent.append(("cancel_goal", channel.name, None, None))


def test_every_channel_kind_has_its_transport():
    assert set(TRANSPORTS) == set(ChannelKind)
    assert all(t.kind is kind for kind, t in TRANSPORTS.items())


def test_each_transport_sends_through_its_own_port_method():
    port = Port()
    for kind, name in (
        (ChannelKind.TOPIC, "/cmd"),
        (ChannelKind.SERVICE, "/start"),
        (ChannelKind.ACTION, "/go"),
    ):
        channel = Channel(kind, name, "std_msgs/String")
        transport(channel).send(port, channel, "message", 7)
    assert port.sent == [
        ("publish", "/cmd", "message", None),
        ("call", "/start", "message", 7),
        ("send_goal", "/go", "message", 7),
    ]


def test_what_each_kind_writes_reads_and_shows():
    topic, service, action = (
        TRANSPORTS[k] for k in (ChannelKind.TOPIC, ChannelKind.SERVICE, ChannelKind.ACTION)
    )
    assert [t.sent_part for t in (topic, service, action)] == [
        MessagePart.MESSAGE,
        MessagePart.REQUEST,
        MessagePart.GOAL,
    ]
    assert [t.answer_part for t in (topic, service, action)] == [
        None,
        MessagePart.RESPONSE,
        MessagePart.RESULT,
    ]
    assert [t.streamed for t in (topic, service, action)] == [True, False, False]
    assert [t.seen_by_monitor for t in (topic, service, action)] == [True, False, True]
    assert [t.stopped_by_cancelling for t in (topic, service, action)] == [False, False, True]
    assert [t.answer_ends_work for t in (topic, service, action)] == [False, False, True]
