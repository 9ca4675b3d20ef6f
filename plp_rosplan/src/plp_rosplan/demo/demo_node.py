"""``plp_demo``: runs the coffee delivery from PLP files to a delivered cup and tells the story.

It compiles the PLPs and generates their dispatchers (:mod:`plp_rosplan.session.preparation`),
starts the simulated robot (``sim_world.launch``: the world and the robot's modules, up before its
planning system as on a robot), then the system (``demo_system.launch``: durable knowledge base,
planning system with the plan supervisor, generated dispatchers, monitor; the fleet's robots too),
asks the supervisor to
reach the goals, prints one line per finished action, and at the end a summary table and where its
files are: the execution log (JSON lines), the timeline picture and the monitor's execution log.
"""

from __future__ import annotations

import json
import subprocess
import time
from pathlib import Path

import rospy
from std_msgs.msg import String

from plp_rosplan.demo.fleet_demo import fleet_arguments, fleet_robots
from plp_rosplan.kb.store import remove_database
from plp_rosplan.report.journal import Journal
from plp_rosplan.ros_node_support import PLAN_SUPERVISOR, param, required_param, wait_for_services
from plp_rosplan.session.preparation import RunFiles, StepError, dispatcher_nodes, prepare, system_arguments
from plp_rosplan.session.ros_session import (
    GoalRequest,
    Recorder,
    missing_dispatchers,
    start_launch,
    stop_launch,
    write_report,
)

# What the one-robot demo's simulated modules set once every one serves (sim_modules_node).
SIMULATED_MODULES_RUNNING = "/sim_modules/running"


def start_robot(files: RunFiles, seed: int) -> subprocess.Popen | None:
    """The one-robot demo's simulated robot (sim_world.launch), started before the planning system,
    as a robot's drivers and modules are up before its planning system starts; None for the fleet
    demo, whose robots' modules start with their dispatchers (fleet_world.launch)."""
    if fleet_robots():
        return None
    return start_launch(
        "sim_world.launch", [f"seed:={seed}", f"state_file:={files.world_state}"], files.out_dir / "robot.log"
    )


def wait_for_robot(timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while not rospy.has_param(SIMULATED_MODULES_RUNNING):
        if time.monotonic() > deadline or rospy.is_shutdown():
            return False
        rospy.sleep(0.1)
    return True


def start_system(files: RunFiles, seed: int, world: bool) -> subprocess.Popen:
    arguments = [
        *system_arguments(files),
        f"seed:={seed}",
        f"world:={str(world).lower()}",
        f"world_state:={files.world_state}",
        *fleet_arguments(),
    ]
    return start_launch("demo_system.launch", arguments, files.system_log)


def main() -> None:
    rospy.init_node("plp_demo", disable_signals=False)
    plp_dir = Path(required_param("plp_dir", "the folder of the PLPs and glue files"))
    problem_path = Path(required_param("problem_path", "the PDDL problem with the goal"))
    files = RunFiles(Path(required_param("out_dir", "where the demo writes its files")))
    seed = int(param("seed", 1))
    timeout = float(param("timeout", 150.0))
    result_publisher = rospy.Publisher("~result", String, queue_size=1, latch=True)

    try:
        # Every demo run starts from the building's problem, not from the last run's state.
        files.clear()
        remove_database(str(files.knowledge))
        for report in prepare(plp_dir, problem_path, files):
            print(report, flush=True)
    except StepError as error:
        rospy.logfatal(str(error))
        result_publisher.publish(json.dumps({"delivered": False, "description": str(error)}))
        raise SystemExit(1) from error

    robot_starting = time.monotonic()
    robot = start_robot(files, seed)
    rospy.on_shutdown(lambda: stop_launch(robot))
    if robot is not None:
        if not wait_for_robot(float(param("robot_wait", 60.0))):
            message = f"the simulated robot did not come up (log {files.out_dir / 'robot.log'})"
            rospy.logfatal(message)
            result_publisher.publish(json.dumps({"delivered": False, "description": message}))
            raise SystemExit(1)
        print(
            f"coffee delivery, seed {seed}: simulated robot up after "
            f"{time.monotonic() - robot_starting:.2f} s (log {files.out_dir / 'robot.log'})",
            flush=True,
        )
    started = time.monotonic()
    # Closed below: the journal is written until the system stops.
    journal_file = open(files.journal, "w", encoding="utf-8")  # noqa: SIM115
    journal = Journal(journal_file)
    recorder = Recorder(journal, started)
    system = start_system(files, seed, world=robot is None)
    rospy.on_shutdown(lambda: stop_launch(system))
    print(f"coffee delivery, seed {seed}: system starting (log {files.system_log})", flush=True)
    try:
        wait_for_services([PLAN_SUPERVISOR + "/supervise"], 60.0)
        dispatchers = dispatcher_nodes(plp_dir, files.dispatchers, fleet_robots())
        missing = missing_dispatchers(dispatchers, float(param("dispatcher_wait", 60.0)))
        if missing:
            raise rospy.ROSException(f"these dispatchers do not listen for actions: {', '.join(missing)}")
        outcome = GoalRequest(recorder).wait(timeout) or {
            "goal_achieved": False,
            "description": "the supervisor published no result in time",
        }
    except rospy.ROSException as error:
        outcome = {"goal_achieved": False, "description": f"the system did not come up: {error}"}
    total = time.monotonic() - started
    stop_launch(system)
    stop_launch(robot)
    recorder.stop()
    journal_file.close()

    delivered = bool(outcome.get("goal_achieved"))
    verdict = (
        "coffee delivered"
        if delivered
        else f"coffee NOT delivered: {outcome.get('description', 'unknown reason')}"
    )
    print(
        write_report(journal, files, delivered, verdict, total, f"Coffee delivery (seed {seed})"), flush=True
    )
    result_publisher.publish(json.dumps({"delivered": delivered, **outcome}))
    if param("stay_up", False):
        rospy.spin()
    raise SystemExit(0 if delivered else 1)
