"""Unit tests run without a ROS master. With `source env.sh` the package comes from the catkin devel
space (which also holds its generated messages); without it, straight from src/."""

import importlib.util
import os
import sys
from pathlib import Path

import pytest

if importlib.util.find_spec("plp_rosplan") is None:
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "src"))

PDDL = Path(__file__).resolve().parents[1] / "fixtures" / "pddl"


@pytest.fixture
def pddl_dir() -> Path:
    """ROSPlan's test domains and problems, and the dialect fixtures (test/fixtures/pddl)."""
    return PDDL
