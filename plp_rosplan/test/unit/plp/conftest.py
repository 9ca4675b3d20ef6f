"""Paths to the PLP fixtures and the reference examples, and a way to find a defect's line."""

from pathlib import Path

import pytest

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "plp"
# Copies of the original 2017 PLP schemas and examples, so the suite is self-contained.
REFERENCE = Path(__file__).resolve().parents[2] / "fixtures" / "reference"


@pytest.fixture
def fixtures() -> Path:
    return FIXTURES


@pytest.fixture
def reference() -> Path:
    assert REFERENCE.is_dir(), f"reference material missing at {REFERENCE}"
    return REFERENCE


def marker_line(path: Path, marker: str) -> int:
    """The line of ``path`` that holds the comment ``<!-- marker -->``."""
    lines = path.read_text(encoding="utf-8").splitlines()
    found = [n for n, text in enumerate(lines, 1) if f"<!-- {marker} -->" in text]
    assert len(found) == 1, f"{path} must mark exactly one line with {marker}"
    return found[0]


@pytest.fixture
def line_of_marker():
    return marker_line
