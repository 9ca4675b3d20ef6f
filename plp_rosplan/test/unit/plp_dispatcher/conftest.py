"""Fake ports for the dispatcher runtime: a KB over a PDDL domain, a dict message store, a module
that records what it is sent, a planner that records feedback, a clock the test moves."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

import pytest

from plp_rosplan.compiler.compilation import compile_library
from plp_rosplan.compiler.options import CompileOptions, Mode
from plp_rosplan.kb.items import ADD_KNOWLEDGE, REMOVE_KNOWLEDGE
from plp_rosplan.pddl.details import operator_details
from plp_rosplan.plans.plan_model import PlanAction
from plp_rosplan.plp.glue import ChannelKind
from plp_rosplan.plp.library_loader import load_library
from plp_rosplan.plp_dispatcher.configure import DispatcherSettings, configure
from plp_rosplan.plp_dispatcher.kb_facts import KnowledgeBaseError
from plp_rosplan.plp_dispatcher.runtime import DispatcherRuntime
from plp_rosplan.runs.termination import TimeoutPolicy

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "dispatch"
REFERENCE = FIXTURES.parent / "reference" / "plp-examples"  # the rigs' folder "reference"
FETCH = ("locate_cup", "goto_cup", "grasp_cup")


def fixture_folder(folder: str) -> Path:
    return REFERENCE if folder == "reference" else FIXTURES / folder


@cache
def compiled(folder: str, mode: Mode):
    """The library in ``folder`` and the domain ``plp compile`` makes of it."""
    library = load_library(fixture_folder(folder))
    return library, compile_library(library, CompileOptions(mode)).domain


class FakeKB:
    """The KB's answers from the compiled domain, and a set of facts for its state."""

    def __init__(self, domain, facts=()):
        self.domain = domain
        self.facts: set[tuple[str, tuple[str, ...]]] = set(facts)
        self.updates: list[tuple[int, str, tuple[tuple[str, str], ...]]] = []
        self.instances_by_type: dict[str, list[str]] = {}
        self.down = False

    def operator(self, name):
        return operator_details(self.domain, name)

    def labels(self, predicate):
        signature = self.domain.predicate(predicate)
        return None if signature is None else tuple(p.name.lstrip("?") for p in signature.params)

    def update(self, updates):
        for kind, item in updates:
            key = (item.attribute_name, tuple(v for _, v in item.values))
            self.updates.append((kind, item.attribute_name, item.values))
            if kind == ADD_KNOWLEDGE:
                self.facts.add(key)
            elif kind == REMOVE_KNOWLEDGE:
                self.facts.discard(key)
        return ""

    def holds(self, predicate, args):
        if self.down:
            raise KnowledgeBaseError("/rosplan_knowledge_base/query_state", "not up", refused=False)
        return (predicate, tuple(args)) in self.facts

    def instances(self, type_name):
        return self.instances_by_type.get(type_name, [])


class FakeStore:
    def __init__(self):
        self.items: dict[str, Any] = {}

    def get(self, name, ros_type):
        value = self.items.get(name)
        if value is None:
            return None
        if ros_type is not None and getattr(value, "_type", None) not in (None, ros_type):
            return None
        return value

    def put(self, name, value):
        self.items[name] = value


@dataclass
class FakeModule:
    published: list = field(default_factory=list)
    calls: list = field(default_factory=list)
    goals: list = field(default_factory=list)
    cancelled: list = field(default_factory=list)
    tickets: list = field(default_factory=list)
    listeners: dict = field(default_factory=dict)  # subscribers per topic name; one if not given

    def publish(self, channel, message):
        self.published.append((channel.name, message))

    def call(self, channel, request, ticket):
        self.calls.append((channel.name, request))
        self.tickets.append(ticket)

    def send_goal(self, channel, goal, ticket):
        self.goals.append((channel.name, goal))
        self.tickets.append(ticket)

    def cancel_goal(self, channel):
        self.cancelled.append(channel.name)

    def subscribers(self, channel):
        return self.listeners.get(channel.name, 1)


@dataclass
class FakePlanner:
    feedback_sent: list = field(default_factory=list)
    replans: list = field(default_factory=list)

    def feedback(self, action, status, information):
        self.feedback_sent.append((action.action_id, status, dict(information)))

    def request_replan(self, reason):
        self.replans.append(reason)
        return True, "replanning"

    @property
    def statuses(self):
        return [(action_id, status) for action_id, status, _ in self.feedback_sent]

    def last_information(self):
        return self.feedback_sent[-1][2]


class Clock:
    def __init__(self):
        self.t = 100.0

    def now(self):
        return self.t


class Log:
    def __init__(self):
        self.lines: list[str] = []

    def info(self, text):
        self.lines.append("info: " + text)

    def warn(self, text):
        self.lines.append("warn: " + text)

    def error(self, text):
        self.lines.append("error: " + text)


@dataclass
class Rig:
    runtime: DispatcherRuntime
    kb: FakeKB
    store: FakeStore
    module: FakeModule
    planner: FakePlanner
    clock: Clock
    log: Log

    def channel(self, name: str, kind: ChannelKind | None = None):
        config_channels = self.runtime.glue.channels()
        return next(c for c in config_channels if c.name == name and (kind is None or c.kind is kind))

    def dispatch(self, action_id: int, name: str, **parameters: str) -> PlanAction:
        action = PlanAction(action_id, name, tuple(parameters.items()))
        self.runtime.on_dispatch(action)
        return action

    def advance(self, seconds: float, ticks: int = 1) -> None:
        for _ in range(ticks):
            self.clock.t += seconds / ticks
            self.runtime.tick()


def make_rig(
    plp_name: str,
    *,
    facts=(),
    po: bool = False,
    timeouts: TimeoutPolicy = TimeoutPolicy(),
    assumptions=None,
    store: FakeStore | None = None,
    kb: FakeKB | None = None,
    folder: str = "",
) -> Rig:
    folder = folder or ("fetch" if plp_name in FETCH else "kinds")
    mode = Mode.PO if po else Mode.NFO
    library, domain = compiled(folder, mode)
    config = configure(
        DispatcherSettings(
            str(fixture_folder(folder)), plp_name, plp_name, CompileOptions(mode), timeouts=timeouts
        ),
        library,
    )
    kb = kb or FakeKB(domain, facts)
    store = store if store is not None else FakeStore()
    module, planner, clock, log = FakeModule(), FakePlanner(), Clock(), Log()
    runtime = DispatcherRuntime(
        config.plp,
        config.glue,
        config.wiring,
        config.binding,
        config.types,
        config.unavailable,
        module,
        planner,
        kb,
        store,
        clock,
        log,
        config.options,
        assumptions,
    )
    return Rig(runtime, kb, store, module, planner, clock, log)


@pytest.fixture
def rig_factory():
    return make_rig
