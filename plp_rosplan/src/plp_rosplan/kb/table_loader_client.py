"""Puts the messages of tables into the KB's message store (``~message_store/put``): the ROS edge of
``plp load-table``."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import rospy

from plp_rosplan.kb.convert import serialize_message
from plp_rosplan.srv import MessageStorePut


class LoadError(RuntimeError):
    """The store refused an entry or could not be reached (the message says which and why)."""


def start_loader_node() -> None:
    """Makes this process a ROS node, which service calls need (anonymous: several loaders may run)."""
    rospy.init_node("plp_load_table", anonymous=True, disable_signals=True)


def store_tables(
    tables: Sequence[tuple[str | Path, Sequence[tuple[str, Any]]]], knowledge_base: str, wait: float
) -> list[str]:
    """Stores the ``(object name, message)`` pairs of each table (all read and checked before);
    returns one line per table saying what was stored.  Raises :class:`LoadError`."""
    service = f"/{knowledge_base.strip('/')}/message_store/put"
    try:
        rospy.wait_for_service(service, wait)
    except rospy.ROSException:
        raise LoadError(
            f"{service} is not available after {wait:g} s: is the knowledge base running?"
        ) from None
    put = rospy.ServiceProxy(service, MessageStorePut)
    done = []
    for path, messages in tables:
        for name, message in messages:
            _put(put, service, name, message)
        done.append(f"{path}: stored {len(messages)} message(s) ({', '.join(n for n, _ in messages)})")
    return done


def _put(put: Any, service: str, name: str, message: Any) -> None:
    type_name, md5sum, data = serialize_message(message)
    try:
        reply = put(name, type_name, md5sum, data)
    except rospy.ServiceException as error:
        raise LoadError(f"{service} failed for '{name}': {error}") from None
    if not reply.success:
        raise LoadError(f"{service} refused '{name}': {reply.message}")
