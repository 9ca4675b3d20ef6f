"""ROSPlan's Esterel plan: a temporal partial order of action start/end nodes.

The construction follows the C++ ``PDDLEsterelPlanParser`` rule for rule, so the graph has the same
nodes, edges, ids and bounds (the amazon test plan gives 13 nodes and 21 edges): nodes are visited
in time order; each condition is linked to its latest achiever (or to a timed literal); nodes whose
effects clash with earlier nodes get interference edges; a node with neither hangs off plan_start.
"""

from __future__ import annotations

import struct
import sys
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

from plp_rosplan.kb.items import KnowledgeItem
from plp_rosplan.pddl.details import OperatorDetails, grounded
from plp_rosplan.plans.plan_model import PlanAction

UNBOUNDED = sys.float_info.max  # DBL_MAX, ROSPlan's "no upper bound"
_ZERO_BOUND = 0.001  # ROSPlan replaces a bound of exactly 0 by this

GroundAtom = tuple[str, tuple[str, ...]]


class NodeType:
    ACTION_START = 0
    ACTION_END = 1
    PLAN_START = 2


class EdgeType:
    CONDITION = 0
    START_END = 1
    INTERFERENCE = 2


@dataclass
class EsterelNode:
    node_type: int
    node_id: int
    name: str
    action: PlanAction | None = None
    edges_out: list[int] = field(default_factory=list)
    edges_in: list[int] = field(default_factory=list)

    @property
    def plan_action(self) -> PlanAction:
        """The action of a start or end node (only the plan-start node has none)."""
        if self.action is None:
            raise ValueError(f"node {self.node_id} ({self.name}) has no action")
        return self.action


@dataclass
class EsterelEdge:
    edge_type: int
    edge_id: int
    edge_name: str
    source_ids: list[int]
    sink_ids: list[int]
    duration_lower_bound: float
    duration_upper_bound: float
    signal_type: int = 0


@dataclass
class EsterelPlan:
    nodes: list[EsterelNode] = field(default_factory=list)
    edges: list[EsterelEdge] = field(default_factory=list)

    def add_edge(self, edge_type: int, source: int, sink: int, lower: float, upper: float) -> None:
        lower = _ZERO_BOUND if lower == 0 else lower
        upper = _ZERO_BOUND if upper == 0 else upper
        for edge_id in self.nodes[source].edges_out:
            edge = self.edges[edge_id]
            if sink in edge.sink_ids:
                edge.duration_lower_bound = max(edge.duration_lower_bound, lower)
                edge.duration_upper_bound = min(edge.duration_upper_bound, upper)
                return
        edge_id = len(self.edges)
        self.edges.append(EsterelEdge(edge_type, edge_id, f"edge_{edge_id}", [source], [sink], lower, upper))
        self.nodes[source].edges_out.append(edge_id)
        self.nodes[sink].edges_in.append(edge_id)

    @property
    def actions(self) -> list[PlanAction]:
        return [node.plan_action for node in self.nodes if node.node_type == NodeType.ACTION_START]


def _atoms(refs: Iterable) -> tuple[GroundAtom, ...]:
    return tuple((ref.name, tuple(value for _, value in ref.typed_parameters)) for ref in refs)


@dataclass(frozen=True)
class GroundDetails:
    """One action's conditions and effects, ground, in ROSPlan's DomainOperator lists."""

    at_start_simple_condition: tuple[GroundAtom, ...] = ()
    over_all_simple_condition: tuple[GroundAtom, ...] = ()
    at_end_simple_condition: tuple[GroundAtom, ...] = ()
    at_start_neg_condition: tuple[GroundAtom, ...] = ()
    over_all_neg_condition: tuple[GroundAtom, ...] = ()
    at_end_neg_condition: tuple[GroundAtom, ...] = ()
    at_start_add_effects: tuple[GroundAtom, ...] = ()
    at_start_del_effects: tuple[GroundAtom, ...] = ()
    at_end_add_effects: tuple[GroundAtom, ...] = ()
    at_end_del_effects: tuple[GroundAtom, ...] = ()

    @classmethod
    def of(cls, details: OperatorDetails, bindings: dict[str, str]) -> GroundDetails:
        ground = grounded(details, bindings)
        return cls(**{name: _atoms(getattr(ground, name)) for name in cls.__dataclass_fields__})


@dataclass(frozen=True)
class _Condition:
    atom: GroundAtom
    positive: bool
    overall: bool


@dataclass(frozen=True)
class _Til:
    time: float
    atom: GroundAtom
    positive: bool


def _float32(value: float) -> float:
    """The C++ parser computes node times in ``float`` (ActionDispatch fields are float32)."""
    return struct.unpack("f", struct.pack("f", value))[0]


def build_esterel_plan(
    actions: Sequence[PlanAction],
    operator_details: Callable[[str], OperatorDetails],
    timed_knowledge: Sequence[KnowledgeItem] = (),
    now: int = 0,
    epsilon: float = 0.01,
) -> EsterelPlan:
    """The Esterel graph of ``actions``.

    ``operator_details(name)`` gives the operator's details; ``timed_knowledge`` are the KB's pending
    timed facts (``state/timed_knowledge``) and ``now`` the KB time, both in nanoseconds.
    """
    plan = EsterelPlan([EsterelNode(NodeType.PLAN_START, 0, "plan_start")])
    details: dict[int, GroundDetails] = {}
    times = {0: 0.0}
    for action in actions:
        start = EsterelNode(NodeType.ACTION_START, len(plan.nodes), f"{action.name}_start", action)
        end = EsterelNode(NodeType.ACTION_END, start.node_id + 1, f"{action.name}_end", action)
        plan.nodes += [start, end]
        ground_details = GroundDetails.of(operator_details(action.name), action.bindings)
        details[start.node_id] = details[end.node_id] = ground_details
        times[start.node_id] = _float32(action.dispatch_time)
        times[end.node_id] = _float32(_float32(action.dispatch_time) + _float32(action.duration))
    order = sorted(times, key=lambda node_id: times[node_id])  # stable: ties keep node-id order
    tils = sorted(
        (
            _Til(
                (item.initial_time - now) / 1e9,
                (item.attribute_name, tuple(value for _, value in item.values)),
                not item.is_negative,
            )
            for item in timed_knowledge
            if item.initial_time >= now
        ),
        key=lambda til: til.time,
    )
    for position, node_id in enumerate(order):
        if node_id == 0:
            continue
        node = plan.nodes[node_id]
        earlier = order[:position][::-1]  # latest first
        if node.node_type == NodeType.ACTION_END:
            plan.add_edge(
                EdgeType.START_END, node_id - 1, node_id, node.plan_action.duration, node.plan_action.duration
            )
        supported = _add_causal_edges(plan, node, earlier, details, times, tils, epsilon)
        interfered = _add_interference_edges(plan, node, earlier, details)
        if not supported and not interfered:
            plan.add_edge(EdgeType.CONDITION, 0, node_id, 0, UNBOUNDED)
    return plan


def _conditions(node: EsterelNode, details: GroundDetails) -> list[_Condition]:
    if node.node_type == NodeType.ACTION_START:
        return (
            [_Condition(a, True, False) for a in details.at_start_simple_condition]
            + [_Condition(a, True, True) for a in details.over_all_simple_condition]
            + [_Condition(a, False, False) for a in details.at_start_neg_condition]
            + [_Condition(a, False, True) for a in details.over_all_neg_condition]
        )
    return [_Condition(a, True, False) for a in details.at_end_simple_condition] + [
        _Condition(a, False, False) for a in details.at_end_neg_condition
    ]


def _effects(
    node: EsterelNode, details: GroundDetails
) -> tuple[tuple[GroundAtom, ...], tuple[GroundAtom, ...]]:
    """(adds, deletes) of the node's moment."""
    if node.node_type == NodeType.ACTION_START:
        return details.at_start_add_effects, details.at_start_del_effects
    return details.at_end_add_effects, details.at_end_del_effects


def _add_causal_edges(
    plan: EsterelPlan,
    node: EsterelNode,
    earlier: list[int],
    details: dict[int, GroundDetails],
    times: dict[int, float],
    tils: list[_Til],
    epsilon: float,
) -> bool:
    created = False
    node_time = times[node.node_id]
    for condition in _conditions(node, details[node.node_id]):
        for til in reversed(tils):
            if til.time > node_time and til.atom == condition.atom and til.positive != condition.positive:
                sink = node.node_id + 1 if condition.overall else node.node_id
                plan.add_edge(EdgeType.CONDITION, 0, sink, 0, til.time - epsilon)
        created |= _add_support_edge(plan, node, condition, earlier, details, times, tils)
    return created


def _add_support_edge(
    plan: EsterelPlan,
    node: EsterelNode,
    condition: _Condition,
    earlier: list[int],
    details: dict[int, GroundDetails],
    times: dict[int, float],
    tils: list[_Til],
) -> bool:
    """Links ``condition`` to its latest achiever before ``node``: a timed literal or a node's effect."""
    pending = [til for til in reversed(tils) if til.time <= times[node.node_id]]
    for predecessor in earlier:
        while pending and pending[0].time > times[predecessor]:
            til = pending.pop(0)
            if til.atom == condition.atom and til.positive == condition.positive:
                plan.add_edge(EdgeType.CONDITION, 0, node.node_id, til.time, UNBOUNDED)
                return True
        if predecessor == 0:
            continue
        adds, deletes = _effects(plan.nodes[predecessor], details[predecessor])
        if condition.atom in (adds if condition.positive else deletes):
            plan.add_edge(EdgeType.CONDITION, predecessor, node.node_id, 0, UNBOUNDED)
            return True
    return False


def _add_interference_edges(
    plan: EsterelPlan, node: EsterelNode, earlier: list[int], details: dict[int, GroundDetails]
) -> bool:
    adds, deletes = _effects(node, details[node.node_id])
    created = False
    for predecessor in earlier:
        if predecessor == 0:
            continue
        other = plan.nodes[predecessor]
        other_details = details[predecessor]
        if other.node_type == NodeType.ACTION_START:
            positive = other_details.at_start_simple_condition
            negative = other_details.at_start_neg_condition
        else:
            positive = other_details.at_end_simple_condition + other_details.over_all_simple_condition
            negative = other_details.at_end_neg_condition + other_details.over_all_neg_condition
        other_adds, other_deletes = _effects(other, other_details)
        if (
            _meets(deletes, positive)
            or _meets(adds, negative)
            or _meets(deletes, other_adds)
            or _meets(adds, other_deletes)
        ):
            plan.add_edge(EdgeType.INTERFERENCE, predecessor, node.node_id, 0, UNBOUNDED)
            created = True
    return created


def _meets(atoms: Sequence[GroundAtom], others: Sequence[GroundAtom]) -> bool:
    return any(atom in others for atom in atoms)
