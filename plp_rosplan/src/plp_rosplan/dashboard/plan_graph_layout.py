"""The plan dispatcher's DOT graph (``plan_graph``) read and laid out in layers, in pure Python, so that
the robot needs no graphviz and the page only draws boxes and lines.

The reader takes the DOT subset ROSPlan's dispatcher writes (``ID[ label="...",style=...];`` nodes and
``"A" -> "B" [ label="[lo, hi]" , ...]`` edges); anything else in the text is skipped, never an error,
because the text comes from the network.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

# DOT colours of ROSPlan's dispatcher: finished, dispatched, the plan's start node
_STATE_OF_FILL = {"darkolivegreen": "done", "darkgoldenrod2": "running", "black": "start"}
_QUOTED = r'"(?:[^"\\]|\\.)*"'
_NODE = re.compile(rf"^\s*(\w+|{_QUOTED})\s*\[(.*)\]\s*;?\s*$", re.S)
_EDGE = re.compile(rf"^\s*(\w+|{_QUOTED})\s*->\s*(\w+|{_QUOTED})\s*(?:\[(.*)\])?\s*;?\s*$", re.S)
_ATTRIBUTE = re.compile(rf"(\w+)\s*=\s*({_QUOTED}|[^,\s\]]+)")
MOST_NODES = 2000  # a bigger graph is cut to this many nodes: the page stays usable
LAYER_GAP, ROW_GAP = 190, 64


@dataclass(frozen=True)
class GraphNode:
    node_id: str
    label: str
    dot_state: str  # done, running, start or waiting, from the node's fill colour


@dataclass(frozen=True)
class GraphEdge:
    source: str
    sink: str
    label: str
    active: bool  # drawn red: the dispatcher is waiting on it


def _unquote(text: str) -> str:
    if len(text) >= 2 and text[0] == text[-1] == '"':
        return re.sub(r"\\(.)", lambda m: "\n" if m.group(1) == "n" else m.group(1), text[1:-1])
    return text


def _attributes(text: str | None) -> dict[str, str]:
    return {m.group(1): _unquote(m.group(2)) for m in _ATTRIBUTE.finditer(text or "")}


def _statements(dot: str) -> list[str]:
    """The statements of the graph body, split on newlines and semicolons outside quotes."""
    body = dot[dot.find("{") + 1 : dot.rfind("}")] if "{" in dot else dot
    statements, current, quoted, escaped = [], [], False, False
    for char in body:
        if quoted:
            current.append(char)
            if escaped:
                escaped = False
            elif char == "\\":
                escaped = True
            elif char == '"':
                quoted = False
            continue
        if char in "\n;":
            statements.append("".join(current))
            current = []
            continue
        if char == '"':
            quoted = True
        current.append(char)
    statements.append("".join(current))
    return [s for s in statements if s.strip()]


def parse_plan_graph(dot: str) -> tuple[list[GraphNode], list[GraphEdge]]:
    nodes: dict[str, GraphNode] = {}
    edges: list[GraphEdge] = []
    for statement in _statements(dot):
        edge_match = _EDGE.match(statement)
        if edge_match:
            attributes = _attributes(edge_match.group(3))
            source, sink = _unquote(edge_match.group(1)), _unquote(edge_match.group(2))
            edges.append(
                GraphEdge(source, sink, attributes.get("label", ""), attributes.get("color") == "red")
            )
            continue
        node_match = _NODE.match(statement)
        if node_match and len(nodes) < MOST_NODES:
            node_id = _unquote(node_match.group(1))
            if node_id in ("graph", "node", "edge"):
                continue
            attributes = _attributes(node_match.group(2))
            state = _STATE_OF_FILL.get(attributes.get("fillcolor", ""), "waiting")
            nodes[node_id] = GraphNode(node_id, attributes.get("label", node_id), state)
    for edge in edges:
        for end in (edge.source, edge.sink):
            if end not in nodes and len(nodes) < MOST_NODES:
                nodes[end] = GraphNode(end, end, "waiting")
    return list(nodes.values()), [e for e in edges if e.source in nodes and e.sink in nodes]


def layers(node_ids: list[str], edges: list[tuple[str, str]]) -> dict[str, int]:
    """Longest-path layering: each node one layer right of its furthest predecessor.  Edges closing a
    cycle (a malformed graph) are ignored, so every node gets a layer."""
    successors: dict[str, list[str]] = {n: [] for n in node_ids}
    for source, sink in edges:
        if source in successors and sink in successors and source != sink:
            successors[source].append(sink)
    order: list[str] = []
    mark: dict[str, int] = {}  # 1 on the stack, 2 finished
    back_edges: set[tuple[str, str]] = set()
    for root in node_ids:
        if root in mark:
            continue
        stack = [(root, iter(successors[root]))]
        mark[root] = 1
        while stack:
            node, children = stack[-1]
            child = next(children, None)
            if child is None:
                mark[node] = 2
                order.append(node)
                stack.pop()
            elif mark.get(child) == 1:
                back_edges.add((node, child))
            elif child not in mark:
                mark[child] = 1
                stack.append((child, iter(successors[child])))
    layer = {n: 0 for n in node_ids}
    for node in reversed(order):
        for child in successors[node]:
            if (node, child) not in back_edges:
                layer[child] = max(layer[child], layer[node] + 1)
    return layer


def layout(nodes: list[GraphNode], edges: list[GraphEdge]) -> dict[str, tuple[int, int]]:
    """(x, y) of each node: x by layer, y by rank in the layer, ranks ordered by the mean rank of the
    node's predecessors (one barycentre sweep keeps most edges short and uncrossed)."""
    ids = [n.node_id for n in nodes]
    layer = layers(ids, [(e.source, e.sink) for e in edges])
    predecessors: dict[str, list[str]] = {n: [] for n in ids}
    for edge in edges:
        if layer[edge.source] < layer[edge.sink]:
            predecessors[edge.sink].append(edge.source)
    by_layer: dict[int, list[str]] = {}
    for node_id in ids:
        by_layer.setdefault(layer[node_id], []).append(node_id)
    rank: dict[str, float] = {}
    for index in sorted(by_layer):
        members = by_layer[index]
        weights = {}
        for position, node_id in enumerate(members):
            before = [rank[p] for p in predecessors[node_id] if p in rank]
            weights[node_id] = sum(before) / len(before) if before else float(position)
        members.sort(key=weights.__getitem__)
        for position, node_id in enumerate(members):
            rank[node_id] = position
    return {n: (layer[n] * LAYER_GAP, int(rank[n]) * ROW_GAP) for n in ids}
