"""Conversions between the planning core types and the ROSPlan messages."""

from __future__ import annotations

from diagnostic_msgs.msg import KeyValue
from rosplan_dispatch_msgs.msg import (
    ActionDispatch,
    CompletePlan,
    EsterelPlanEdge,
    EsterelPlanNode,
)
from rosplan_dispatch_msgs.msg import EsterelPlan as EsterelPlanMsg

from plp_rosplan.plans.esterel import EsterelEdge, EsterelNode, EsterelPlan, NodeType
from plp_rosplan.plans.plan_model import PlanAction


def dispatch_msg(action: PlanAction) -> ActionDispatch:
    return ActionDispatch(
        action_id=action.action_id,
        plan_id=action.plan_id,
        name=action.name,
        parameters=[KeyValue(key, value) for key, value in action.parameters],
        duration=action.duration,
        dispatch_time=action.dispatch_time,
    )


def action_of(msg: ActionDispatch) -> PlanAction:
    return PlanAction(
        msg.action_id,
        msg.name,
        tuple((kv.key, kv.value) for kv in msg.parameters),
        msg.duration,
        msg.dispatch_time,
        msg.plan_id,
    )


def complete_plan_msg(actions: list[PlanAction]) -> CompletePlan:
    return CompletePlan(plan=[dispatch_msg(action) for action in actions])


def esterel_msg(plan: EsterelPlan) -> EsterelPlanMsg:
    nodes = [
        EsterelPlanNode(
            node_type=n.node_type,
            node_id=n.node_id,
            name=n.name,
            action=dispatch_msg(n.action) if n.action else ActionDispatch(),
            edges_out=list(n.edges_out),
            edges_in=list(n.edges_in),
        )
        for n in plan.nodes
    ]
    edges = [
        EsterelPlanEdge(
            edge_type=e.edge_type,
            edge_id=e.edge_id,
            edge_name=e.edge_name,
            signal_type=e.signal_type,
            source_ids=list(e.source_ids),
            sink_ids=list(e.sink_ids),
            duration_lower_bound=e.duration_lower_bound,
            duration_upper_bound=e.duration_upper_bound,
        )
        for e in plan.edges
    ]
    return EsterelPlanMsg(nodes=nodes, edges=edges)


def esterel_of(msg: EsterelPlanMsg) -> EsterelPlan:
    """The core graph of a received plan; ids are checked so a malformed plan is refused clearly."""
    for index, node in enumerate(msg.nodes):
        if node.node_id != index:
            raise ValueError(f"EsterelPlan node {index} has node_id {node.node_id}: ids must be 0, 1, ...")
    for index, edge in enumerate(msg.edges):
        if edge.edge_id != index:
            raise ValueError(f"EsterelPlan edge {index} has edge_id {edge.edge_id}: ids must be 0, 1, ...")
        for node_id in list(edge.source_ids) + list(edge.sink_ids):
            if not 0 <= node_id < len(msg.nodes):
                raise ValueError(f"EsterelPlan edge {index} refers to node {node_id}, which does not exist")
    nodes = [
        EsterelNode(
            n.node_type,
            n.node_id,
            n.name,
            action_of(n.action) if n.node_type != NodeType.PLAN_START else None,
            list(n.edges_out),
            list(n.edges_in),
        )
        for n in msg.nodes
    ]
    edges = [
        EsterelEdge(
            e.edge_type,
            e.edge_id,
            e.edge_name,
            list(e.source_ids),
            list(e.sink_ids),
            e.duration_lower_bound,
            e.duration_upper_bound,
            e.signal_type,
        )
        for e in msg.edges
    ]
    return EsterelPlan(nodes, edges)
