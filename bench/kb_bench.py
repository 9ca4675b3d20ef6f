#!/usr/bin/env python3
"""Knowledge-base benchmark: real ROS service calls against a KB holding 10,000 facts.

Starts its own master, a bare std_srvs/Empty server (the floor no service round trip can beat) and
the KB, each in its own process, then prints every measurement as a ratio to the bare round trip of
the same run.  For reference it also times a trivial server of the KB's own service types (answers
at once with prebuilt messages, stores nothing): the part of a ratio that is rospy's message
(de)serialization, which no KB can avoid.  It times the typed client (``kb_client``, core items in
and out) on the same calls, to show what its conversions and retry wrapper add to a raw proxy.  Also
prints the time from starting the KB process to its
services answering, with a
10,000-fact problem file (memory only, with a fresh ~persist_path, and resuming that database).
Prints numbers only; it never passes or fails.  Targets: update and query_state within 1.5x,
update_array(1000) under 50x, start-up under 2 s.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

from processes import Processes

FACTS = 10_000
ROOT = Path(__file__).resolve().parents[1] / "plp_rosplan"  # the catkin package
DOMAIN = ROOT / "test" / "fixtures" / "pddl" / "turtlebot" / "domain.pddl"
BARE_SERVER = """
import rospy
from diagnostic_msgs.msg import KeyValue
from rosplan_knowledge_msgs import srv
from rosplan_knowledge_msgs.msg import KnowledgeItem
from std_srvs.srv import Empty, EmptyResponse
rospy.init_node("bare_server")
facts = [KnowledgeItem(knowledge_type=1, attribute_name="visited", values=[KeyValue("wp", "wp%d" % i)])
         for i in range(FACTS)]
rospy.Service("/bare", Empty, lambda req: EmptyResponse())
kb = "/trivial_kb/"
rospy.Service(kb + "update", srv.KnowledgeUpdateService, lambda req: srv.KnowledgeUpdateServiceResponse(True))
rospy.Service(kb + "update_array", srv.KnowledgeUpdateServiceArray,
              lambda req: srv.KnowledgeUpdateServiceArrayResponse(True))
rospy.Service(kb + "query_state", srv.KnowledgeQueryService,
              lambda req: srv.KnowledgeQueryServiceResponse(True, [True] * len(req.knowledge), []))
rospy.Service(kb + "state/propositions", srv.GetAttributeService,
              lambda req: srv.GetAttributeServiceResponse(facts if not req.predicate_name else facts[:1]))
rospy.spin()
"""


def write_problem(path: Path) -> None:
    """10,000 waypoints, 9,999 visited facts and one robot: 10,000 facts in :init.  The waypoints the
    timed updates visit (``extra``, ``batch0`` ...) are declared too, since the KB refuses facts on
    objects it does not hold."""
    waypoints = " ".join([*(f"wp{i}" for i in range(FACTS)), "extra", *(f"batch{i}" for i in range(1000))])
    init = "\n".join(f"    (visited wp{i})" for i in range(FACTS - 1))
    path.write_text(
        f"(define (problem bench) (:domain turtlebot)\n(:objects {waypoints} - waypoint\n"
        f"  kenny - robot)\n(:init\n{init}\n    (docked kenny))\n(:goal (docked kenny)))\n"
    )


def batch_time(function, calls: int) -> float:
    start = time.perf_counter()
    for _ in range(calls):
        function()
    return (time.perf_counter() - start) / calls


def against_floor(function, calls: int, floor, floor_calls: int, repeats: int = 5) -> tuple[float, float]:
    """Best mean seconds per call of ``function`` and of the bare ``floor``, measured alternately.

    Alternating keeps both in the same time window, so the ratio holds on a machine whose load
    changes (the best of several runs is the least disturbed one).
    """
    best, best_floor = float("inf"), float("inf")
    for _ in range(repeats):
        best_floor = min(best_floor, batch_time(floor, floor_calls))
        best = min(best, batch_time(function, calls))
    return best, best_floor


def main() -> None:
    procs = Processes()
    procs.start_master()
    try:
        run(procs)
    finally:
        procs.stop_all()


def start_kb(procs: Processes, problem: Path, persist: str = "") -> tuple[subprocess.Popen, float]:
    """Start the KB; seconds until its last-advertised service answers a real call.

    Polls every 10 ms (rospy.wait_for_service sleeps 0.3 s between tries, too coarse here).
    """
    import roslib.packages
    import rospy

    from plp_rosplan.srv import MessageStoreDelete

    executable = roslib.packages.find_node("plp_rosplan", "knowledge_base")[0]
    last = rospy.ServiceProxy("/rosplan_knowledge_base/message_store/delete", MessageStoreDelete)
    started = time.perf_counter()
    child = procs.start(
        [
            executable,
            "__name:=rosplan_knowledge_base",
            f"_domain_path:={DOMAIN}",
            f"_problem_path:={problem}",
            f"_persist_path:={persist}",
        ]
    )
    while True:
        try:
            last("")
            return child, time.perf_counter() - started
        except (rospy.ServiceException, OSError):
            if child.poll() is not None:
                sys.exit(f"kb_bench: the knowledge base exited with status {child.returncode}")
            time.sleep(0.01)


def wait_for_master() -> None:
    import rosgraph

    deadline = time.monotonic() + 30
    while not rosgraph.is_master_online():
        if time.monotonic() > deadline:
            sys.exit("kb_bench: the ROS master did not start")
        time.sleep(0.1)


def run(procs: Processes) -> None:
    wait_for_master()
    import rospy
    from diagnostic_msgs.msg import KeyValue
    from rosplan_knowledge_msgs import srv
    from rosplan_knowledge_msgs.msg import KnowledgeItem
    from std_srvs.srv import Empty

    rospy.init_node("kb_bench", disable_signals=True)
    procs.start([sys.executable, "-c", f"FACTS = {FACTS}\n" + BARE_SERVER])
    rospy.wait_for_service("/bare", timeout=30)
    rospy.wait_for_service("/trivial_kb/state/propositions", timeout=30)
    # Two floors: a persistent connection (the fastest a rospy client can be) and rospy's default
    # proxy, which looks the service up and connects on every call (what most clients use).
    bare = {
        persistent: rospy.ServiceProxy("/bare", Empty, persistent=persistent) for persistent in (True, False)
    }

    work = Path(tempfile.mkdtemp(prefix="kb_bench_"))
    problem = work / "problem.pddl"
    write_problem(problem)

    def fact(name: str, *values: str) -> KnowledgeItem:
        return KnowledgeItem(
            knowledge_type=KnowledgeItem.FACT, attribute_name=name, values=[KeyValue("wp", v) for v in values]
        )

    add, remove = (
        srv.KnowledgeUpdateServiceRequest.ADD_KNOWLEDGE,
        srv.KnowledgeUpdateServiceRequest.REMOVE_KNOWLEDGE,
    )
    one = fact("visited", "extra")
    probe = [fact("visited", f"wp{FACTS // 2}")]
    batch = [fact("visited", f"batch{i}") for i in range(1000)]

    def timings(kb: str, persistent: bool) -> dict[str, tuple[float, float]]:
        """(seconds per call, bare seconds per call measured alongside) of each operation."""

        def proxy(name, service_type):
            return rospy.ServiceProxy(kb + name, service_type, persistent=persistent)

        update = proxy("update", srv.KnowledgeUpdateService)
        array = proxy("update_array", srv.KnowledgeUpdateServiceArray)
        query = proxy("query_state", srv.KnowledgeQueryService)
        props = proxy("state/propositions", srv.GetAttributeService)
        toggle = iter(range(10**9))
        flip = iter(range(10**9))
        floor = bare[persistent]
        floor_calls = 300 if persistent else 50
        return {
            "update (1 fact)": against_floor(
                lambda: update(add if next(toggle) % 2 == 0 else remove, one), 300, floor, floor_calls
            ),
            "query_state (1 fact)": against_floor(lambda: query(probe), 300, floor, floor_calls),
            "update_array (1,000 facts)": against_floor(
                lambda: array([add if next(flip) % 2 == 0 else remove] * 1000, batch), 10, floor, floor_calls
            ),
            "state/propositions (all 10,000)": against_floor(lambda: props(""), 3, floor, floor_calls),
            "state/propositions (1 of 10,000)": against_floor(
                lambda: props("docked"), 100, floor, floor_calls
            ),
        }

    targets = {
        "update (1 fact)": "target < 1.5x",
        "query_state (1 fact)": "target < 1.5x",
        "update_array (1,000 facts)": "target < 50x",
    }
    trivial = {persistent: timings("/trivial_kb/", persistent) for persistent in (True, False)}

    from plp_rosplan.kb import items
    from plp_rosplan.kb.kb_client import KnowledgeBaseClient

    def client_timings() -> dict[str, tuple[float, float]]:
        """The typed client's calls, timed like ``timings`` (its connections are persistent)."""
        client = KnowledgeBaseClient("rosplan_knowledge_base")
        probe_item = [items.fact("visited", ("wp", f"wp{FACTS // 2}"))]
        batch_items = [items.fact("visited", ("wp", f"batch{i}")) for i in range(1000)]
        flip = iter(range(10**9))

        def update_batch() -> None:
            kind = items.ADD_KNOWLEDGE if next(flip) % 2 == 0 else items.REMOVE_KNOWLEDGE
            client.update_array([(kind, item) for item in batch_items])

        floor = bare[True]
        return {
            "query_state (1 fact)": against_floor(lambda: client.query(probe_item), 300, floor, 300),
            "update_array (1,000 facts)": against_floor(update_batch, 10, floor, 300),
            "state/propositions (all 10,000)": against_floor(lambda: client.propositions(""), 3, floor, 300),
        }

    def measure(label: str) -> None:
        print(f"  {label}")
        for persistent in (True, False):
            kb = timings("/rosplan_knowledge_base/", persistent)
            count = len(
                rospy.ServiceProxy("/rosplan_knowledge_base/state/propositions", srv.GetAttributeService)(
                    ""
                ).attributes
            )
            if count != FACTS:
                sys.exit(f"kb_bench: the KB holds {count} facts, expected {FACTS}")
            floors = sorted(f for _, f in kb.values())
            print(
                f"    {'persistent connection' if persistent else 'default rospy proxy'}: bare round trip "
                f"{floors[len(floors) // 2] * 1e6:.0f} us (median of the floors measured alongside)"
            )
            print(f"      {'':34s} {'KB':>9s}    {'ratio':>8s}   (trivial server, same types)")
            for name, (seconds, floor) in kb.items():
                reference, reference_floor = trivial[persistent][name]
                print(
                    f"      {name:34s} {seconds * 1e3:9.3f} ms {seconds / floor:8.2f}x   "
                    f"({reference / reference_floor:8.2f}x)  {targets.get(name, '')}"
                )
            if persistent:
                print(f"      typed client (core items)          {'':9s}    {'ratio':>8s}   (raw proxy)")
                for name, (seconds, floor) in client_timings().items():
                    raw, raw_floor = kb[name]
                    print(
                        f"      {name:34s} {seconds * 1e3:9.3f} ms {seconds / floor:8.2f}x   "
                        f"({raw / raw_floor:8.2f}x)"
                    )

    print(f"kb_bench: KB with {FACTS:,} facts, ratios to a bare std_srvs/Empty round trip of the same run")
    kb, startup = start_kb(procs, problem)
    print(f"  start-up, {FACTS:,}-fact problem, memory only: {startup:.2f} s  (target < 2 s)")
    measure("memory only (ROSPlan's behaviour)")
    procs.stop(kb)

    persist = str(work / "kb.sqlite")
    kb, startup = start_kb(procs, problem, persist)
    print(f"  start-up, {FACTS:,}-fact problem, new ~persist_path: {startup:.2f} s")
    procs.stop(kb)
    kb, startup = start_kb(procs, problem, persist)
    print(f"  start-up, resuming a {FACTS:,}-fact ~persist_path: {startup:.2f} s")
    measure("with ~persist_path (every change committed to SQLite before the answer)")
    procs.stop(kb)


if __name__ == "__main__":
    main()
