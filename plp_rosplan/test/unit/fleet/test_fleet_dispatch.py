"""One dispatcher per robot: which dispatches it takes, its glue, and a timed-out module out of service."""

from pathlib import Path

import pytest

from plp_rosplan.kb.items import REMOVE_KNOWLEDGE
from plp_rosplan.plans.plan_model import CANCEL_ACTION, FAILURE_MODE, FeedbackStatus, PlanAction
from plp_rosplan.plp.library_loader import load_library
from plp_rosplan.plp_dispatcher.configure import ConfigurationError, DispatcherSettings, configure
from plp_rosplan.plp_dispatcher.fleet_dispatch import OutOfServiceOnTimeout, serves

FLEET = Path(__file__).resolve().parents[3] / "plps_fleet"


@pytest.fixture(scope="module")
def library():
    return load_library(FLEET)


def _navigate(robot: str, action_id: int = 3) -> PlanAction:
    return PlanAction(
        action_id, "navigate", (("robot", robot), ("origin", "lab"), ("destination", "corridor")), plan_id=1
    )


def test_a_robot_s_dispatcher_takes_only_its_robot_s_actions(library):
    plp = library.plps["navigate"]
    keys = {"robot": "robot", "origin": "origin", "destination": "destination"}
    assert serves(plp, "navigate", keys, "robot1", _navigate("robot1"))
    assert not serves(plp, "navigate", keys, "robot1", _navigate("robot2"))
    assert serves(plp, "navigate", keys, "", _navigate("robot2"))
    other = PlanAction(4, "grasp_cup", (("robot", "robot2"),), plan_id=1)
    cancel = PlanAction(3, CANCEL_ACTION, (), plan_id=1)
    assert serves(plp, "navigate", keys, "robot1", other) and serves(plp, "navigate", keys, "robot1", cancel)


def test_configure_resolves_the_robot_s_channels(library):
    settings = DispatcherSettings(str(FLEET), "navigate", "navigate", robot="robot2")
    config = configure(settings, library)
    assert config.robot == "robot2"
    assert {t.channel.name for t in config.wiring.triggers} == {"/robot2/move_base"}
    assert {c.name for c in config.wiring.subscriptions} >= {"/robot2/odom"}


def test_configure_without_a_robot_says_how_to_set_it(library):
    with pytest.raises(
        ConfigurationError, match=r"navigate_glue.xml: the channels of navigate are per robot"
    ):
        configure(DispatcherSettings(str(FLEET), "navigate", "navigate"), library)


class _Planner:
    def __init__(self):
        self.sent = []

    def feedback(self, action, status, information):
        self.sent.append((action.action_id, status))

    def request_replan(self, reason):
        return True, reason


class _KB:
    def __init__(self):
        self.updates = []

    def labels(self, predicate):
        return ("robot",) if predicate == "idle_observe_cup" else None

    def update(self, updates):
        self.updates.append(list(updates))
        return ""


def test_a_timeout_takes_the_module_of_that_robot_out_of_service_before_the_failure_is_reported(library):
    planner, kb, warnings = _Planner(), _KB(), []
    port = OutOfServiceOnTimeout(planner, kb, library.plps["observe_cup"], "robot1", warnings.append)
    action = PlanAction(5, "observe_cup", (("robot", "robot1"),), plan_id=1)
    port.feedback(action, FeedbackStatus.FAILED, ((FAILURE_MODE, "timeout"),))
    [[(kind, item)]] = kb.updates
    assert kind == REMOVE_KNOWLEDGE and item.attribute_name == "idle_observe_cup"
    assert list(item.values) == [("robot", "robot1")]
    assert planner.sent == [(5, FeedbackStatus.FAILED)]
    assert "out of service until it answers" in warnings[0]
    port.feedback(action, FeedbackStatus.FAILED, ((FAILURE_MODE, "not_found"),))
    assert len(kb.updates) == 1
