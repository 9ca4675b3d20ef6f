"""The monitor's toy PLPs (test/fixtures/monitor/plps), which the run estimates are tested on."""

from pathlib import Path

import pytest

from plp_rosplan.plp.library_loader import Library, load_library

PLP_DIR = Path(__file__).resolve().parents[2] / "fixtures" / "monitor" / "plps"


@pytest.fixture
def library() -> Library:
    return load_library(PLP_DIR)
