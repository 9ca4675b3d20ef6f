"""The latest message received on a topic, a wait for the first one, and a wait for a new one.

A node whose service works on what a topic brings may be called before the message reached it.
The planner interface may be asked to plan before the first problem instance came: both nodes have
just started, and a subscriber's connection is made after both registered.  The parser and the plan
dispatcher are asked to parse or dispatch "the last output or plan" right after its publisher
answered its own service, while the message is still on its way: taking the one before would
parse or dispatch the previous plan.  The publishers latch their topics, so the message comes
within moments; the service waits for it a little instead of acting on the old one.
"""

from __future__ import annotations

import threading
from typing import Generic, TypeVar

T = TypeVar("T")


class Inbox(Generic[T]):
    def __init__(self) -> None:
        self._condition = threading.Condition()
        self._value: T | None = None
        self._new = False  # received since the last take()

    def put(self, value: T) -> None:
        with self._condition:
            self._value = value
            self._new = True
            self._condition.notify_all()

    def latest(self, wait: float) -> T | None:
        """The latest value; if none came yet, the first one within ``wait`` seconds, else None."""
        with self._condition:
            self._condition.wait_for(lambda: self._value is not None, wait)
            return self._value

    def take(self, wait: float) -> tuple[T | None, bool]:
        """The latest value and whether it is new: received since the last take, or within ``wait``
        seconds of this call.  A value not new is the one taken last time (None if none came)."""
        with self._condition:
            new = self._condition.wait_for(lambda: self._new, wait)
            self._new = False
            return self._value, new
