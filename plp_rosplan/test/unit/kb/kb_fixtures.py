"""Shared helpers of the KB unit tests (a unique module name: conftest.py names collide)."""

from pathlib import Path

from plp_rosplan.kb.base import KnowledgeBase
from plp_rosplan.kb.store import item_to_json
from plp_rosplan.pddl.reader import read_domain_file, read_problem_file

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"
NOW = 1_000 * 1_000_000_000  # a fixed "now" in ns


def fixture(name: str) -> str:
    """``rich/...`` is this suite's own fixture; the others are ROSPlan's test PDDL files."""
    return str(FIXTURES / ("kb" if name.startswith("rich/") else "pddl") / name)


def load(domain: str, problem: str | None = None, persist_path: str = "") -> KnowledgeBase:
    dom = read_domain_file(fixture(domain))
    kb = KnowledgeBase(dom, persist_path)
    if not kb.resumed:
        kb.load_problem(read_problem_file(fixture(problem), dom) if problem else None, NOW)
    return kb


def described(items):
    return [i.describe() for i in items]


def service_answers(kb: KnowledgeBase, queries=()) -> dict:
    """What the KB node's state services answer (``state/*``, ``query_state``, ``message_store/*``),
    item by item with the fields a client reads, as JSON-able values."""

    def items(found):
        return [[i.describe(), item_to_json(i)] for i in found]

    state = kb.state
    return {
        "state/propositions": items(state.propositions("")),
        "state/propositions at": items(state.propositions("at")),
        "state/functions": items(state.function_items("")),
        "state/timed_knowledge": items(state.timed_knowledge("")),
        "state/goals": items(state.goal_items()),
        "state/metric": item_to_json(state.metric) if state.metric else None,
        "state/instances": {
            f"{constants} {subtypes}": state.instance_names("", constants, subtypes)
            for constants in (False, True)
            for subtypes in (False, True)
        },
        "query_state": kb.query(list(queries)),
        "message_store/list": [[m.name, m.type, m.md5sum, m.data.hex()] for m in kb.messages.list()],
    }
