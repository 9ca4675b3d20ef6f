"""Shared fixtures of the planning tests: the ROSPlan PDDL copies in test/fixtures/pddl."""

from pathlib import Path

import pytest

PDDL = Path(__file__).resolve().parents[2] / "fixtures" / "pddl"


@pytest.fixture
def pddl_dir() -> Path:
    return PDDL
