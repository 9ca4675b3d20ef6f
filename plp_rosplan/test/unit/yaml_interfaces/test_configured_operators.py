from pathlib import Path

import pytest
import yaml

from plp_rosplan.kb.kb_services import KnowledgeBaseError
from plp_rosplan.pddl.details import operator_details
from plp_rosplan.pddl.reader import read_domain_file
from plp_rosplan.yaml_interfaces.action_config import ConfigError, read_actions
from plp_rosplan.yaml_interfaces.configured_operators import ConfiguredOperators

ROOT = Path(__file__).resolve().parents[3]
EXAMPLE = ROOT.parent / "rosplan_packages" / "rosplan_action_interface" / "config" / "example_config.yaml"
DOMAIN = ROOT / "test" / "packages" / "compat_user" / "pddl" / "domain.pddl"


def kb_lookup(domain):
    """The KB's domain/operator_details as the client sees it: refused for a name the domain lacks."""

    def lookup(name):
        if name not in {a.name for a in domain.actions}:
            raise KnowledgeBaseError(
                "/rosplan_knowledge_base/domain/operator_details", "no answer", refused=True
            )
        return operator_details(domain, name)

    return lookup


def test_the_shipped_example_runs_on_a_domain_lacking_one_of_its_actions():
    configs = read_actions(yaml.safe_load(EXAMPLE.read_text())["actions"])
    domain = read_domain_file(str(DOMAIN))
    assert "goto_waypoint" in {a.name for a in domain.actions}
    assert "clear_costmap" not in {a.name for a in domain.actions}
    warnings = []
    operators = ConfiguredOperators(configs, kb_lookup(domain), "~actions (/aim/actions)", warnings.append)
    assert sorted(operators.details) == ["goto_waypoint"]
    assert operators.operator("goto_waypoint").formula.name == "goto_waypoint"
    assert len(warnings) == 1
    assert warnings[0].startswith("~actions (/aim/actions)[1] (clear_costmap): the domain has no operator")
    with pytest.raises(
        ConfigError, match=r"the domain has no operator 'clear_costmap', configured by ~actions"
    ):
        operators.operator("clear_costmap")


def test_a_knowledge_base_that_does_not_answer_still_stops_the_start():
    configs = read_actions(yaml.safe_load(EXAMPLE.read_text())["actions"])

    def unreachable(name):
        raise KnowledgeBaseError("/rosplan_knowledge_base/domain/operator_details", "not up", refused=False)

    with pytest.raises(KnowledgeBaseError, match="not up"):
        ConfiguredOperators(configs, unreachable, "~actions", lambda text: None)
