"""A fleet's goals shared among its robots: who is an agent, the assignment, the merge and its check."""

from pathlib import Path

import pytest

from plp_rosplan.compiler.compilation import compile_library, write_outputs
from plp_rosplan.pddl.reader import read_domain, read_domain_file, read_problem, read_problem_file
from plp_rosplan.planner.fast_downward import SearchResult
from plp_rosplan.planner.fleet_assignment import (
    COST_TOLERANCE,
    Estimate,
    FleetSplitUnavailable,
    agent_type,
    assign,
    ground_actions,
)
from plp_rosplan.planner.fleet_split import FLEET_ROUTE, first_broken_step, fleet_plan
from plp_rosplan.planner.portfolio import solve
from plp_rosplan.planner.schedule import EPSILON
from plp_rosplan.planner.sequential_form import sequential_domain
from plp_rosplan.plans.plan_lines import read_plan_lines
from plp_rosplan.plp.library_loader import load_library

FLEET = Path(__file__).resolve().parents[3] / "plps_fleet"
ROOMS = ("lab", "corridor", "kitchen", "office", "hall")
DOORWAYS = (("lab", "corridor"), ("kitchen", "corridor"), ("corridor", "hall"), ("hall", "office"))
SURFACES = {
    "lab": "lab_bench",
    "corridor": "corridor_shelf",
    "kitchen": "kitchen_counter",
    "hall": "hall_table",
}


def problem_text(robots: list[str], state: list[str], cups: list[str], goals: list[tuple[str, str]]) -> str:
    init = [*state, *(f"(connected {a} {b}) (connected {b} {a})" for a, b in DOORWAYS)]
    init += [f"(surface_in {surface} {room})" for room, surface in SURFACES.items()]
    return f"""(define (problem fleet_split)
  (:domain plp_domain)
  (:objects {" ".join(robots)} - robot {" ".join(ROOMS)} - room {" ".join(cups)} - cup
    {" ".join(SURFACES.values())} - surface)
  (:init {" ".join(init)})
  (:goal (and {" ".join(f"(cup_on {cup} {surface})" for cup, surface in goals)})))
"""


@pytest.fixture(scope="module")
def compilation():
    return compile_library(load_library(FLEET))


def compiled(compilation, tmp_path: Path, text: str):
    """The compiled domain and the problem completed by ``plp compile`` (every robot's locks)."""
    write_outputs(compilation, tmp_path, read_problem(text, "fleet_split"))
    domain = read_domain_file(str(tmp_path / "domain.pddl"))
    problem = read_problem_file(str(tmp_path / "problem.pddl"), domain)
    return sequential_domain(domain, problem), problem


def no_search(problem, seconds) -> SearchResult:
    raise AssertionError("every robot has one goal: its own search's plan is used")


def four_robots(compilation, tmp_path):
    robots = ["robot1", "robot2", "robot3", "robot4"]
    starts = {"robot1": "lab", "robot2": "kitchen", "robot3": "hall", "robot4": "corridor"}
    state = [f"(robot_at {r} {room}) (hand_empty {r})" for r, room in starts.items()]
    state += ["(cup_in cup_1 kitchen) (cup_in cup_2 lab) (cup_in cup_3 hall) (cup_in cup_4 corridor)"]
    goals = [("cup_1", "corridor_shelf"), ("cup_2", "hall_table"), ("cup_3", "lab_bench")]
    goals += [("cup_4", "kitchen_counter")]
    return compiled(
        compilation, tmp_path, problem_text(robots, state, ["cup_1", "cup_2", "cup_3", "cup_4"], goals)
    )


def robot_of(sequence, cup: str) -> set[str]:
    return {arguments[0] for name, arguments in sequence if cup in arguments}


def test_the_agent_type_is_the_one_the_per_robot_locks_take():
    drones = read_domain(
        "(define (domain d) (:types drone zone)"
        " (:predicates (idle_fly ?d - drone) (at ?d - drone ?z - zone)))"
    )
    assert agent_type(drones) == "drone"
    named = read_domain("(define (domain d) (:types robot zone) (:predicates (at ?r - robot ?z - zone)))")
    assert agent_type(named) == "robot"
    none = read_domain("(define (domain d) (:types truck) (:predicates (free_road ?t - truck ?u - truck)))")
    assert agent_type(none) is None


def test_equal_work_is_shared_evenly():
    same = Estimate(500.0, 10.0)
    assignment = assign(["robot1", "robot2"], [[same] * 4, [same] * 4])
    assert sorted(len(goals) for goals in assignment.goals_of.values()) == [2, 2]
    assert assignment.makespan == 20.0 and assignment.exact


def test_a_much_less_likely_robot_gets_no_work_even_if_that_is_slower():
    likely, unlikely = Estimate(100.0, 10.0), Estimate(100.0 + COST_TOLERANCE + 1, 10.0)
    assignment = assign(["robot1", "robot2"], [[likely] * 3, [unlikely] * 3])
    assert assignment.goals_of == {"robot1": [0, 1, 2]}
    nearly = Estimate(100.0 + COST_TOLERANCE / 2, 10.0)
    shared = assign(["robot1", "robot2"], [[likely] * 3, [nearly] * 3])
    assert sorted(len(goals) for goals in shared.goals_of.values()) == [1, 2]


def test_a_goal_no_robot_reaches_alone_is_no_split():
    with pytest.raises(FleetSplitUnavailable, match="goal 2"):
        assign(["robot1", "robot2"], [[Estimate(1.0, 1.0), None], [Estimate(1.0, 1.0), None]])


def test_each_of_four_robots_delivers_the_cup_beside_it_at_once(compilation, tmp_path):
    form, problem = four_robots(compilation, tmp_path)
    fleet, why = fleet_plan(form, problem, 30.0, no_search)
    assert fleet is not None, why
    assert [robot_of(fleet.sequence, f"cup_{i}") for i in range(1, 5)] == [
        {"robot2"},
        {"robot1"},
        {"robot3"},
        {"robot4"},
    ]
    assert first_broken_step(ground_actions(form.domain, problem), problem, fleet.sequence) == ""
    # the slowest robot alone: lab -> corridor -> hall with cup_2 after observing and grasping it
    assert fleet.timing.makespan == pytest.approx(1 + 2 + 4 + 4 + 2 + 4 * EPSILON, abs=0.05)


def test_merged_plans_that_contend_for_one_cup_are_refused(compilation, tmp_path):
    form, problem = four_robots(compilation, tmp_path)
    actions = ground_actions(form.domain, problem)
    twice = [
        ("observe_cup", ("robot1", "cup_2", "lab")),
        ("grasp_cup", ("robot1", "cup_2", "lab")),
        ("observe_cup", ("robot4", "cup_4", "corridor")),
        ("navigate", ("robot4", "corridor", "lab")),
        ("grasp_cup", ("robot4", "cup_2", "lab")),
    ]
    assert first_broken_step(actions, problem, twice) == (
        "step 5 (grasp_cup robot4 cup_2 lab) needs (cup_in cup_2 lab)"
    )
    assert "does not hold at the end" in first_broken_step(actions, problem, twice[:2])


def test_after_robot1_s_failed_grasp_robot2_keeps_the_cup_it_holds(compilation, tmp_path):
    """As the KB has it after robot1's grasp of cup_2 failed: robot2 carries cup_1 in the corridor,
    robot1 is still beside cup_2 (its pose to be observed again)."""
    state = ["(robot_at robot1 lab) (hand_empty robot1) (cup_in cup_2 lab)"]
    state += ["(robot_at robot2 corridor) (holding robot2 cup_1)"]
    goals = [("cup_1", "corridor_shelf"), ("cup_2", "hall_table")]
    text = problem_text(["robot1", "robot2"], state, ["cup_1", "cup_2"], goals)
    form, problem = compiled(compilation, tmp_path, text)
    fleet, why = fleet_plan(form, problem, 30.0, no_search)
    assert fleet is not None, why
    assert robot_of(fleet.sequence, "cup_1") == {"robot2"}
    assert robot_of(fleet.sequence, "cup_2") == {"robot1"}


def test_after_robot1_s_failed_grasp_robot2_keeps_its_two_cups(compilation, tmp_path):
    """The embedded planner's replan: robot2 holds cup_1 beside cup_3 in the kitchen, robot1 failed
    its grasp of cup_2 in the lab; robot1 taking cup_3 would make the fleet slower."""
    state = ["(robot_at robot1 lab) (hand_empty robot1) (cup_in cup_2 lab)"]
    state += ["(robot_at robot2 kitchen) (holding robot2 cup_1) (cup_in cup_3 kitchen)"]
    goals = [("cup_1", "corridor_shelf"), ("cup_2", "hall_table"), ("cup_3", "lab_bench")]
    compiled(
        compilation, tmp_path, problem_text(["robot1", "robot2"], state, ["cup_1", "cup_2", "cup_3"], goals)
    )
    result = solve(str(tmp_path / "domain.pddl"), str(tmp_path / "problem.pddl"), 60.0, 0.5)
    assert result.found and result.route == FLEET_ROUTE, result.describe()
    sequence = [(line.name, line.arguments) for line in read_plan_lines(result.plan)]
    assert robot_of(sequence, "cup_1") == robot_of(sequence, "cup_3") == {"robot2"}
    assert robot_of(sequence, "cup_2") == {"robot1"}
    assert "fleet split: goals per robot robot1: 1, robot2: 2" in " ".join(result.notes)


def test_a_robot_with_several_goals_is_planned_by_the_engine(compilation, tmp_path):
    state = ["(robot_at robot1 lab) (hand_empty robot1) (robot_at robot2 kitchen) (hand_empty robot2)"]
    state += ["(cup_in cup_1 kitchen) (cup_in cup_2 lab) (cup_in cup_3 lab)"]
    goals = [("cup_1", "corridor_shelf"), ("cup_2", "hall_table"), ("cup_3", "hall_table")]
    text = problem_text(["robot1", "robot2"], state, ["cup_1", "cup_2", "cup_3"], goals)
    form, problem = compiled(compilation, tmp_path, text)
    asked = []

    def engine(agent_problem, seconds) -> SearchResult:
        asked.append(sorted(o.name for o in agent_problem.objects if o.type == "robot"))
        return SearchResult("unsolvable", message="proved")

    fleet, why = fleet_plan(form, problem, 30.0, engine)
    assert fleet is None and why == "robot1's part: unsolvable proved"
    assert asked == [["robot1"]]


def test_a_cup_no_robot_delivers_alone_is_planned_for_the_whole_fleet(compilation, tmp_path):
    """robot1's observe_cup and robot2's grasp_cup are out of service (their dispatchers took their
    idle facts away): cup_2 needs robot2's camera and robot1's arm; robot2 keeps the cup it holds."""
    state = ["(robot_at robot1 lab) (hand_empty robot1) (cup_in cup_2 lab)"]
    state += ["(robot_at robot2 corridor) (holding robot2 cup_1)"]
    goals = [("cup_1", "corridor_shelf"), ("cup_2", "hall_table")]
    compiled(compilation, tmp_path, problem_text(["robot1", "robot2"], state, ["cup_1", "cup_2"], goals))
    problem_file = tmp_path / "problem.pddl"
    text = problem_file.read_text().replace("(idle_observe_cup robot1)", "")
    problem_file.write_text(text.replace("(idle_grasp_cup robot2)", ""))
    result = solve(str(tmp_path / "domain.pddl"), str(problem_file), 60.0, 0.5)
    assert result.found and result.route == FLEET_ROUTE, result.describe()
    sequence = [(line.name, line.arguments) for line in read_plan_lines(result.plan)]
    assert robot_of(sequence, "cup_1") == {"robot2"}
    assert ("observe_cup", ("robot2", "cup_2", "lab")) in sequence
    assert ("grasp_cup", ("robot1", "cup_2", "lab")) in sequence
    assert "1 goal(s) planned for the whole fleet" in " ".join(result.notes)
