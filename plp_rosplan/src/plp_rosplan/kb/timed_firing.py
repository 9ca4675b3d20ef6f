"""When the knowledge base's timed knowledge falls due: one thread, asleep while nothing is pending.

A timer ticking at the KB's rate costs a running KB CPU all the time (a 100 Hz rospy timer about
3% of a core), though most KBs never hold timed knowledge.  This thread sleeps on the KB's lock
(a ``threading.Condition``) until the earliest pending item's time, or until a call changed what
is pending (``changed``), fires what is due with the lock held, and sleeps again.  No wait is longer
than ``longest_wait`` seconds, so that an item still fires on time when the clock is not the one
the thread waits with (simulated ROS time, a wall clock set forward).  A firing whose commit failed
is tried again ``retry`` seconds later, never in a busy loop.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

_NS = 1e9


class TimedFiring:
    def __init__(
        self,
        condition: threading.Condition,
        next_due: Callable[[], int | None],
        fire: Callable[[int], str | None],
        now: Callable[[], int],
        longest_wait: float,
        retry: float,
    ) -> None:
        """``next_due()`` the earliest pending time (ns) or None; ``fire(now)`` fires what is due and
        returns an error or None; both are called with the condition's lock held."""
        self._condition = condition
        self._next_due = next_due
        self._fire = fire
        self._now = now
        self._longest_wait = longest_wait
        self._retry = retry
        self._stopped = False
        self._thread = threading.Thread(target=self._run, name="timed knowledge", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def changed(self) -> None:
        """What is pending may have changed; call it with the condition's lock held."""
        self._condition.notify_all()

    def stop(self) -> None:
        with self._condition:
            self._stopped = True
            self._condition.notify_all()
        self._thread.join()

    def _run(self) -> None:
        with self._condition:
            while not self._stopped:
                due = self._next_due()
                if due is None:
                    self._condition.wait()
                    continue
                now = self._now()
                if due > now:
                    self._condition.wait(min((due - now) / _NS, self._longest_wait))
                elif self._fire(now) is not None:
                    self._condition.wait(self._retry)
