"""The ROS master's answer to ``plp scaffold``: the type of a running action server, service or topic."""

from __future__ import annotations

import rosgraph
import rosservice

from plp_rosplan.plp.glue import ChannelKind


class ChannelNotFound(RuntimeError):
    """No master answers, or it does not know the name (the message says what to do)."""


def channel_type(kind: ChannelKind, name: str) -> str:
    """``pkg/Type`` of ``name``: an action server by its ``<name>/goal`` topic."""
    if not rosgraph.is_master_online():
        raise ChannelNotFound(
            f"no ROS master answers at {rosgraph.get_master_uri()} (ROS_MASTER_URI): start roscore and "
            "your module, or give the channel's type with --type pkg/Type"
        )
    if kind is ChannelKind.SERVICE:
        found = rosservice.get_service_type(name)
        if not found:
            raise ChannelNotFound(f"no service {name} is advertised: is the module running?")
        return str(found)
    topics = dict(rosgraph.Master("/plp_scaffold").getTopicTypes())
    topic = f"{name.rstrip('/')}/goal" if kind is ChannelKind.ACTION else name
    found = topics.get(topic)
    if found is None:
        what = "action server" if kind is ChannelKind.ACTION else "topic"
        raise ChannelNotFound(
            f"no {what} {name} is known to the master (no topic {topic}): is the module running?"
        )
    return str(found)[: -len("Goal")] if kind is ChannelKind.ACTION else str(found)
