"""The demo's PLPs choose its route: compiled as `plp compile plps --problem plps/problem_goal.pddl`
(what the demo runs) and planned by the embedded planner, the robot goes through the office door;
with a press_button that succeeds less often, round by the corridor and the hall instead."""

import re
import shutil
from pathlib import Path

import pytest

from plp_rosplan.cli import run as plp
from plp_rosplan.planner.backends import EmbeddedPlanner, Outcome, PlanningRequest

PLPS = Path(__file__).resolve().parents[3] / "plps"
DOOR_ROUTE = {
    "(press_button office_door_button office_door kitchen)",
    "(pass_door office_door kitchen office)",
}
CORRIDOR_ROUTE = {"(navigate kitchen corridor)", "(navigate corridor hall)", "(navigate hall office)"}


@pytest.fixture(scope="module")
def planner():
    embedded = EmbeddedPlanner()
    embedded.start()
    yield embedded
    embedded.close()


def plan_actions(planner, plp_dir: Path, out: Path) -> set[str]:
    """The actions of the plan for plp_dir's PLPs and the demo's problem (without durations)."""
    assert (
        plp(["compile", str(plp_dir), "-o", str(out), "--problem", str(plp_dir / "problem_goal.pddl")]) == 0
    )
    # The corridor route is found at a deeper search depth than the door route: the quiet window
    # leaves a loaded machine the time to get there.
    result = planner.plan(
        PlanningRequest(
            str(out / "domain.pddl"), str(out / "problem.pddl"), str(out), timeout=60.0, quiet_window=5.0
        )
    )
    assert result.outcome is Outcome.PLAN_FOUND, result.describe()
    return {re.search(r"\(.*\)", line).group(0) for line in result.plan.splitlines()}


def with_press_button_success(tmp_path: Path, probability: str) -> Path:
    copy = tmp_path / "plps"
    shutil.copytree(PLPS, copy)
    press = copy / "press_button.xml"
    text, replaced = re.subn(
        r'(<success_probability>\s*<probability value=")[^"]*"', rf'\g<1>{probability}"', press.read_text()
    )
    assert replaced == 1
    press.write_text(text)
    return copy


def test_the_plps_send_the_robot_through_the_office_door(planner, tmp_path):
    actions = plan_actions(planner, PLPS, tmp_path / "pddl")
    assert actions >= DOOR_ROUTE
    assert not CORRIDOR_ROUTE & actions
    assert {
        "(localise)",
        "(grasp_cup coffee_cup kitchen)",
        "(place_cup coffee_cup office_desk office)",
    } <= actions


def test_a_less_reliable_button_press_sends_it_round_by_the_corridor(planner, tmp_path, capsys):
    actions = plan_actions(planner, with_press_button_success(tmp_path, "0.7"), tmp_path / "pddl")
    assert "press_button (achieve): 2 s, p = 0.7, cost 357" in capsys.readouterr().out
    assert actions >= CORRIDOR_ROUTE
    assert not DOOR_ROUTE & actions
    assert "(place_cup coffee_cup office_desk office)" in actions
