"""Timed knowledge fires when due, without a timer ticking while nothing is pending."""

import threading
import time

from kb_fixtures import NOW

from plp_rosplan.kb.items import fact
from plp_rosplan.kb.timed_firing import TimedFiring

SECOND = 1_000_000_000
WAIT = 10.0  # seconds a test waits for what must happen much sooner


class Pending:
    """Due times (ns) standing for the KB state; records the calls the thread makes."""

    def __init__(self, times=(), error=None):
        self.times = list(times)
        self.error = error
        self.looked = 0
        self.fired_at: list[int] = []
        self.fired = threading.Event()

    def next_due(self):
        self.looked += 1
        return min(self.times, default=None)

    def fire(self, now):
        self.fired_at.append(now)
        if self.error is None:
            self.times = [t for t in self.times if t > now]
        self.fired.set()
        return self.error


def firing(condition, pending, now, longest_wait=60.0, retry=0.1):
    return TimedFiring(condition, pending.next_due, pending.fire, now, longest_wait, retry)


def test_an_item_fires_at_its_time_not_before(rich):
    condition = threading.Condition()
    started = time.monotonic_ns()

    def now():  # 0.3 s before the fixture's first timed fact, (charging r1) at NOW + 10 s
        return NOW + 10 * SECOND - 300_000_000 + time.monotonic_ns() - started

    fired = threading.Event()
    seen: list[int] = []

    def fire(at):
        seen.append(at)
        fired.set()
        return rich.fire_due(at)[1]

    with condition:
        assert rich.query([fact("charging", "r1")]) == [False]
    thread = TimedFiring(condition, lambda: rich.state.next_due, fire, now, longest_wait=60.0, retry=0.1)
    thread.start()
    assert fired.wait(WAIT)
    thread.stop()
    assert seen[0] >= NOW + 10 * SECOND
    assert rich.query([fact("charging", "r1")]) == [True]
    assert rich.state.next_due == NOW + 12_500_000_000  # the next ones wait for their own time


def test_nothing_pending_means_no_ticking():
    condition, pending = threading.Condition(), Pending()
    thread = firing(condition, pending, time.monotonic_ns)
    thread.start()
    time.sleep(0.3)
    thread.stop()
    assert pending.looked == 1 and pending.fired_at == []


def test_a_new_item_wakes_the_thread():
    condition, pending = threading.Condition(), Pending()
    thread = firing(condition, pending, time.monotonic_ns, longest_wait=60.0)
    thread.start()
    time.sleep(0.1)
    with condition:
        pending.times.append(time.monotonic_ns())
        thread.changed()
    assert pending.fired.wait(WAIT)  # long before the 60 s the thread would otherwise sleep
    thread.stop()
    assert pending.times == []


def test_the_clock_is_looked_at_again_after_the_longest_wait():
    """A clock the wait does not follow (simulated time): the item fires once that clock passes it."""
    condition, pending = threading.Condition(), Pending([NOW + SECOND])
    clock = [NOW]
    thread = firing(condition, pending, lambda: clock[0], longest_wait=0.05)
    thread.start()
    time.sleep(0.2)
    assert pending.fired_at == []
    clock[0] = NOW + 2 * SECOND  # jumps, as simulated time does, without any call
    assert pending.fired.wait(WAIT)
    thread.stop()
    assert pending.fired_at == [NOW + 2 * SECOND]


def test_a_failing_commit_is_retried_after_a_pause():
    condition, pending = threading.Condition(), Pending([0], error="disk full")
    thread = firing(condition, pending, time.monotonic_ns, retry=0.1)
    thread.start()
    time.sleep(0.35)
    thread.stop()
    assert 1 <= len(pending.fired_at) <= 5
