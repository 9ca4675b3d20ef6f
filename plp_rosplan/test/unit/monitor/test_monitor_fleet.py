"""Per-robot modules followed apart: two robots' grasps run at once, each counted and logged as its own."""

from pathlib import Path

import pytest

from plp_rosplan.monitor.execution_report import ReportEvent
from plp_rosplan.monitor.monitor import Monitor
from plp_rosplan.monitor.tracker import Outcome
from plp_rosplan.monitor.watch import robot_watches
from plp_rosplan.plp.library_loader import load_library
from plp_rosplan.runs.truth import NoFacts

FLEET = Path(__file__).resolve().parents[3] / "plps_fleet"


@pytest.fixture(scope="module")
def fleet_library():
    return load_library(FLEET)


def grasp(monitor, key, robot, cup, now):
    plp = monitor.plp(key)
    values = {plp.parameter("robot"): robot, plp.parameter("cup"): cup, plp.parameter("room"): "lab"}
    return monitor.trigger(key, values, now, "test")


def test_two_robots_grasp_at_once_without_preempting_or_warning(fleet_library):
    logged = []
    monitor = Monitor(fleet_library, NoFacts(), logged.append)
    first, second = monitor.follow_robot("grasp_cup", "robot1"), monitor.follow_robot("grasp_cup", "robot2")
    assert (first, second) == ("grasp_cup@robot1", "grasp_cup@robot2")
    assert monitor.follow_robot("grasp_cup", "robot1") == first
    grasp(monitor, first, "robot1", "cup_2", 1.0)
    reports = grasp(monitor, second, "robot2", "cup_1", 1.5)
    assert [r.event for r in reports] == [ReportEvent.TRIGGERED]
    assert set(monitor.running) == {first, second}
    monitor.end(second, Outcome.SUCCESS, 3.0, "placed")
    monitor.end(first, Outcome.FAILURE, 4.0, "dropped")
    assert [(r.plp, r.execution, r.outcome) for r in logged] == [
        ("grasp_cup", "grasp_cup@robot2#1", Outcome.SUCCESS),
        ("grasp_cup", "grasp_cup@robot1#1", Outcome.FAILURE),
    ]


def test_one_robot_s_second_grasp_still_preempts_its_first(fleet_library):
    logged = []
    monitor = Monitor(fleet_library, NoFacts(), logged.append)
    key = monitor.follow_robot("grasp_cup", "robot1")
    grasp(monitor, key, "robot1", "cup_2", 1.0)
    grasp(monitor, key, "robot1", "cup_1", 2.0)
    assert [(r.execution, r.outcome) for r in logged] == [("grasp_cup@robot1#1", Outcome.PREEMPTED)]


def test_a_robot_s_module_is_watched_on_its_own_channels(fleet_library):
    watched = {(name, robot): w for name, robot, w in robot_watches(fleet_library, ["robot1", "robot2"])}
    assert {robot for name, robot in watched if name == "grasp_cup"} == {"robot1", "robot2"}
    channels = {
        robot: {t.channel.name for t in w.wiring.triggers}
        for (name, robot), w in watched.items()
        if name == "grasp_cup"
    }
    assert channels["robot1"] and all(c.startswith("/robot1/") for c in channels["robot1"])
    assert all(c.startswith("/robot2/") for c in channels["robot2"])
    alone = {(name, robot) for name, robot, _ in robot_watches(fleet_library, [])}
    assert ("grasp_cup", None) in alone and len(alone) == len(fleet_library.plps)


def test_a_respawned_monitor_numbers_each_robot_s_module_after_its_own_last(fleet_library, tmp_path):
    from plp_rosplan.monitor.log import ExecutionLog

    log = ExecutionLog(tmp_path / "runs.jsonl")
    first = Monitor(fleet_library, NoFacts(), log.append)
    one, two = first.follow_robot("grasp_cup", "robot1"), first.follow_robot("grasp_cup", "robot2")
    for now in (1.0, 3.0):
        grasp(first, one, "robot1", "cup_2", now)
        first.end(one, Outcome.FAILURE, now + 1.0, "dropped")
    grasp(first, two, "robot2", "cup_1", 5.0)
    first.end(two, Outcome.SUCCESS, 6.0, "placed")
    respawned = Monitor(fleet_library, NoFacts(), log.append)
    one, two = respawned.follow_robot("grasp_cup", "robot1"), respawned.follow_robot("grasp_cup", "robot2")
    respawned.resume(ExecutionLog(log.path).resume())
    assert grasp(respawned, one, "robot1", "cup_2", 10.0)[0].execution == "grasp_cup@robot1#3"
    assert grasp(respawned, two, "robot2", "cup_1", 10.0)[0].execution == "grasp_cup@robot2#2"
