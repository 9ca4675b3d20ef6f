import sys

from plp_rosplan.kb.items import fact
from plp_rosplan.pddl.details import operator_details
from plp_rosplan.pddl.reader import read_domain_file
from plp_rosplan.plans.dot import DispatchView, plan_graph_dot
from plp_rosplan.plans.esterel import EdgeType, NodeType, build_esterel_plan
from plp_rosplan.plans.plan_lines import bind_plan, read_plan_lines

SECOND = 1_000_000_000


def esterel_of(pddl_dir, domain_name, plan_text, **kwargs):
    domain = read_domain_file(str(pddl_dir / domain_name / "domain.pddl"))
    details = {a.name: operator_details(domain, a.name) for a in domain.actions}
    keys = {name: [k for k, _ in d.formula.typed_parameters] for name, d in details.items()}
    actions = bind_plan(read_plan_lines(plan_text), keys.get)
    return build_esterel_plan(actions, details.__getitem__, **kwargs)


def test_amazon_test_plan_gives_13_nodes_and_21_edges(pddl_dir):
    plan = esterel_of(pddl_dir, "amazon", (pddl_dir / "amazon" / "test_plan.pddl").read_text())
    assert len(plan.nodes) == 13 and len(plan.edges) == 21
    assert [n.node_id for n in plan.nodes] == list(range(13))
    assert [e.edge_id for e in plan.edges] == list(range(21))
    assert [e.edge_name for e in plan.edges][:2] == ["edge_0", "edge_1"]
    assert plan.nodes[0].name == "plan_start" and plan.nodes[0].node_type == NodeType.PLAN_START
    assert [n.name for n in plan.nodes[1:3]] == ["load-truck_start", "load-truck_end"]
    # drive-truck (nodes 7/8) needs the driver in the truck: board-truck's start (node 5) supports it.
    causes_of_drive = {plan.edges[e].source_ids[0]: plan.edges[e].edge_type for e in plan.nodes[7].edges_in}
    assert causes_of_drive == {5: EdgeType.CONDITION, 1: EdgeType.INTERFERENCE}
    start_end = [e for e in plan.edges if e.edge_type == EdgeType.START_END]
    assert next((e.source_ids, e.sink_ids, e.duration_lower_bound) for e in start_end) == ([1], [2], 0.001)


def test_turtlebot_causal_chain_and_durations(pddl_dir):
    text = (
        "0.000: (undock kenny wp0)  [2.000]\n2.010: (localise kenny)  [1.000]\n"
        "3.020: (goto_waypoint kenny wp0 wp1)  [1.000]\n"
    )
    plan = esterel_of(pddl_dir, "turtlebot", text)
    edges = {(e.source_ids[0], e.sink_ids[0]): e for e in plan.edges}
    assert edges[(1, 2)].duration_lower_bound == edges[(1, 2)].duration_upper_bound == 2.0
    assert (2, 3) in edges  # localise needs undocked, added at undock's end
    assert (4, 5) in edges  # goto needs localised, added at localise's end
    assert edges[(4, 5)].duration_upper_bound == sys.float_info.max


def test_timed_literal_bounds_a_condition(pddl_dir):
    now = 50 * SECOND
    til = fact("localised", ("v", "kenny"), negative=True, initial_time=now + 10 * SECOND)
    text = (
        "0.000: (undock kenny wp0)  [2.000]\n2.010: (localise kenny)  [1.000]\n"
        "3.020: (goto_waypoint kenny wp0 wp1)  [1.000]\n"
    )
    plan = esterel_of(pddl_dir, "turtlebot", text, timed_knowledge=[til], now=now, epsilon=0.5)
    deadline = [e for e in plan.edges if e.source_ids == [0] and e.sink_ids == [5]]
    assert deadline and deadline[0].duration_upper_bound == 9.5


def test_empty_plan_dot_is_rosplans():
    plan = build_esterel_plan([], lambda name: None)
    assert plan_graph_dot(plan) == (
        'digraph plan {\n0[ label="plan_start",style=filled,fillcolor=black,fontcolor=white];\n}\n'
    )


def test_dot_shows_dispatch_state_and_bounds(pddl_dir):
    plan = esterel_of(pddl_dir, "turtlebot", "0.000: (undock kenny wp0)  [2.000]\n")
    view = DispatchView(received={0}, dispatched={0}, active_edges={1})
    lines = plan_graph_dot(plan, view).split("\n")
    assert lines[2] == '1[ label="undock_start'
    assert lines[3] == '(kenny,wp0)",style=filled,fillcolor=darkolivegreen,fontcolor=white];'
    assert lines[5] == '(kenny,wp0)",style=filled,fillcolor=darkgoldenrod2];'
    assert '"0" -> "1" [ label="[0.001, inf]" , penwidth=2, color="black"]' in lines
    assert '"1" -> "2" [ label="[2, 2]" , penwidth=2, color="red"]' in lines
    typed = plan_graph_dot(plan, view, display_edge_type=True)
    assert '"1" -> "2" [ label="[2, 2]" , penwidth=2, color="red"]' in typed
    assert '"0" -> "1" [ label="[0.001, inf]" , penwidth=2, color="green"]' in typed
