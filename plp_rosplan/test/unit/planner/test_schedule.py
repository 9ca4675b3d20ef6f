"""The schedule of a sequential plan: what it orders, what it lets overlap, and when it gives up."""

import pytest

from plp_rosplan.planner.schedule import EPSILON, Point, ScheduleError, Step, schedule


def fact(name, *arguments):
    return (name, tuple(arguments))


def step(duration, start_reads=(), start_writes=(), end_writes=(), invariant=(), envelope=(), increases=()):
    return Step(
        duration,
        Point(frozenset(start_reads), frozenset(start_writes)),
        Point(frozenset(), frozenset(end_writes), frozenset(increases)),
        frozenset(invariant),
        frozenset(envelope),
    )


def test_independent_actions_overlap_and_a_consumer_waits_for_its_producer():
    made = fact("made", "a")
    steps = [
        step(4, end_writes=[made], increases=[fact("total-cost")]),
        step(3, end_writes=[fact("other")], increases=[fact("total-cost")]),  # shares only the cost
        step(2, start_reads=[made]),
    ]
    timing = schedule(steps)
    assert timing.starts[:2] == [0.0, 0.0]
    assert timing.starts[2] == pytest.approx(4 + EPSILON)
    assert timing.makespan == pytest.approx(6 + EPSILON)


def test_a_lock_taken_at_start_and_given_back_at_end_serialises_its_users():
    lock = fact("free_arm")
    users = [step(2, start_reads=[lock], start_writes=[lock], end_writes=[lock]) for _ in range(3)]
    assert schedule(users).starts == pytest.approx([0.0, 2 + EPSILON, 4 + 2 * EPSILON])


def test_an_envelope_holds_its_consumer_and_starts_as_late_as_it_can():
    level, holding, there = fact("cup_is_level"), fact("holding", "cup"), fact("robot_at", "office")
    steps = [
        step(2, end_writes=[holding]),  # grasp
        step(16, start_reads=[holding], start_writes=[level], end_writes=[level], envelope=[level]),  # carry
        step(20, end_writes=[there]),  # a long drive, independent of the carry
        step(2, start_reads=[level, there, holding], end_writes=[holding]),  # place, needs the level cup
    ]
    timing = schedule(steps)
    carry, place = timing.starts[1], timing.starts[3]
    assert place == pytest.approx(20 + EPSILON)
    assert carry < place < carry + 16
    assert carry > 2  # not right after the grasp: the window would close before the drive ends


def test_an_envelope_too_short_for_its_consumer_has_no_schedule():
    light = fact("light")
    steps = [
        step(2, start_writes=[light], end_writes=[light], envelope=[light]),
        step(5, invariant=[light]),
    ]
    with pytest.raises(ScheduleError):
        schedule(steps)


def test_a_quantified_write_orders_against_every_grounding_of_its_name():
    steps = [step(1, end_writes=[("dirty", None)]), step(1, start_reads=[fact("dirty", "kitchen")])]
    assert schedule(steps).starts[1] == pytest.approx(1 + EPSILON)
