"""``plp_demo``: runs the coffee delivery from PLP files to a delivered cup and tells the story.

It compiles the PLPs and generates their dispatchers (demo/steps.py), starts the simulated robot
(``sim_world.launch``: the world and the robot's modules, up before its planning system as on a
robot), then the system (``demo_system.launch``: durable knowledge base, planning system with the
plan supervisor, generated dispatchers, monitor; the fleet's robots too), asks the supervisor to
reach the goals, prints one line per finished action, and at the end a summary table and where its
files are: the execution log (JSON lines), the timeline picture and the monitor's execution log.
"""

from __future__ import annotations

import json
import signal
import subprocess
import time
from pathlib import Path

import rospy
from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback
from rosplan_dispatch_msgs.srv import DispatchService
from rosplan_knowledge_msgs.msg import StatusUpdate
from std_msgs.msg import String

from plp_rosplan.demo.fleet_demo import fleet_arguments, fleet_robots, missing_dispatchers
from plp_rosplan.demo.steps import DemoFiles, StepError, dispatcher_nodes, prepare
from plp_rosplan.kb.kb_services import KNOWLEDGE_BASE_NODE, kb_path
from plp_rosplan.report.journal import Journal
from plp_rosplan.report.timeline import draw_timeline
from plp_rosplan.ros_node_support import (
    ACTION_DISPATCH_TOPIC,
    ACTION_FEEDBACK_TOPIC,
    PLAN_SUPERVISOR,
    PLANNER_INTERFACE,
    param,
    required_param,
    wait_for_services,
)


class Recorder:
    """Turns the plan's ROS traffic into journal events and prints each finished action."""

    def __init__(self, journal: Journal, started: float) -> None:
        self.journal = journal
        self.started = started
        self.result: dict | None = None
        self._subscribers = [
            rospy.Subscriber(ACTION_DISPATCH_TOPIC, ActionDispatch, self._on_dispatch, queue_size=100),
            rospy.Subscriber(ACTION_FEEDBACK_TOPIC, ActionFeedback, self._on_feedback, queue_size=100),
            rospy.Subscriber(
                kb_path(KNOWLEDGE_BASE_NODE, "status/update"),
                StatusUpdate,
                self._on_kb_change,
                queue_size=100,
            ),
            rospy.Subscriber(PLAN_SUPERVISOR + "/attempts", String, self._on_attempt, queue_size=10),
            rospy.Subscriber(
                PLANNER_INTERFACE + "/planning_outcome", String, self._on_planning, queue_size=10
            ),
            rospy.Subscriber(PLAN_SUPERVISOR + "/result", String, self._on_result, queue_size=1),
        ]

    def now(self) -> float:
        return time.monotonic() - self.started

    def _on_dispatch(self, msg: ActionDispatch) -> None:
        self.journal.record(
            self.now(),
            "dispatch",
            plan_id=msg.plan_id,
            action_id=msg.action_id,
            name=msg.name,
            arguments=[kv.value for kv in msg.parameters],
            duration=round(msg.duration, 3),
        )

    def _on_feedback(self, msg: ActionFeedback) -> None:
        reason = "; ".join(f"{kv.key}: {kv.value}" for kv in msg.information)
        run = self.journal.record(
            self.now(),
            "feedback",
            plan_id=msg.plan_id,
            action_id=msg.action_id,
            status=msg.status,
            reason=reason,
        )
        if run is not None:
            print(Journal.progress_line(run), flush=True)

    def _on_kb_change(self, msg: StatusUpdate) -> None:
        self.journal.record(self.now(), "kb_change", client=msg.last_update_client)

    def _on_attempt(self, msg: String) -> None:
        text = msg.data
        number = int(text.split()[1].split("/")[0]) if text.startswith("attempt ") else 0
        self.journal.record(self.now(), "attempt", attempt=number, reason=text)
        print(f"[{self.now():7.2f} s] {text}", flush=True)

    def _on_planning(self, msg: String) -> None:
        """The planner's line for each attempt: which engine answered, and in how long."""
        self.journal.record(self.now(), "planning", outcome=msg.data)
        print(f"[{self.now():7.2f} s]   planner: {msg.data}", flush=True)

    def _on_result(self, msg: String) -> None:
        self.result = json.loads(msg.data)
        self.journal.record(self.now(), "goal", **self.result)


# What the one-robot demo's simulated modules set once every one serves (sim_modules_node).
SIMULATED_MODULES_RUNNING = "/sim_modules/running"


def start_robot(files: DemoFiles, seed: int) -> subprocess.Popen | None:
    """The one-robot demo's simulated robot (sim_world.launch), started before the planning system,
    as a robot's drivers and modules are up before its planning system starts; None for the fleet
    demo, whose robots' modules start with their dispatchers (fleet_world.launch)."""
    if fleet_robots():
        return None
    # The launched world writes this file for as long as it runs, past this function.
    log = open(files.out_dir / "robot.log", "w")  # noqa: SIM115
    return subprocess.Popen(
        ["roslaunch", "--skip-log-check", "plp_rosplan", "sim_world.launch", f"seed:={seed}"],
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )


def wait_for_robot(timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while not rospy.has_param(SIMULATED_MODULES_RUNNING):
        if time.monotonic() > deadline or rospy.is_shutdown():
            return False
        rospy.sleep(0.1)
    return True


def start_system(files: DemoFiles, seed: int, world: bool) -> subprocess.Popen:
    arguments = [
        f"domain_path:={files.domain}",
        f"problem_path:={files.initial_problem}",
        f"persist_path:={files.knowledge}",
        f"dispatchers_launch:={files.dispatchers_launch}",
        f"generated_problem_path:={files.generated_problem}",
        f"data_path:={files.domain.parent}/",
        f"monitor_log:={files.monitor_log}",
        f"seed:={seed}",
        f"world:={str(world).lower()}",
        *fleet_arguments(),
    ]
    # The launched system writes this file for as long as it runs, past this function.
    log = open(files.out_dir / "system.log", "w")  # noqa: SIM115
    return subprocess.Popen(
        ["roslaunch", "--skip-log-check", "plp_rosplan", "demo_system.launch", *arguments],
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )


def stop_system(process: subprocess.Popen | None) -> None:
    if process is not None and process.poll() is None:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            process.kill()


def main() -> None:
    rospy.init_node("plp_demo", disable_signals=False)
    plp_dir = Path(required_param("plp_dir", "the folder of the PLPs and glue files"))
    problem_path = Path(required_param("problem_path", "the PDDL problem with the goal"))
    files = DemoFiles(Path(required_param("out_dir", "where the demo writes its files")))
    seed = int(param("seed", 1))
    timeout = float(param("timeout", 150.0))
    result_publisher = rospy.Publisher("~result", String, queue_size=1, latch=True)

    try:
        for report in prepare(plp_dir, problem_path, files):
            print(report, flush=True)
    except StepError as error:
        rospy.logfatal(str(error))
        result_publisher.publish(json.dumps({"delivered": False, "description": str(error)}))
        raise SystemExit(1) from error

    robot_starting = time.monotonic()
    robot = start_robot(files, seed)
    rospy.on_shutdown(lambda: stop_system(robot))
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
    # Closed by the shutdown hook: the journal is written until the node stops.
    journal_file = open(files.journal, "w", encoding="utf-8")  # noqa: SIM115
    journal = Journal(journal_file)
    recorder = Recorder(journal, started)
    system = start_system(files, seed, world=robot is None)
    rospy.on_shutdown(lambda: stop_system(system))
    print(f"coffee delivery, seed {seed}: system starting (log {files.out_dir / 'system.log'})", flush=True)
    try:
        wait_for_services([PLAN_SUPERVISOR + "/supervise"], 60.0)
        dispatchers = dispatcher_nodes(plp_dir, files.dispatchers, fleet_robots())
        missing = missing_dispatchers(dispatchers, float(param("dispatcher_wait", 60.0)))
        if missing:
            raise rospy.ROSException(f"these dispatchers do not listen for actions: {', '.join(missing)}")
        rospy.ServiceProxy(PLAN_SUPERVISOR + "/supervise", DispatchService)()
        deadline = time.monotonic() + timeout
        while recorder.result is None and time.monotonic() < deadline and not rospy.is_shutdown():
            rospy.sleep(0.1)
        outcome = recorder.result or {
            "goal_achieved": False,
            "description": "the supervisor published no result in time",
        }
    except (rospy.ROSException, rospy.ServiceException) as error:
        outcome = {"goal_achieved": False, "description": f"the system did not come up: {error}"}
    total = time.monotonic() - started
    stop_system(system)
    stop_system(robot)
    journal_file.close()

    delivered = bool(outcome.get("goal_achieved"))
    summary = journal.summary(goal_achieved=delivered, total_time=total)
    summary += "\n" + (
        "coffee delivered"
        if delivered
        else f"coffee NOT delivered: {outcome.get('description', 'unknown reason')}"
    )
    files.summary.write_text(summary + "\n")
    draw_timeline(journal, files.timeline, title=f"Coffee delivery (seed {seed})")
    print("\n" + summary, flush=True)
    print(
        f"\nexecution log: {files.journal}\ntimeline:      {files.timeline}\n"
        f"monitor log:   {files.monitor_log}\nsummary:       {files.summary}",
        flush=True,
    )
    result_publisher.publish(json.dumps({"delivered": delivered, **outcome}))
    if param("stay_up", False):
        rospy.spin()
    raise SystemExit(0 if delivered else 1)
