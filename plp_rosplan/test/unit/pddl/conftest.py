from pathlib import Path

import pytest

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"


@pytest.fixture
def fixture_path():
    """``rich/...`` is this suite's own fixture; the others are ROSPlan's test PDDL files."""
    return lambda name: str(FIXTURES / ("kb" if name.startswith("rich/") else "pddl") / name)
