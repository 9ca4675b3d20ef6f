import pytest
from kb_fixtures import load


@pytest.fixture
def amazon():
    return load("amazon/domain.pddl", "amazon/problem.pddl")


@pytest.fixture
def rich():
    return load("rich/domain.pddl", "rich/problem.pddl")
