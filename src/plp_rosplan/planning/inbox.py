"""The latest text received on a topic, and a wait for the first one.

A node whose service works on what a topic brings (the planner interface on the problem instance)
may be called before the publisher's first message reached it: both nodes have just started, and a
subscriber's connection is made after both registered.  The publisher latches its topic, so the
message comes as soon as the connection is up; the service waits for it a little instead of
refusing at once.
"""

from __future__ import annotations

import threading


class Inbox:
    def __init__(self) -> None:
        self._condition = threading.Condition()
        self._text: str | None = None

    def put(self, text: str) -> None:
        with self._condition:
            self._text = text
            self._condition.notify_all()

    def latest(self, wait: float) -> str | None:
        """The latest text; if none came yet, the first one within ``wait`` seconds, else None."""
        with self._condition:
            self._condition.wait_for(lambda: self._text is not None, wait)
            return self._text
