"""A sequential plan of durative actions made concurrent: start times that order only what must be.

The classical route plans a temporal domain as if each action were instantaneous, then gives the
actions back their durations here.  Each action has two points, its start and its end, each reading
and writing ground facts (``Point.reads``, ``Point.writes``; a key of ``None`` arguments stands for
every grounding of its name, which is what a quantified condition or effect touches).  Two points of
different actions interfere when one writes what the other reads or writes (two increases of the
same number commute and do not); interfering points keep the order the sequential plan gave them,
``EPSILON`` apart.  So the compiler's lock facts (``free_``/``idle_``: taken at start, given back at
end) order the actions sharing a resource or a module, causal links order a producer before its
consumer, and everything else may overlap.

An *envelope* fact is added by an action at start and deleted by the same action at end (a maintain
module's condition holds only while it runs).  The consumers of such a fact must run inside the
action: its end point is moved after the last consumer it supports, so the constraints keep the
consumers within it; the action then starts as late as its window allows.

The times are the earliest that satisfy every constraint (longest paths with a fixed duration per
action, i.e. a simple temporal network); ``ScheduleError`` says when none exists, for example when
the consumers of an envelope need more time than its duration, and the caller plans temporally.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

EPSILON = 0.01  # separation of ordered points, above the 0.001 resolution of POPF plan lines

FactKey = tuple[str, tuple[str, ...] | None]  # (name, arguments); None arguments: any grounding


class ScheduleError(Exception):
    """The sequential plan has no concurrent schedule that keeps its meaning."""


@dataclass(frozen=True)
class Point:
    reads: frozenset[FactKey] = frozenset()
    writes: frozenset[FactKey] = frozenset()
    increases: frozenset[FactKey] = frozenset()  # increase/decrease effects: commute with each other


@dataclass
class Step:
    """One action of the sequential plan: its duration and what its start and end touch."""

    duration: float
    start: Point
    end: Point
    invariant: frozenset[FactKey] = frozenset()  # read over the whole run
    envelope: frozenset[FactKey] = frozenset()  # added at start, deleted at end


@dataclass
class Schedule:
    starts: list[float] = field(default_factory=list)
    durations: list[float] = field(default_factory=list)

    @property
    def makespan(self) -> float:
        return max((s + d for s, d in zip(self.starts, self.durations)), default=0.0)


def _overlaps(a: frozenset[FactKey], b: frozenset[FactKey]) -> bool:
    if not a or not b:
        return False
    if a & b:
        return True
    names_any_a = {name for name, arguments in a if arguments is None}
    names_any_b = {name for name, arguments in b if arguments is None}
    return any(name in names_any_b for name, _ in a) or any(name in names_any_a for name, _ in b)


def interfere(p: Point, q: Point) -> bool:
    """Whether the order of ``p`` and ``q`` matters."""
    p_writes = p.writes | p.increases
    q_writes = q.writes | q.increases
    return (
        _overlaps(p_writes, q.reads)
        or _overlaps(p.reads, q_writes)
        or _overlaps(p.writes, q_writes)
        or _overlaps(p.increases, q.writes)
    )


def _point_sequence(steps: Sequence[Step]) -> list[tuple[int, bool]]:
    """(step, is_end) in execution order: each end right after its start, except an envelope's end,
    which follows the first later step that reads the envelope (before anything else writes it)."""
    ends_after: dict[int, list[int]] = {}
    for index, step in enumerate(steps):
        ends_after.setdefault(_envelope_end(steps, index) if step.envelope else index, []).append(index)
    order: list[tuple[int, bool]] = []
    for index in range(len(steps)):
        order.append((index, False))
        # the step's own end first: an envelope it reads over all must outlast it
        ended = sorted(ends_after.get(index, ()), key=lambda step: step != index)
        order.extend((step, True) for step in ended)
    return order


def _envelope_end(steps: Sequence[Step], holder: int) -> int:
    envelope = steps[holder].envelope
    for index in range(holder + 1, len(steps)):
        step = steps[index]
        if _overlaps(envelope, step.start.reads | step.end.reads | step.invariant):
            return index
        if _overlaps(envelope, step.start.writes | step.end.writes):
            break
    return holder


def schedule(steps: Sequence[Step]) -> Schedule:
    """The earliest start times keeping every interfering pair in its sequential order."""
    if not steps:
        return Schedule()
    order = _point_sequence(steps)
    node = {key: position for position, key in enumerate(order)}
    _check_invariants(steps, order)
    # forward[b]: (a, w) with a before b in the sequence, time[b] >= time[a] + w
    forward: list[list[tuple[int, float]]] = [[] for _ in order]
    backward: list[tuple[int, int, float]] = []  # (end, start, duration): start >= end - duration
    for index, step in enumerate(steps):
        start, end = node[(index, False)], node[(index, True)]
        forward[end].append((start, step.duration))
        backward.append((end, start, step.duration))
    for later, earlier in _interfering_pairs(steps, order):
        forward[later].append((earlier, EPSILON))
    times = _earliest_times(forward, backward)
    starts = [times[node[(i, False)]] for i in range(len(steps))]
    return Schedule(starts, [step.duration for step in steps])


class _FactHistory:
    """Per fact, the last point that wrote it and the points that read or increased it since."""

    def __init__(self) -> None:
        self.last_writer: dict[FactKey, int] = {}
        self.readers: dict[FactKey, list[int]] = {}
        self.increasers: dict[FactKey, list[int]] = {}
        self.by_name: dict[str, set[FactKey]] = {}

    def related(self, key: FactKey) -> set[FactKey]:
        name, arguments = key
        known = self.by_name.get(name, set())
        if arguments is None:
            return set(known)
        return known & {key, (name, None)}

    def note(self, key: FactKey) -> None:
        self.by_name.setdefault(key[0], set()).add(key)


def _interfering_pairs(steps: Sequence[Step], order: list[tuple[int, bool]]) -> list[tuple[int, int]]:
    """(later, earlier) point pairs that must keep their order; earlier pairs implied by these
    through the sequence are left out."""
    history = _FactHistory()
    pairs: list[tuple[int, int]] = []
    for position, (index, is_end) in enumerate(order):
        step = steps[index]
        base = step.end if is_end else step.start
        reads = base.reads | step.invariant
        before: set[int] = set()
        for key in reads | base.increases:
            for known in history.related(key):
                if known in history.last_writer:
                    before.add(history.last_writer[known])
        for key in base.increases:
            for known in history.related(key):
                before.update(history.readers.get(known, ()))
        for key in base.writes:
            for known in history.related(key):
                if known in history.last_writer:
                    before.add(history.last_writer[known])
                before.update(history.readers.get(known, ()))
                before.update(history.increasers.get(known, ()))
        pairs.extend((position, earlier) for earlier in before if order[earlier][0] != index)
        for key in reads:
            history.note(key)
            history.readers.setdefault(key, []).append(position)
        for key in base.increases:
            history.note(key)
            history.increasers.setdefault(key, []).append(position)
        for key in base.writes:
            history.note(key)
            history.last_writer[key] = position
            history.readers[key] = []
            history.increasers[key] = []
    return pairs


def _earliest_times(
    forward: list[list[tuple[int, float]]], backward: list[tuple[int, int, float]]
) -> list[float]:
    """Earliest times from 0: forward edges in sequence order, then the duration edges back, until
    nothing moves; a duration that keeps pushing its start (a positive cycle) means no schedule."""
    times = [0.0] * len(forward)
    for _ in range(len(forward) + 1):
        for point, incoming in enumerate(forward):
            for earlier, weight in incoming:
                if times[earlier] + weight > times[point]:
                    times[point] = times[earlier] + weight
        changed = False
        for end, start, duration in backward:
            if times[end] - duration > times[start] + 1e-9:
                times[start] = times[end] - duration
                changed = True
        if not changed:
            return times
    raise ScheduleError("the actions that must run inside another take longer than it lasts")


def _check_invariants(steps: Sequence[Step], order: list[tuple[int, bool]]) -> None:
    """Nothing inside a stretched envelope may write what its action holds over all."""
    opened: dict[int, int] = {}
    for position, (index, is_end) in enumerate(order):
        if not is_end:
            opened[index] = position
            continue
        begin = opened.pop(index)
        held = steps[index].invariant | steps[index].envelope
        for other, other_end in order[begin + 1 : position]:
            writer = steps[other].end if other_end else steps[other].start
            if other != index and _overlaps(held, writer.writes):
                raise ScheduleError(f"step {other + 1} changes what step {index + 1} needs while it runs")
