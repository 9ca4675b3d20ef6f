#!/usr/bin/env python3
"""Planning-system benchmark: the embedded planner's scale, coverage and demo latency; dispatch overhead.

``python bench/planning_bench.py [--quick]`` (``make bench`` runs the full tables; ``--quick`` is
CI-sized).  Prints tables only; it never passes or fails.

Planning scale: the coffee PLPs of plps/ (compiled as the demo compiles them) on buildings of 5, 10, 25
and 50 rooms with 1, 3, 6 and 10 cups (``coffee_buildings``): time, actions, summed cost, the best cost
any installed engine finds in 60 s, makespan of the scheduled plan, engine. Coverage: the pairs of
test/fixtures (ROSPlan's test domains, IPC-style domains written for it, ROSPlan users' constructs, the
demo) solved by ``plan`` and by each engine alone, with the route ``plan`` took. Demo latency: the demo
launched as ``make demo`` does, from its execution log: launch of the system (the simulated robot
already serving, as the demo starts it first) -> first attempt, first plan, first dispatched action;
failure -> next dispatch; the full run adds the demo with every node in a process of its own
(``PLP_ROSPLAN_FORK_SERVER=off``).

Dispatch: a plan of 50 zero-duration actions, each dispatched by the real dispatcher node over the
real topics to a simulated action node, which applies its effects in the real KB.  For every action,
the overhead is the time from its "succeeded" feedback to the next action's dispatch, both seen by
this process; it is printed as a ratio to one bare rospy publish/subscribe round trip (this process
→ an echo process → back) measured in the same run.  Target: median under 5x (ROSPlan's 10 Hz
dispatch loop costs about 100-200 ms per action).

Planner worker: the planner node's worker process on ROSPlan's turtlebot problem: start-up once,
then the time per request.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from coffee_buildings import coffee_problem, template_facts
from processes import Processes

ROOT = Path(__file__).resolve().parents[1] / "plp_rosplan"  # the catkin package
FIXTURES = ROOT / "test" / "fixtures" / "pddl"
CORPUS = ROOT / "test" / "fixtures" / "planning_corpus"
# The corpus pairs written the way ROSPlan users' projects write each construct that once stopped
# every engine: the number is the construct's row in the coverage table's legend.
USERS_CONSTRUCTS = {
    "roadmap_distance": "1",
    "travel_time": "2",
    "charging": "3",
    "static_or": "4",
    "ppddl_doors": "5",
}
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
    """The worker's start-up (paid once per planner node) and the time per request after it."""
    from plp_rosplan.planner.backends import EmbeddedPlanner, PlanningRequest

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


# ---------------------------------------------------------------- planning scale


def compiled_coffee(work: Path) -> tuple[Path, str]:
    """The coffee PLPs compiled as the demo compiles them: the domain and the template's facts."""
    out = work / "coffee_pddl"
    subprocess.run(
        [sys.executable, "-m", "plp_rosplan.cli", "compile", str(ROOT / "plps"), "-o", str(out)],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    return out / "domain.pddl", template_facts((out / "problem_template.pddl").read_text())


def reference_cost(domain: Path, problem: Path, seconds: float, with_aries: bool) -> tuple[float | None, str]:
    """The cheapest plan any installed engine finds within ``seconds`` each: Fast Downward's optimal
    search (A* with LM-cut) and its anytime search run to the end, on the classical form; aries'
    cost search on the temporal problem itself."""
    from plp_rosplan.pddl.reader import read_domain_file, read_problem_file
    from plp_rosplan.pddl.writer import write_domain
    from plp_rosplan.planner import fast_downward
    from plp_rosplan.planner.plan_command import plan_files
    from plp_rosplan.planner.sequential_form import sequential_domain

    parsed = read_domain_file(str(domain))
    form = sequential_domain(parsed, read_problem_file(str(problem), parsed))
    classical = problem.parent / "sequential_domain.pddl"
    classical.write_text(write_domain(form.domain))
    found: list[tuple[float, str]] = []
    searches = (("seq-opt-lmcut", "fast-downward A*"), (fast_downward.ANYTIME_ALIAS, "lama"))
    # Side by side, a core each (each search is one process), so a table costs half the time; no
    # more at once than there are cores, or each reference would search less than its seconds.
    with ThreadPoolExecutor(max_workers=max(1, min(len(searches), os.cpu_count() or 1))) as pool:
        results = pool.map(
            lambda alias: fast_downward.search(classical, problem, True, seconds, seconds, alias=alias),
            [alias for alias, _ in searches],
        )
        for (_, label), result in zip(searches, results):
            if result.status == "solved" and result.cost is not None:
                found.append((result.cost, label))
    if with_aries:  # beyond 10 rooms aries finds no plan within a minute
        aries = plan_files(str(domain), str(problem), seconds, "aries", quiet_window=seconds / 4)
        cost = _cost(aries.quality) if aries.found else None
        if cost is not None:
            found.append((cost, "aries"))
    return min(found) if found else (None, "none")


def _cost(quality: str) -> float | None:
    words = quality.split()
    return float(words[1].rstrip(";,")) if len(words) > 1 and words[0] == "cost" else None


def scale_table(quick: bool, reference_seconds: float) -> None:
    from plp_rosplan.planner.plan_command import plan_files

    work = Path(tempfile.mkdtemp(prefix="planning_scale_"))
    domain, facts = compiled_coffee(work)
    rooms_list, cups_list = ((5, 10, 50), (1, 10)) if quick else ((5, 10, 25, 50), (1, 3, 6, 10))
    print(
        f"\nplanning scale: coffee PLPs of plps/, rooms in a chain behind the hall, cups spread over them "
        f"(target <= 2 s at 50/10, cost <= 1.1 x the best any engine finds in {reference_seconds:g} s)"
    )
    print(
        f"  {'rooms':>5} {'cups':>4} {'time s':>7} {'cpu s':>6} {'actions':>7} {'cost':>7} {'best':>7} "
        f"{'ratio':>6} {'makespan':>9}  engine (route)"
    )
    for rooms in rooms_list:
        for cups in cups_list:
            problem = work / f"coffee_{rooms}_{cups}.pddl"
            problem.write_text(coffee_problem(rooms, cups, facts))
            cpu = _children_cpu() + time.process_time()
            started = time.perf_counter()
            result = plan_files(str(domain), str(problem), 60.0)
            seconds = time.perf_counter() - started
            cpu = _children_cpu() + time.process_time() - cpu  # this process and Fast Downward's
            cost = _cost(result.quality)
            best, _ = reference_cost(domain, problem, reference_seconds, rooms <= 10)
            best = min(b for b in (best, cost) if b is not None) if (best or cost) else None
            ratio = f"{cost / best:.3f}" if cost and best else "-"
            makespan = result.quality.rsplit("makespan ", 1)[-1] if "makespan" in result.quality else "-"
            engine = f"{result.planner} ({result.route})" if result.found else result.outcome.value
            print(
                f"  {rooms:>5} {cups:>4} {seconds:7.2f} {cpu:6.2f} {len(result.plan.splitlines()):>7} "
                f"{_number(cost):>7} {_number(best):>7} {ratio:>6} {makespan:>9}  {engine}"
            )


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _number(value: float | None) -> str:
    return "-" if value is None else f"{value:g}"


# ---------------------------------------------------------------- coverage


def corpus(work: Path) -> list[tuple[str, Path, Path]]:
    coffee_domain, facts = compiled_coffee(work)
    coffee_problem_file = work / "coffee_demo.pddl"
    coffee_problem_file.write_text(coffee_problem(5, 1, facts))
    pairs = [
        (
            "rosplan test_domain",
            FIXTURES / "test_domain" / "domain.pddl",
            FIXTURES / "test_domain" / "test_problem.pddl",
        ),
        (
            "rosplan turtlebot",
            FIXTURES / "turtlebot" / "domain.pddl",
            FIXTURES / "turtlebot" / "initial_state_problem.pddl",
        ),
        ("rosplan amazon", FIXTURES / "amazon" / "domain.pddl", FIXTURES / "amazon" / "problem.pddl"),
        ("coffee demo (PLPs)", coffee_domain, coffee_problem_file),
    ]
    for folder in sorted(CORPUS.iterdir()):
        (domain,) = [*folder.glob("domain.pddl"), *folder.glob("domain.ppddl")]
        (problem,) = folder.glob("problem.*pddl")
        construct = USERS_CONSTRUCTS.get(folder.name)
        pairs.append((f"{folder.name} ({construct})" if construct else folder.name, domain, problem))
    return pairs


def coverage_table(quick: bool) -> None:
    from plp_rosplan.planner.engine_registry import ENGINES
    from plp_rosplan.planner.plan_command import plan_files

    seconds = 10.0 if quick else 30.0
    work = Path(tempfile.mkdtemp(prefix="planning_coverage_"))
    engines = list(ENGINES)
    print(
        f"\ncoverage: solved by plan vs by each engine alone ({seconds:g} s each; target: plan solves "
        "every pair"
    )
    print("  any single engine solves); s = solved (time s), - = not solved, n = proven unsolvable;")
    print("  plan's route: the engine that answered, how, and whether the model was preprocessed first")
    print(
        "  users' constructs: (1) a function given for some pairs only, (2) durations from static "
        "functions, (3) a duration"
    )
    print("  from a changing value, (4) a static comparison in an 'or', (5) PPDDL probabilistic effects")
    print(f"  {'pair':<26} {'plan':>12} " + " ".join(f"{e:>14}" for e in engines) + "  plan's route")
    solved_by = {name: 0 for name in ["plan", *engines]}
    missed = []
    for name, domain, problem in corpus(work):
        cells = []
        any_engine = False
        route = "-"
        for engine in ["", *engines]:
            result = plan_files(str(domain), str(problem), seconds, engine)
            if not engine:
                route = _route(result)
            mark = (
                f"s {result.seconds:.1f}"
                if result.found
                else ("n" if result.outcome.value == "no_plan" else "-")
            )
            cells.append(mark)
            if result.found:
                solved_by[engine or "plan"] += 1
                any_engine = any_engine or bool(engine)
        if any_engine and not cells[0].startswith("s"):
            missed.append(name)
        print(f"  {name:<26} {cells[0]:>12} " + " ".join(f"{c:>14}" for c in cells[1:]) + f"  {route}")
    print("  solved: " + ", ".join(f"{k} {v}" for k, v in solved_by.items()))
    print(f"  pairs some engine solves but plan does not: {', '.join(missed) or 'none'}")


def _route(result) -> str:
    if not result.found:
        return "-"
    folded = any(note.startswith("preprocessed: ") for note in result.notes)
    determinised = any(note.startswith("PPDDL: ") for note in result.notes)
    route = f" [{result.route}]" if result.route else ""
    return (
        f"{result.planner}{route}"
        + (", preprocessed" if folded else "")
        + (", all-outcomes determinisation" if determinised else "")
    )


# ---------------------------------------------------------------- demo latency


def demo_latency(quick: bool) -> None:
    """The demo as ``make demo`` runs it: launch -> first attempt, plan, first dispatch; failure ->
    next dispatch (targets <= 3 s and <= 1 s)."""
    from plp_rosplan.plans.plan_model import FeedbackStatus

    print(
        "\ndemo latency (roslaunch plp_rosplan demo.launch; t = 0 when the demo launches the system, "
        "its simulated robot already up; targets <= 3 s and <= 1 s)"
    )
    print(
        f"  {'seed':>4} {'attempt 1':>9} {'1st plan':>8} {'1st dispatch':>12} {'failure->next dispatch':>24}"
        f"  planner lines"
    )
    # The last row starts every node in a process of its own (no fork server), for comparison.
    for seed, fork_server in [(39, "")] if quick else [(39, ""), (0, ""), (39, "off")]:
        out = Path(tempfile.mkdtemp(prefix=f"planning_demo_{seed}_"))
        subprocess.run(
            ["roslaunch", "plp_rosplan", "demo.launch", f"seed:={seed}", f"out_dir:={out}"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            timeout=400,
            check=False,
            env={**os.environ, "PLP_ROSPLAN_FORK_SERVER": fork_server},
        )
        events = [json.loads(line) for line in (out / "execution_log.jsonl").read_text().splitlines()]
        attempts = [e["t"] for e in events if e["event"] == "attempt"]
        plans = [e for e in events if e["event"] == "planning"]
        dispatches = [e["t"] for e in events if e["event"] == "dispatch"]
        failures = [
            e["t"] for e in events if e["event"] == "feedback" and e.get("status") == FeedbackStatus.FAILED
        ]
        gaps = [min((d for d in dispatches if d > f), default=float("nan")) - f for f in failures]
        print(
            f"  {seed:>4} {_seconds(attempts):>9} {_seconds([p['t'] for p in plans]):>8} "
            f"{_seconds(dispatches):>12} {', '.join(f'{g:.2f}' for g in gaps) or 'no failure':>24}  "
            + " | ".join(_engine_and_time(p["outcome"]) for p in plans)
            + ("  (PLP_ROSPLAN_FORK_SERVER=off: every node in a process of its own)" if fork_server else "")
        )


def _seconds(times: list[float]) -> str:
    return f"{times[0]:.2f}" if times else "-"


def _engine_and_time(line: str) -> str:
    head = line.split(":", 1)[0]
    after = line.split(" after ", 1)[-1].split(" s", 1)[0]
    return f"{head} {after} s"


def main() -> None:
    arguments = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    arguments.add_argument("--quick", action="store_true", help="CI-sized: fewer sizes, shorter references")
    tables = ("worker", "scale", "coverage", "demo", "dispatch")
    arguments.add_argument("--only", choices=tables, action="append", help="these tables only")
    arguments.add_argument(
        "--reference-seconds", type=float, help="each reference engine's time (60, --quick 10)"
    )
    chosen = arguments.parse_args()
    quick, only = chosen.quick, chosen.only or tables
    if "worker" in only:
        startup, tiny, turtlebot = planner_times()
        print(
            f"planning_bench: embedded planner worker start-up {startup:.2f} s (paid once per planner node); "
            f"per request: test_domain {tiny * 1e3:.0f} ms, "
            f"turtlebot median {statistics.median(turtlebot):.2f} s "
            f"(min {min(turtlebot):.2f} s over {len(turtlebot)})"
        )
    if "scale" in only:
        scale_table(quick, chosen.reference_seconds or (10.0 if quick else 60.0))
    if "coverage" in only:
        coverage_table(quick)
    if "demo" in only:
        demo_latency(quick)
    if "dispatch" in only:
        dispatch_table()


def dispatch_table() -> None:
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


if __name__ == "__main__":
    main()
