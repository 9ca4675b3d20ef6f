"""The embedded planner's engines and the order it asks them in, as data.

A problem's class (``classical``, ``numeric``, ``temporal``, ``temporal-numeric``; with a metric
or without) picks one row of ``PORTFOLIO``; the portfolio asks its engines in that order and moves on
when one refuses the problem, crashes, or cannot tell whether a plan exists.  Adding an engine is one
entry in ``ENGINES`` and its name in the rows where it belongs; the code that runs an engine is chosen
by its ``runner``:

- ``fast-downward``: Fast Downward on the PDDL files directly (``fast_downward``);
- ``scheduled``: a temporal problem planned classically by Fast Downward, then scheduled
  (``sequential_form`` + ``schedule``); only where that keeps the problem's meaning;
- ``numeric-scheduled``: the same with numbers kept, planned by enhsp, each duration read in the
  state where its action starts (a recharge lasting as long as the battery is empty);
- ``unified-planning``: a unified-planning engine by its name (tamer, aries, enhsp), with
  quantifiers and conditional effects compiled away when the engine needs it.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Engine:
    name: str  # what ``--engine`` and the log call it
    runner: str  # "fast-downward", "scheduled", "numeric-scheduled" or "unified-planning"
    up_name: str = ""  # the unified-planning engine, for that runner
    package: str = ""  # the PyPI package that brings it
    minimises_costs: bool = False  # searches for cheaper plans where there is a metric
    proves_optimal: bool = False  # its cheapest plan is proven cost-optimal


ENGINES: dict[str, Engine] = {
    engine.name: engine
    for engine in (
        Engine("fast-downward", "fast-downward", package="up-fast-downward", minimises_costs=True),
        Engine("fast-downward-scheduled", "scheduled", package="up-fast-downward", minimises_costs=True),
        Engine("enhsp", "unified-planning", "enhsp", "up-enhsp"),
        Engine("enhsp-scheduled", "numeric-scheduled", "enhsp", "up-enhsp"),
        Engine("tamer", "unified-planning", "tamer", "up-tamer"),
        Engine("aries", "unified-planning", "aries", "up-aries", minimises_costs=True),
    )
}

# (problem class, has a metric) -> engines in the order they are asked.  tamer before aries without
# a metric: it answers "unsolvable" quickly where aries searches until the timeout; aries first with
# one, as it searches for cheaper plans and tamer ignores the metric.
PORTFOLIO: dict[tuple[str, bool], tuple[str, ...]] = {
    ("classical", False): ("fast-downward", "tamer", "aries", "enhsp"),
    ("classical", True): ("fast-downward", "aries", "enhsp", "tamer"),
    ("numeric", False): ("enhsp", "tamer", "aries"),
    ("numeric", True): ("enhsp", "aries", "tamer"),
    ("temporal", False): ("fast-downward-scheduled", "tamer", "aries"),
    ("temporal", True): ("fast-downward-scheduled", "aries", "tamer"),
    ("temporal-numeric", False): ("fast-downward-scheduled", "enhsp-scheduled", "tamer", "aries"),
    ("temporal-numeric", True): ("fast-downward-scheduled", "enhsp-scheduled", "aries", "tamer"),
}


def engine_order(problem_class: str, has_metric: bool) -> tuple[Engine, ...]:
    return tuple(ENGINES[name] for name in PORTFOLIO[(problem_class, has_metric)])


def engine_named(name: str) -> Engine | None:
    return ENGINES.get(name)
