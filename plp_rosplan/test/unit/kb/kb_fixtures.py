"""Shared helpers of the KB unit tests (a unique module name: conftest.py names collide)."""

from pathlib import Path

from plp_rosplan.kb.base import KnowledgeBase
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
