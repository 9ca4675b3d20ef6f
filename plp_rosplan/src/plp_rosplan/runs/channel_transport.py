"""What a kind of glue channel (topic, service, action) means to a run, without ROS.

A :class:`Transport` answers everything the dispatchers, the monitor and the generator ask about a
channel's kind: which message part a trigger writes and which one answers it, whether values
stream in on it, whether a third node can see a module being started on it, how a stop works, which
classes carry its messages, and how a message is sent through the module's port.  There is one
transport module per kind (``topic_transport``, ``service_transport``, ``action_transport``), listed
in :mod:`plp_rosplan.runs.transports`; a new kind is a new module there, its ``ChannelKind`` in the
glue reader, and its ROS endpoints in the two nodes that open channels (dispatcher and monitor).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any, ClassVar, Protocol

from plp_rosplan.plp.glue import Channel, ChannelKind, MessagePart, TypeName
from plp_rosplan.runs.message_types import ChannelTypes


class ModulePort(Protocol):
    """The module's channels.  ``call`` and ``send_goal`` return at once; the answer comes back
    through :meth:`DispatcherRuntime.on_module_end` with the same ``ticket`` (and action feedback
    through ``on_message``), so a late answer to an earlier run is recognised and ignored."""

    def publish(self, channel: Channel, message: Any) -> None: ...

    def call(self, channel: Channel, request: Any, ticket: int) -> None: ...

    def send_goal(self, channel: Channel, goal: Any, ticket: int) -> None: ...

    def cancel_goal(self, channel: Channel) -> None: ...

    def subscribers(self, channel: Channel) -> int | None:
        """How many nodes subscribe to a topic the port publishes on (None: cannot tell)."""


class Transport(ABC):
    """One kind of glue channel."""

    kind: ClassVar[ChannelKind]
    sent_part: ClassVar[MessagePart]
    """The part a trigger (or a stop) writes."""
    answer_part: ClassVar[MessagePart | None] = None
    """The part of the module's answer, which ends the run it was sent for; None: no answer."""
    streamed: ClassVar[bool] = False
    """Messages keep arriving on it: values are read by subscribing, not from an answer."""
    seen_by_monitor: ClassVar[bool] = True
    """A third node (the monitor) sees a module being started on it."""
    answer_ends_work: ClassVar[bool] = False
    """The answer says the module's work is done (an action result), not only that it has been
    started (a service response to a module that runs on)."""
    stopped_by_cancelling: ClassVar[bool] = False
    """A module started on it is stopped by cancelling what was sent, not by sending a message."""

    @abstractmethod
    def classes(self, channel: Channel, type_name: TypeName) -> ChannelTypes:
        """Imports the classes of the channel's messages; :class:`MessageTypeError` says what is
        missing."""

    @abstractmethod
    def send(self, port: ModulePort, channel: Channel, message: Any, ticket: int) -> None:
        """Sends a trigger or stop message; an answer comes back with ``ticket``."""
