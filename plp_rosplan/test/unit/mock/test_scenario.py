"""The demo's pieces agree: the initial state in plps/problem_goal.pddl is the world sim_world
starts, the PLPs' runtimes cover what the simulated modules take, and the PLP files load."""

import random
import re
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import pytest

from plp_rosplan.mock.arm import Arm
from plp_rosplan.mock.chance import module_random
from plp_rosplan.mock.driving import Outcome, door_pass_run, navigation_run
from plp_rosplan.mock.sensing import Candidate, ObjectDetector
from plp_rosplan.mock.world import World
from plp_rosplan.pddl.reader import read_problem_file
from plp_rosplan.plp.evaluation import constant_number
from plp_rosplan.plp.library_loader import load_library
from plp_rosplan.plp.validate_command import validate_paths

PLPS = Path(__file__).resolve().parents[3] / "plps"

LAUNCH = PLPS.parent / "launch" / "sim_world.launch"


@pytest.fixture(scope="module")
def problem():
    return read_problem_file(str(PLPS / "problem_goal.pddl"))


@pytest.fixture(scope="module")
def library():
    return load_library(PLPS)


def facts(problem, predicate):
    return {tuple(a.name for a in f.atom.args) for f in problem.facts if f.atom.predicate == predicate}


def objects(problem, kind):
    return {o.name for o in problem.objects if o.type == kind}


def success_bounds(library, plp):
    runtime = library.plps[plp].runtime_given_success.unconditional
    return constant_number(runtime.lower_bound), constant_number(runtime.upper_bound)


def test_the_initial_state_is_the_building_sim_world_starts(building, problem):
    assert objects(problem, "room") == set(building.rooms)
    assert objects(problem, "door") == {d.name for d in building.doors()}
    assert objects(problem, "button") == set(building.buttons)
    assert objects(problem, "cup") == set(building.objects)
    assert objects(problem, "surface") == set(building.surfaces)
    passages = [o for o in building.openings.values() if not o.is_door]
    assert facts(problem, "connected") == {p.rooms for p in passages} | {p.rooms[::-1] for p in passages}
    assert facts(problem, "door_between") == {(d.name, *d.rooms) for d in building.doors()} | {
        (d.name, *d.rooms[::-1]) for d in building.doors()
    }
    assert facts(problem, "button_in") == {(b.name, b.room) for b in building.buttons.values()}
    assert facts(problem, "button_of") == {(b.name, b.door) for b in building.buttons.values()}
    assert facts(problem, "surface_in") == {(s.name, s.room) for s in building.surfaces.values()}
    assert facts(problem, "cup_in") == {
        (c.name, building.surfaces[c.surface].room) for c in building.objects.values()
    }
    assert not facts(problem, "door_open") and not any(d.initially_open for d in building.doors())
    default_room = ElementTree.parse(LAUNCH).find("arg[@name='start_room']").get("default")
    assert facts(problem, "robot_at") == {(default_room,)}
    assert facts(problem, "hand_empty") == {()}


def test_the_goal_is_the_cup_on_the_office_desk(problem):
    assert [(a.predicate, tuple(x.name for x in a.args)) for a in problem.goal.operands] == [
        ("cup_on", ("coffee_cup", "office_desk"))
    ]


def test_the_plps_load_with_one_plp_of_each_kind_and_a_repeat_module(library):
    kinds = {plp.kind.value for plp in library.plps.values()}
    assert kinds == {"achieve", "maintain", "observe", "detect"}
    assert [name for name, plp in library.plps.items() if getattr(plp, "repeat", None)] == ["localise"]
    assert set(library.glues) == set(library.plps)


def test_the_only_warnings_are_planning_arguments_the_modules_do_not_take():
    diagnostics = validate_paths([PLPS])
    assert not [d for d in diagnostics if d.is_error]
    unexpected = [str(d) for d in diagnostics if "has no parameter_location" not in d.message]
    assert unexpected == []


def drive_leg(world, run, drive, library, plp):
    assert not isinstance(run, str), run
    step, seconds, _ = drive(world, run)
    assert step.outcome is Outcome.SUCCEEDED, step.reason
    low, high = success_bounds(library, plp)
    assert low <= seconds <= high, f"{plp} took {seconds:.2f} s, its PLP says {low}-{high} s"


def test_the_delivery_through_the_door_fits_the_plps(building, library, drive, arm_hardware):
    world = World(building, start_room="lab")
    rng = random.Random(0)
    for room in ("corridor", "kitchen"):
        drive_leg(
            world,
            navigation_run(building, world.pose, building.rooms[room].waypoint.point, world.limits, rng, 0.0),
            drive,
            library,
            "navigate",
        )
    detector = ObjectDetector(rng, miss_probability=0.0)
    hardware = arm_hardware(world)
    arm = Arm(hardware, rng)
    button = detector.look(
        building, world.pose, [Candidate(b.name, b.position) for b in building.buttons.values()]
    )
    assert arm.press(world.pose, button.position, miss_probability=0.0).success
    while not world.door_is_open("office_door"):
        hardware.wait(0.05)
    low, high = success_bounds(library, "press_button")
    assert low <= hardware.waited <= high
    cup = detector.look(
        building, world.pose, [Candidate(s.name, s.position, s.support) for s in world.object_states()]
    )
    hardware.waited = 0.0
    assert arm.grasp(world.pose, False, cup.position, slip_probability=0.0).success
    low, high = success_bounds(library, "grasp_cup")
    assert low <= hardware.waited <= high
    drive_leg(
        world,
        door_pass_run(building, world.pose, "office_door", True, world.limits, rng, 0.0),
        drive,
        library,
        "pass_door",
    )
    assert world.robot_room == "office"
    hardware.waited = 0.0
    assert arm.place(world.pose, True, building, "office_desk", failure_probability=0.0).success
    low, high = success_bounds(library, "place_cup")
    assert low <= hardware.waited <= high
    assert world.object_states()[0].support == "office_desk"


def test_every_passage_leg_the_planner_may_choose_fits_the_navigate_plp(building, problem, library, drive):
    for origin, destination in sorted(facts(problem, "connected")):
        world = World(building, start_room=origin)
        run = navigation_run(
            building,
            world.pose,
            building.rooms[destination].waypoint.point,
            world.limits,
            random.Random(0),
            0.0,
        )
        drive_leg(world, run, drive, library, "navigate")


def test_a_seed_replays_each_module_and_modules_draw_independently():
    first = [module_random(7, "grasp").random() for _ in range(3)]
    assert first == [module_random(7, "grasp").random() for _ in range(3)]
    assert module_random(7, "grasp").random() != module_random(7, "navigation").random()
    assert module_random(7, "grasp").random() != module_random(8, "grasp").random()


def test_module_defaults_match_the_plp_probabilities(library):
    """The nodes' default chance is what the PLPs promise (read from the node sources)."""
    sources = Path(__file__).resolve().parents[3] / "src" / "plp_rosplan" / "mock"
    defaults = {}
    for source in sources.glob("*_node*.py"):
        for name, value in re.findall(r'params.probability\("(\w+)", ([\d.]+)\)', source.read_text()):
            defaults.setdefault(source.stem, {})[name] = float(value)
    plps = library.plps
    assert defaults["navigation_node"]["block_probability"] == pytest.approx(
        1 - constant_number(plps["navigate"].success_probability.unconditional.value), abs=0.011
    )
    assert defaults["arm_nodes"]["slip_probability"] == constant_number(
        plps["grasp_cup"].failure_modes[0].probability.unconditional.value
    )


@pytest.mark.parametrize("seed, first_grasp_slips", [(0, False), (39, True)])
def test_the_seeds_the_readme_names_replay_the_grasp_it_describes(
    building, arm_hardware, seed, first_grasp_slips
):
    world = World(building, start_room="kitchen")
    arm = Arm(arm_hardware(world), module_random(seed, "grasp"))
    cup = world.object_states()[0].position
    first = arm.grasp(world.pose, False, cup, slip_probability=0.13)
    assert first.success is not first_grasp_slips
    if first_grasp_slips:
        fallen = world.object_states()[0].position
        assert arm.grasp(world.pose, False, fallen, slip_probability=0.13).success
