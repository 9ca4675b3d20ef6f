"""Graphviz DOT of an Esterel plan and its dispatch state, as ROSPlan publishes on ``plan_graph``.

The text is ROSPlan's byte for byte (viewers and tests compare it), except that an action without
parameters is labelled ``name()`` where ROSPlan prints an unbalanced ``name(``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from plp_rosplan.plans.esterel import UNBOUNDED, EdgeType, EsterelPlan, NodeType

_DONE = '",style=filled,fillcolor=darkolivegreen,fontcolor=white];\n'
_GOING = '",style=filled,fillcolor=darkgoldenrod2];\n'
_IDLE = '"];\n'
_EDGE_TYPE_COLOURS = {EdgeType.CONDITION: "green", EdgeType.START_END: "red", EdgeType.INTERFERENCE: "blue"}


@dataclass
class DispatchView:
    """The part of a dispatch's state the graph shows (all empty before a dispatch)."""

    received: set[int] = field(default_factory=set)  # action ids with feedback "enabled"
    dispatched: set[int] = field(default_factory=set)
    completed: set[int] = field(default_factory=set)
    active_edges: set[int] = field(default_factory=set)


def _bound(value: float) -> str:
    return "inf" if value == UNBOUNDED else f"{value:g}"


def plan_graph_dot(
    plan: EsterelPlan, view: DispatchView = DispatchView(), display_edge_type: bool = False
) -> str:
    out = ["digraph plan {\n"]
    for node in plan.nodes:
        if node.node_type == NodeType.PLAN_START:
            out.append(
                f'{node.node_id}[ label="{node.name}",style=filled,fillcolor=black,fontcolor=white];\n'
            )
            continue
        action_id = node.plan_action.action_id
        label = f'{node.node_id}[ label="{node.name}\n(' + ",".join(node.plan_action.argument_values) + ")"
        finished = action_id in (view.received if node.node_type == NodeType.ACTION_START else view.completed)
        suffix = _DONE if finished else _GOING if action_id in view.dispatched else _IDLE
        out.append(label + suffix)
    for edge in plan.edges:
        if display_edge_type:
            colour = _EDGE_TYPE_COLOURS.get(edge.edge_type, "black")
        else:
            colour = "red" if edge.edge_id in view.active_edges else "black"
        for sink in edge.sink_ids:
            for source in edge.source_ids:
                out.append(
                    f'"{source}" -> "{sink}" [ label="[{_bound(edge.duration_lower_bound)}, '
                    f'{_bound(edge.duration_upper_bound)}]" , penwidth=2, color="{colour}"]\n'
                )
    out.append("}\n")
    return "".join(out)
