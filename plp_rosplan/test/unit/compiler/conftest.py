"""Fixtures of the compiler tests (helpers are in compiler_support.py)."""

from pathlib import Path

import pytest
from compiler_support import COFFEE, REFERENCE


@pytest.fixture
def coffee() -> Path:
    return COFFEE


@pytest.fixture
def reference() -> Path:
    assert REFERENCE.is_dir(), f"the reference examples are missing at {REFERENCE}"
    return REFERENCE
