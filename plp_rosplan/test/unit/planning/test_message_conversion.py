"""Message conversions of the planning nodes (needs the generated ROSPlan messages: `source env.sh`)."""

import pytest

pytest.importorskip("rosplan_dispatch_msgs.msg")

from plp_rosplan.kb.convert import details_to_msg, operator_details_from_msg
from plp_rosplan.pddl.details import grounded, operator_details
from plp_rosplan.pddl.reader import read_domain, read_domain_file
from plp_rosplan.planning.nodes.message_conversion import action_of, dispatch_msg, esterel_msg, esterel_of
from plp_rosplan.plans.esterel import build_esterel_plan
from plp_rosplan.plans.plan_lines import bind_plan, read_plan_lines
from plp_rosplan.plans.plan_model import PlanAction


def test_constants_survive_the_domain_operator_message():
    domain = read_domain(
        """(define (domain d) (:requirements :typing) (:types p) (:constants home - p)
      (:predicates (at ?x - p) (link ?x ?y - p))
      (:action go :parameters (?to - p) :precondition (and (at home) (link home ?to))
        :effect (and (not (at home)) (at ?to))))""",
        "d.pddl",
    )
    details = operator_details_from_msg(details_to_msg(operator_details(domain, "go")))
    ground = grounded(details, {"to": "wp1"})
    assert [r.typed_parameters for r in ground.at_start_simple_condition] == [
        (("home", "home"),),
        (("home", "home"), ("to", "wp1")),
    ]
    assert [r.typed_parameters for r in ground.at_start_del_effects] == [(("home", "home"),)]


def test_action_and_esterel_round_trip(pddl_dir):
    action = PlanAction(4, "goto_waypoint", (("v", "kenny"), ("from", "wp0"), ("to", "wp1")), 1.0, 2.5)
    assert action_of(dispatch_msg(action)) == action
    domain = read_domain_file(str(pddl_dir / "turtlebot" / "domain.pddl"))
    details = {a.name: operator_details(domain, a.name) for a in domain.actions}
    actions = bind_plan(
        read_plan_lines("0.000: (undock kenny wp0)  [2.000]\n2.010: (localise kenny)  [1.000]\n"),
        lambda name: [k for k, _ in details[name].formula.typed_parameters],
    )
    plan = build_esterel_plan(actions, details.__getitem__)
    back = esterel_of(esterel_msg(plan))
    assert [(n.node_id, n.name, n.edges_in, n.edges_out) for n in back.nodes] == [
        (n.node_id, n.name, n.edges_in, n.edges_out) for n in plan.nodes
    ]
    assert back.nodes[0].action is None and back.nodes[3].action.name == "localise"
    assert [(e.source_ids, e.sink_ids, e.duration_lower_bound) for e in back.edges] == [
        (e.source_ids, e.sink_ids, e.duration_lower_bound) for e in plan.edges
    ]


def test_malformed_esterel_plan_is_refused():
    message = esterel_msg(build_esterel_plan([], lambda name: None))
    message.nodes[0].node_id = 3
    with pytest.raises(ValueError, match="node 0 has node_id 3"):
        esterel_of(message)
