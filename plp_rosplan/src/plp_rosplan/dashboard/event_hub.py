"""The mission state behind one lock, and the server-sent events it hands to the page's connections.

Each change becomes one numbered event per changed section (the section whole, so a page that
missed events only needs the newest of each).  The buffer keeps the last ``most_events``, and no
more than ``most_bytes`` of text; a page
reconnecting with an older ``Last-Event-ID`` than the buffer holds gets a full snapshot instead.
At most ``most_clients`` pages are connected at once; one more is refused, so neither memory nor
threads grow with the number of browsers pointed at the robot.
"""

from __future__ import annotations

import json
import threading
from collections import deque
from collections.abc import Callable

from plp_rosplan.dashboard.mission import SECTIONS, Mission

MOST_EVENTS = 500
MOST_EVENT_BYTES = 8_000_000  # the buffer's text, whatever the size of each section
MOST_CLIENTS = 8


class EventHub:
    def __init__(
        self,
        mission: Mission,
        most_events: int = MOST_EVENTS,
        most_clients: int = MOST_CLIENTS,
        most_bytes: int = MOST_EVENT_BYTES,
    ):
        self._mission = mission
        self._condition = threading.Condition()
        self._events: deque[tuple[int, str]] = deque()  # (id, SSE text)
        self._most_events = most_events
        self._most_bytes = most_bytes
        self._bytes = 0
        self._last_id = 0
        self._most_clients = most_clients
        self._clients = 0
        self._closed = False

    def update(self, change: Callable[[Mission], set[str]]) -> None:
        """Applies ``change`` to the mission and queues one event per section it changed."""
        with self._condition:
            changed = change(self._mission)
            for name in SECTIONS:
                if name in changed:
                    self._last_id += 1
                    data = json.dumps({"section": name, "data": self._mission.section(name)})
                    self._keep(f"id: {self._last_id}\nevent: section\ndata: {data}\n\n")
            if changed:
                self._condition.notify_all()

    def _keep(self, text: str) -> None:
        self._events.append((self._last_id, text))
        self._bytes += len(text)
        while len(self._events) > self._most_events or (
            self._bytes > self._most_bytes and len(self._events) > 1
        ):
            self._bytes -= len(self._events.popleft()[1])

    @property
    def buffered(self) -> tuple[int, int]:
        """(events, characters) in the buffer."""
        with self._condition:
            return len(self._events), self._bytes

    def snapshot(self) -> tuple[int, dict]:
        with self._condition:
            return self._last_id, self._mission.snapshot()

    def snapshot_event(self) -> tuple[int, str]:
        last, snapshot = self.snapshot()
        return last, f"id: {last}\nevent: snapshot\ndata: {json.dumps(snapshot)}\n\n"

    def join(self) -> bool:
        """Takes a connection slot; False when all are taken."""
        with self._condition:
            if self._clients >= self._most_clients or self._closed:
                return False
            self._clients += 1
            return True

    def leave(self) -> None:
        with self._condition:
            self._clients -= 1

    @property
    def clients(self) -> int:
        with self._condition:
            return self._clients

    @property
    def closed(self) -> bool:
        with self._condition:
            return self._closed

    def close(self) -> None:
        with self._condition:
            self._closed = True
            self._condition.notify_all()

    def events_after(self, last_id: int, timeout: float) -> tuple[int, list[str]] | None:
        """The events after ``last_id``, waiting up to ``timeout`` for one; None when the page must
        start over from a snapshot (its events left the buffer) or the hub closed."""
        with self._condition:
            self._condition.wait_for(lambda: self._last_id > last_id or self._closed, timeout)
            if self._closed:
                return None
            if self._last_id == last_id:
                return last_id, []
            if not self._events or self._events[0][0] > last_id + 1:
                return None
            return self._last_id, [text for number, text in self._events if number > last_id]
