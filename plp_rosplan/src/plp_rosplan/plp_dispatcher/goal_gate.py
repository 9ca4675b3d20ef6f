"""Action goals on their way to a server, so that a cancel that overtakes its goal is not lost.

The ROS edge sends a goal from a thread that first waits for the action server.  A run that ends
at once (a cancel from the plan dispatcher, a failure) cancels the goal while that thread may still
be waiting; cancelling then would reach the action client before the goal does, and the goal, sent
afterwards, would run to its end unwatched: a robot driving away after its plan was dropped.  The
gate holds such a goal back instead.  Sending and cancelling take one lock, so each cancel either
withdraws the goal before it is sent or cancels it after.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Hashable


class GoalGate:
    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._waiting: dict[Hashable, int] = {}  # channel -> ticket of the goal not sent yet

    def hand_over(self, channel: Hashable, ticket: int) -> None:
        """A goal with ``ticket`` will be sent on ``channel`` (it replaces one still waiting)."""
        with self._lock:
            self._waiting[channel] = ticket

    def send(self, channel: Hashable, ticket: int, send: Callable[[], None]) -> bool:
        """Runs ``send`` unless the goal was cancelled or replaced while it waited; True if sent."""
        with self._lock:
            if self._waiting.get(channel) != ticket:
                return False
            del self._waiting[channel]
            send()
            return True

    def cancel(self, channel: Hashable, cancel: Callable[[], None]) -> None:
        """Withdraws the goal still waiting on ``channel``, or else runs ``cancel`` (the sent one's)."""
        with self._lock:
            if self._waiting.pop(channel, None) is None:
                cancel()
