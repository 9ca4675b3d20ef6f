"""The dashboard's state: actions through their states, plans told apart, lanes, replans, the KB's
changes and who made them, modules against their PLPs, and every list bounded."""

from __future__ import annotations

import json

from plp_rosplan.dashboard import mission as m
from plp_rosplan.dashboard.mission import (
    GraphNodeAction,
    KnowledgeState,
    Mission,
    ModuleReport,
    PlannedAction,
)

DOT = (
    'digraph plan {\n0[ label="plan_start",style=filled,fillcolor=black,fontcolor=white];\n'
    '1[ label="grasp_start\n(robot1,cup)",style=filled,fillcolor=darkgoldenrod2];\n'
    '2[ label="grasp_end\n(robot1,cup)"];\n'
    '"0" -> "1" [ label="[0.001, inf]" , penwidth=2, color="black"]\n'
    '"1" -> "2" [ label="[2, 2]" , penwidth=2, color="red"]\n}\n'
)


def plan_of(*names: str, robot: str = "robot1") -> list[PlannedAction]:
    return [PlannedAction(i, name, (robot, "cup"), float(i), 2.0) for i, name in enumerate(names)]


def nodes_of(count: int) -> list[GraphNodeAction]:
    return [GraphNodeAction(1 + 2 * i + end, i, bool(end)) for i in range(count) for end in (0, 1)]


def knowledge(facts=(), functions=None, goals=(), instances=None) -> KnowledgeState:
    return KnowledgeState(
        instances if instances is not None else {"robot1": "robot", "cup": "cup"},
        frozenset(facts),
        functions or {},
        frozenset(goals),
    )


def states(mission: Mission) -> list[tuple[str, str, str]]:
    return [(a["key"], a["name"], a["state"]) for a in mission.section("plan")["actions"]]


def test_an_action_goes_from_planned_to_running_to_succeeded():
    mission = Mission()
    assert mission.plan(plan_of("grasp"), nodes_of(1), 100.0) == {"plan"}
    assert states(mission) == [("1.0", "grasp", "planned")]
    mission.dispatched(0, "grasp", ("robot1", "cup"), 101.0)
    assert states(mission) == [("1.0", "grasp", "running")]
    mission.feedback(0, 2, "", 103.5)
    action = mission.section("plan")["actions"][0]
    assert (action["state"], action["started"], action["ended"]) == ("succeeded", 1.0, 3.5)


def test_a_failure_keeps_its_reason_and_a_late_success_does_not_undo_it():
    mission = Mission()
    mission.plan(plan_of("grasp"), nodes_of(1), 0.0)
    mission.dispatched(0, "grasp", ("robot1", "cup"), 1.0)
    mission.feedback(0, 10, "slipped: cup slipped", 2.0)
    mission.feedback(0, 2, "", 3.0)
    action = mission.section("plan")["actions"][0]
    assert (action["state"], action["reason"]) == ("failed", "slipped: cup slipped")


def test_a_false_precondition_is_a_failure_saying_so():
    mission = Mission()
    mission.plan(plan_of("grasp"), nodes_of(1), 0.0)
    mission.feedback(0, m.PRECONDITION_FALSE, "", 1.0)
    assert mission.section("plan")["actions"][0]["reason"] == "precondition false"


def test_a_new_plan_numbered_alike_is_a_new_plan_and_drops_the_old_unstarted_actions():
    mission = Mission()
    mission.plan(plan_of("observe", "grasp", "carry"), nodes_of(3), 0.0)
    mission.dispatched(0, "observe", ("robot1", "cup"), 1.0)
    mission.feedback(0, 2, "", 2.0)
    mission.dispatched(1, "grasp", ("robot1", "cup"), 2.0)
    mission.feedback(1, 10, "slipped", 3.0)
    mission.plan(plan_of("grasp", "carry"), nodes_of(2), 4.0)  # the same plan id 0, ids from 0 again
    mission.dispatched(0, "grasp", ("robot1", "cup"), 5.0)
    assert states(mission) == [
        ("1.0", "observe", "succeeded"),
        ("1.1", "grasp", "failed"),
        ("2.0", "grasp", "running"),
        ("2.1", "carry", "planned"),
    ]
    assert mission.section("plan")["current_plan"] == 2


def test_an_action_dispatched_before_its_plan_was_seen_is_shown():
    mission = Mission()
    mission.dispatched(7, "navigate", ("lab", "kitchen"), 10.0)
    assert states(mission) == [("0.7", "navigate", "running")]


def test_lanes_are_the_robots_of_the_first_arguments():
    mission = Mission()
    mission.knowledge_state(
        knowledge(instances={"robot1": "robot", "robot2": "robot", "lab": "room"}), "", 0.0
    )
    actions = [
        PlannedAction(0, "navigate", ("robot1", "lab"), 0.0, 1.0),
        PlannedAction(1, "navigate", ("robot2", "lab"), 0.0, 1.0),
        PlannedAction(2, "open", ("lab",), 0.0, 1.0),
    ]
    mission.plan(actions, [], 0.0)
    plan = mission.section("plan")
    assert [a["robot"] for a in plan["actions"]] == ["robot1", "robot2", ""]
    assert plan["lanes"] == ["", "robot1", "robot2"]


def test_robots_learned_later_move_actions_to_their_lanes():
    mission = Mission()
    mission.plan(plan_of("grasp"), [], 0.0)
    assert mission.section("plan")["actions"][0]["robot"] == ""
    assert "plan" in mission.knowledge_state(knowledge(), "", 1.0)
    assert mission.section("plan")["actions"][0]["robot"] == "robot1"


def test_replans_are_the_attempts_after_the_first_with_their_reasons():
    mission = Mission()
    mission.attempt("attempt 1/8: planning from the current knowledge base", 10.0)
    mission.attempt("attempt 2/8: replanning because grasp failed", 25.5)
    assert mission.section("plan")["replans"] == [
        {"time": 15.5, "attempt": 2, "reason": "replanning because grasp failed"}
    ]
    mission.supervisor_result(json.dumps({"goal_achieved": True, "attempts": 2}), 40.0)
    supervisor = mission.section("supervisor")
    assert supervisor["result"]["goal_achieved"] is True
    assert supervisor["total_time"] == 30.0
    assert [a["line"][:9] for a in supervisor["attempts"]] == ["attempt 1", "attempt 2"]


def test_a_result_that_is_not_json_is_shown_as_its_text():
    mission = Mission()
    mission.supervisor_result("goals achieved <b>", 1.0)
    assert mission.section("supervisor")["result"] == {"description": "goals achieved <b>"}


def test_knowledge_changes_name_the_client_and_the_action_just_running():
    mission = Mission()
    mission.knowledge_state(knowledge({"(at lab)"}, {"(battery)": 1.0}, {"(at office)"}), "", 0.0)
    mission.plan(plan_of("navigate"), [], 0.0)
    mission.dispatched(0, "navigate", ("robot1", "cup"), 1.0)
    mission.knowledge_state(
        knowledge({"(at office)"}, {"(battery)": 0.5}, {"(at office)"}), "/plp_dispatchers", 2.0
    )
    k = mission.section("knowledge")
    assert [(c["change"], c["by"], c["action"]) for c in k["changes"]] == [
        ("(battery) = 0.5", "/plp_dispatchers", "navigate(robot1,cup)"),
        ("- (at lab)", "/plp_dispatchers", "navigate(robot1,cup)"),
        ("+ (at office)", "/plp_dispatchers", "navigate(robot1,cup)"),
    ]
    assert k["facts"] == [{"fact": "(at office)", "by": "/plp_dispatchers", "action": "navigate(robot1,cup)"}]
    assert k["functions"] == [["(battery)", 0.5]]
    assert k["goals"] == ["(at office)"]


def test_a_change_long_after_the_last_action_is_not_put_down_to_it():
    mission = Mission()
    mission.knowledge_state(knowledge(), "", 0.0)
    mission.plan(plan_of("navigate"), [], 0.0)
    mission.dispatched(0, "navigate", ("robot1", "cup"), 1.0)
    mission.knowledge_state(knowledge({"(door_open)"}), "/sensing_interface", 1.0 + m.ATTRIBUTION_WINDOW + 1)
    assert mission.section("knowledge")["changes"][0]["action"] == ""


def report(event: str, **fields) -> ModuleReport:
    values = {"plp_name": "grasp", "execution_id": "grasp#1", "event": event, "elapsed": 0.0, "message": ""}
    return ModuleReport(**{**values, **fields})


def test_modules_count_runs_successes_and_failures_by_mode():
    mission = Mission()
    triggered = report(
        "triggered",
        expected_runtime=2.0,
        runtime_distribution="uniform(1, 3)",
        runtime_quantiles=((0.5, 2.0), (0.99, 2.98)),
        success_probability_low=0.9,
        success_probability_high=0.9,
    )
    for outcome, mode, elapsed in [("success", "", 1.5), ("failure", "slipped", 1.0), ("timeout", "", 5.0)]:
        mission.module_report(triggered, 0.0)
        mission.module_report(report("ended", outcome=outcome, failure_mode=mode, elapsed=elapsed), 1.0)
    mission.module_report(report("warning", warning_kind="late", message="past q0.99"), 2.0)
    module = mission.section("modules")["modules"][0]
    assert (module["runs"], module["successes"], module["failures"]) == (3, 1, {"slipped": 1, "timeout": 1})
    assert (module["mean_runtime"], module["expected_runtime"], module["distribution"]) == (
        1.5,
        2.0,
        "uniform(1, 3)",
    )
    assert module["warnings"] == [{"time": 2.0, "kind": "late", "message": "past q0.99"}]
    assert module["calibration"] == []  # too few runs to judge


def test_a_module_failing_far_more_than_its_plp_says_gets_a_calibration_warning():
    mission = Mission()
    triggered = report("triggered", success_probability_low=0.95, success_probability_high=0.95)
    for _ in range(m.CALIBRATION_MIN_RUNS + 3):
        mission.module_report(triggered, 0.0)
        mission.module_report(report("ended", outcome="failure", failure_mode="slipped", elapsed=1.0), 1.0)
    (warning,) = mission.section("modules")["modules"][0]["calibration"]
    assert warning.startswith("success rate 0.00 over 8 runs, the PLP declares 0.95")


def test_runs_slower_than_the_plps_top_quantile_get_a_calibration_warning():
    mission = Mission()
    triggered = report("triggered", success_probability_low=1.0, success_probability_high=1.0,
                       runtime_quantiles=((0.99, 2.0),))  # fmt: skip
    for _ in range(m.CALIBRATION_MIN_RUNS):
        mission.module_report(triggered, 0.0)
        mission.module_report(report("ended", outcome="success", elapsed=9.0), 1.0)
    assert mission.section("modules")["modules"][0]["calibration"] == [
        "5 of 5 runs took longer than the PLP's 0.99 quantile (2 s)"
    ]


def test_the_graph_shows_each_node_with_its_state_and_a_failed_action_as_failed():
    mission = Mission()
    mission.plan(plan_of("grasp"), nodes_of(1), 0.0)
    mission.plan_graph(DOT, 0.0)
    graph = mission.section("graph")
    assert [(n["id"], n["state"]) for n in graph["nodes"]] == [
        ("0", "start"),
        ("1", "running"),
        ("2", "waiting"),
    ]
    assert graph["nodes"][1]["label"] == "grasp_start\n(robot1,cup)"
    assert [(e["source"], e["sink"], e["active"]) for e in graph["edges"]] == [
        ("0", "1", False),
        ("1", "2", True),
    ]
    mission.dispatched(0, "grasp", ("robot1", "cup"), 0.5)
    assert [n["state"] for n in mission.section("graph")["nodes"]] == ["start", "done", "running"]
    assert mission.feedback(0, 10, "slipped", 1.0) == {"plan", "graph"}
    # both ends of a failed action: neither will happen as planned
    assert [n["state"] for n in mission.section("graph")["nodes"]] == ["start", "failed", "failed"]


def test_everything_kept_is_bounded():
    mission = Mission()
    for i in range(m.MOST_ACTIONS + 50):
        mission.dispatched(i, "navigate", ("a", "b"), float(i))
    for i in range(m.MOST_ATTEMPTS + 20):
        mission.attempt(f"attempt {i + 1}/999: again", float(i))
    mission.knowledge_state(knowledge(), "", 0.0)
    mission.knowledge_state(knowledge({f"(f{i})" for i in range(m.MOST_CHANGES + 40)}), "x", 1.0)
    for i in range(m.MOST_MODULES + 5):
        mission.module_report(report("triggered", plp_name=f"plp{i}"), 0.0)
    for _ in range(m.MOST_RUNTIMES + 5):
        mission.module_report(report("ended", plp_name="plp0", outcome="success", elapsed=1.0), 0.0)
    snapshot = mission.snapshot()
    assert len(snapshot["plan"]["actions"]) == m.MOST_ACTIONS
    assert snapshot["plan"]["actions"][-1]["action_id"] == m.MOST_ACTIONS + 49  # the newest kept
    assert len(snapshot["supervisor"]["attempts"]) == m.MOST_ATTEMPTS
    assert len(snapshot["plan"]["replans"]) == m.MOST_ATTEMPTS
    assert len(snapshot["knowledge"]["changes"]) == m.MOST_CHANGES
    assert len(snapshot["modules"]["modules"]) == m.MOST_MODULES
    assert len(snapshot["modules"]["modules"][0]["runtimes"]) == m.MOST_RUNTIMES
    json.dumps(snapshot)


def test_a_change_is_put_down_to_the_recent_action_naming_its_objects():
    mission = Mission()
    robots = {"robot1": "robot", "robot2": "robot"}
    mission.knowledge_state(knowledge(instances=robots), "", 0.0)
    mission.plan([PlannedAction(0, "grasp", ("robot1", "cup_2"), 0.0, 1.0),
                  PlannedAction(1, "navigate", ("robot2", "lab"), 0.0, 1.0)], [], 0.0)  # fmt: skip
    mission.dispatched(0, "grasp", ("robot1", "cup_2"), 1.0)
    mission.dispatched(1, "navigate", ("robot2", "lab"), 1.5)
    mission.knowledge_state(
        knowledge({"(holding robot1 cup_2)"}, instances=robots), "/robot1/plp_dispatchers", 2.0
    )
    (change,) = mission.section("knowledge")["changes"]
    assert (change["change"], change["action"]) == ("+ (holding robot1 cup_2)", "grasp(robot1,cup_2)")


def test_the_graph_keeps_what_was_seen_when_the_dispatchers_last_graph_has_no_colours():
    mission = Mission()
    mission.plan(plan_of("grasp"), nodes_of(1), 0.0)
    mission.dispatched(0, "grasp", ("robot1", "cup"), 0.5)
    mission.feedback(0, 2, "", 1.0)
    mission.plan_graph(DOT.replace(",style=filled,fillcolor=darkgoldenrod2", ""), 2.0)
    assert [n["state"] for n in mission.section("graph")["nodes"]] == ["start", "done", "done"]


def test_a_cancel_request_marks_the_running_action_and_is_no_action_itself():
    mission = Mission()
    mission.plan(plan_of("navigate"), nodes_of(1), 0.0)
    mission.dispatched(0, "navigate", ("robot1", "cup"), 1.0)
    assert mission.dispatched(0, "cancel_action", ("robot1", "cup"), 2.0) == {"plan"}
    assert states(mission) == [("1.0", "navigate", "running")]
    mission.feedback(0, 10, "preempted", 3.0)
    assert mission.section("plan")["actions"][0]["reason"] == "preempted"
    assert mission.dispatched(5, "cancel_action", (), 4.0) == set()
    assert len(states(mission)) == 1


def test_an_action_still_running_when_its_plan_is_given_up_is_cancelled():
    mission = Mission()
    mission.plan(plan_of("navigate", "grasp"), nodes_of(2), 0.0)
    mission.dispatched(0, "navigate", ("robot1", "cup"), 1.0)
    mission.dispatched(0, "cancel_action", ("robot1", "cup"), 2.0)
    mission.plan(plan_of("navigate"), nodes_of(1), 3.0)
    old = mission.section("plan")["actions"][0]
    assert (old["key"], old["state"], old["ended"], old["reason"]) == (
        "1.0",
        "cancelled",
        3.0,
        "cancel requested",
    )
    assert states(mission)[1:] == [("2.0", "navigate", "planned")]
