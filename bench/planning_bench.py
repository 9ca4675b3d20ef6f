#!/usr/bin/env python3
"""Planning-system benchmark: dispatch overhead per action, and the embedded planner's time.

Dispatch: a plan of 50 zero-duration actions, each dispatched by the real dispatcher node over the
real topics to a simulated action node, which applies its effects in the real KB.  For every action,
the overhead is the time from its "succeeded" feedback to the next action's dispatch, both seen by
this process; it is printed as a ratio to one bare rospy publish/subscribe round trip (this process
→ an echo process → back) measured in the same run.  Target: median under 5x (ROSPlan's 10 Hz
dispatch loop costs about 100-200 ms per action).

Planner: the embedded planner (unified-planning worker process) on ROSPlan's turtlebot problem:
worker start-up once, then the time per request.  Prints numbers only; it never passes or fails.
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

from processes import Processes

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "test" / "fixtures" / "pddl"
ACTIONS = 50
ROUND_TRIPS = 500
ECHO = """
import rospy
from rosplan_dispatch_msgs.msg import ActionFeedback
rospy.init_node("bench_echo")
pong = rospy.Publisher("/bench/pong", ActionFeedback, queue_size=10)
rospy.Subscriber("/bench/ping", ActionFeedback, pong.publish, queue_size=10)
rospy.spin()
"""
# Durative, so that each action's start waits for the previous action's end in the Esterel graph too.
DOMAIN = """(define (domain bench) (:requirements :strips :typing :durative-actions) (:types token)
  (:predicates (holds ?t - token))
  (:durative-action tick :parameters (?from ?to - token) :duration (= ?duration 0)
    :condition (at start (holds ?from))
    :effect (and (at start (not (holds ?from))) (at end (holds ?to)))))
"""


def write_bench_files(work: Path) -> tuple[Path, Path, Path]:
    tokens = " ".join(f"t{i}" for i in range(ACTIONS + 1))
    domain, problem, plan = work / "domain.pddl", work / "problem.pddl", work / "plan.pddl"
    domain.write_text(DOMAIN)
    problem.write_text(
        f"(define (problem chain) (:domain bench) (:objects {tokens} - token)\n"
        f"  (:init (holds t0)) (:goal (holds t{ACTIONS})))\n"
    )
    plan.write_text("".join(f"{i * 0.001:.3f}: (tick t{i} t{i + 1})  [0.000]\n" for i in range(ACTIONS)))
    return domain, problem, plan


def node(name: str, executable: str, **params) -> list[str]:
    import roslib.packages

    path = roslib.packages.find_node("plp_rosplan", executable)[0]
    return [path, f"__name:={name}"] + [f"_{key}:={value}" for key, value in params.items()]


def bare_round_trip(procs: Processes) -> float:
    import rospy
    from rosplan_dispatch_msgs.msg import ActionFeedback

    procs.start([sys.executable, "-c", ECHO])
    arrived = threading.Event()
    rospy.Subscriber("/bench/pong", ActionFeedback, lambda _: arrived.set(), queue_size=10)
    ping = rospy.Publisher("/bench/ping", ActionFeedback, queue_size=10)
    while ping.get_num_connections() == 0:
        time.sleep(0.05)
    samples = []
    for attempt in range(ROUND_TRIPS + 50):
        arrived.clear()
        started = time.perf_counter()
        ping.publish(ActionFeedback(action_id=attempt, status=2))
        if not arrived.wait(2.0):
            continue  # the echo's subscriber was still connecting
        samples.append(time.perf_counter() - started)
    return statistics.median(samples[50:])


def dispatch_overheads(procs: Processes, kind: str, work: Path) -> list[float]:
    import rospy
    from rosplan_dispatch_msgs.msg import ActionDispatch, ActionFeedback
    from rosplan_dispatch_msgs.srv import DispatchService, ParsingService

    domain, problem, plan = write_bench_files(work)
    kb = "rosplan_knowledge_base"
    started = [
        procs.start(node(kb, "knowledgeBase", domain_path=domain, problem_path=problem)),
        procs.start(node("rosplan_parsing_interface", f"pddl_{kind}_plan_parser", knowledge_base=kb)),
        procs.start(
            node(
                "rosplan_plan_dispatcher",
                f"pddl_{kind}_plan_dispatcher",
                knowledge_base=kb,
                plan_topic="/rosplan_parsing_interface/complete_plan",
                timeout_actions="false",
            )
        ),
        procs.start(
            node(
                "rosplan_interface_tick",
                "simulatedAction",
                pddl_action_name="tick",
                knowledge_base=kb,
                action_duration=0.0,
                action_dispatch_topic="/rosplan_plan_dispatcher/action_dispatch",
                action_feedback_topic="/rosplan_plan_dispatcher/action_feedback",
            )
        ),
    ]
    succeeded: dict[int, float] = {}
    dispatched: dict[int, float] = {}

    def on_feedback(message):
        if message.status == 2:
            succeeded.setdefault(message.action_id, time.perf_counter())

    def on_dispatch(message):
        if message.name == "tick":
            dispatched.setdefault(message.action_id, time.perf_counter())

    feedback = rospy.Subscriber(
        "/rosplan_plan_dispatcher/action_feedback", ActionFeedback, on_feedback, queue_size=1000
    )
    dispatch = rospy.Subscriber(
        "/rosplan_plan_dispatcher/action_dispatch", ActionDispatch, on_dispatch, queue_size=1000
    )
    rospy.wait_for_service("/rosplan_parsing_interface/parse_plan_from_file", 60)
    rospy.wait_for_service("/rosplan_plan_dispatcher/dispatch_plan", 60)
    time.sleep(3.0)  # the simulated action node reads the operator from the KB and subscribes
    rospy.ServiceProxy("/rosplan_parsing_interface/parse_plan_from_file", ParsingService)(str(plan))
    time.sleep(1.0)  # the plan reaches the dispatcher
    succeeded.clear()
    dispatched.clear()
    reply = rospy.ServiceProxy("/rosplan_plan_dispatcher/dispatch_plan", DispatchService)()
    time.sleep(0.5)
    feedback.unregister()
    dispatch.unregister()
    for child in started:
        child.terminate()
        child.wait(timeout=10)
        procs.children.remove(child)
    if not (reply.success and reply.goal_achieved):
        sys.exit(f"planning_bench: the {kind} dispatch did not reach the goal (success={reply.success})")
    return [
        dispatched[i + 1] - succeeded[i] for i in range(ACTIONS - 1) if i in succeeded and i + 1 in dispatched
    ]


def planner_times() -> tuple[float, float, list[float]]:
    from plp_rosplan.planning.planners import EmbeddedPlanner, PlanningRequest

    work = tempfile.mkdtemp(prefix="planning_bench_")
    tiny = PlanningRequest(
        str(FIXTURES / "test_domain" / "domain.pddl"),
        str(FIXTURES / "test_domain" / "test_problem.pddl"),
        work,
    )
    turtlebot = PlanningRequest(
        str(FIXTURES / "turtlebot" / "domain.pddl"),
        str(FIXTURES / "turtlebot" / "initial_state_problem.pddl"),
        work,
    )
    planner = EmbeddedPlanner()
    try:
        started = time.perf_counter()
        planner.plan(tiny)
        first = time.perf_counter() - started
        started = time.perf_counter()
        planner.plan(tiny)
        warm_tiny = time.perf_counter() - started
        runs = []
        for _ in range(5):
            result = planner.plan(turtlebot)
            if not result.found:
                sys.exit(f"planning_bench: {result.describe()}")
            runs.append(result.seconds)
        return first - warm_tiny, warm_tiny, runs
    finally:
        planner.close()


def main() -> None:
    procs = Processes()
    procs.start_master()
    try:
        import rosgraph

        deadline = time.monotonic() + 30
        while not rosgraph.is_master_online():
            if time.monotonic() > deadline:
                sys.exit("planning_bench: the ROS master did not start")
            time.sleep(0.1)
        import rospy

        rospy.init_node("planning_bench", disable_signals=True)
        bare = bare_round_trip(procs)
        print(
            f"planning_bench: bare rospy publish/subscribe round trip {bare * 1e6:.0f} us (median of "
            f"{ROUND_TRIPS})"
        )
        for kind in ("esterel", "simple"):
            gaps = dispatch_overheads(procs, kind, Path(tempfile.mkdtemp(prefix=f"planning_bench_{kind}_")))
            median = statistics.median(gaps)
            print(
                f"  {kind:7s} dispatcher, {ACTIONS} zero-duration actions: feedback -> next dispatch median "
                f"{median * 1e3:.2f} ms = {median / bare:.2f}x round trip (target < 5x); "
                f"p90 {statistics.quantiles(gaps, n=10)[-1] / bare:.2f}x, max {max(gaps) / bare:.2f}x"
            )
    finally:
        procs.stop_all()
    startup, tiny, turtlebot = planner_times()
    print(
        f"  embedded planner: worker start-up {startup:.2f} s (paid once per planner node); "
        f"per request: test_domain {tiny * 1e3:.0f} ms, "
        f"turtlebot median {statistics.median(turtlebot):.2f} s "
        f"(min {min(turtlebot):.2f} s over {len(turtlebot)}); a fresh interpreter per request would add "
        f"{startup:.2f} s each"
    )


if __name__ == "__main__":
    main()
