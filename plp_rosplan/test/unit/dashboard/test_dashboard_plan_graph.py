"""The plan dispatcher's DOT read and laid out without graphviz."""

from __future__ import annotations

from plp_rosplan.dashboard.plan_graph_layout import (
    LAYER_GAP,
    MOST_NODES,
    GraphNode,
    layers,
    layout,
    parse_plan_graph,
)


def test_the_dispatchers_own_dot_is_read_with_labels_states_and_edges():
    dot = (
        'digraph plan {\n0[ label="plan_start",style=filled,fillcolor=black,fontcolor=white];\n'
        '1[ label="goto_start\n(kenny,wp0,wp1)",style=filled,fillcolor=darkolivegreen,fontcolor=white];\n'
        '2[ label="goto_end\n(kenny,wp0,wp1)",style=filled,fillcolor=darkgoldenrod2];\n'
        '3[ label="dock_start\n(kenny)"];\n'
        '"0" -> "1" [ label="[0.001, inf]" , penwidth=2, color="black"]\n'
        '"1" -> "2" [ label="[10, 10]" , penwidth=2, color="red"]\n'
        '"2" -> "3" [ label="[0.001, inf]" , penwidth=2, color="black"]\n}\n'
    )
    nodes, edges = parse_plan_graph(dot)
    assert nodes == [
        GraphNode("0", "plan_start", "start"),
        GraphNode("1", "goto_start\n(kenny,wp0,wp1)", "done"),
        GraphNode("2", "goto_end\n(kenny,wp0,wp1)", "running"),
        GraphNode("3", "dock_start\n(kenny)", "waiting"),
    ]
    assert [(e.source, e.sink, e.label, e.active) for e in edges] == [
        ("0", "1", "[0.001, inf]", False),
        ("1", "2", "[10, 10]", True),
        ("2", "3", "[0.001, inf]", False),
    ]
    places = layout(nodes, edges)
    assert [places[n][0] for n in "0123"] == [0, LAYER_GAP, 2 * LAYER_GAP, 3 * LAYER_GAP]


def test_a_concurrent_plan_lays_out_each_node_right_of_its_predecessors_and_none_on_another():
    edge = '"{}" -> "{}" [ label="[0.001, inf]" , penwidth=2, color="black"]\n'
    dot = (
        "digraph plan {\n"
        + "".join(f'{i}[ label="a{i}\n(r)"];\n' for i in range(7))
        + "".join(edge.format(a, b) for a, b in [(0, 1), (1, 2), (0, 3), (3, 4), (2, 5), (4, 5), (5, 6)])
        + "}\n"
    )
    nodes, edges = parse_plan_graph(dot)
    places = layout(nodes, edges)
    assert len(nodes) == 7 and len(edges) == 7
    for e in edges:
        assert places[e.source][0] < places[e.sink][0]
    assert len(set(places.values())) == len(nodes)


def test_a_cycle_or_garbage_from_the_network_still_gives_every_node_a_place():
    nodes, edges = parse_plan_graph('digraph { "a" -> "b"\n "b" -> "a"\n c[ label="x" ];\n junk ][ "\n}')
    assert {n.node_id for n in nodes} == {"a", "b", "c"}
    assert set(layout(nodes, edges)) == {"a", "b", "c"}
    assert parse_plan_graph("") == ([], [])


def test_a_huge_graph_is_cut():
    dot = "digraph {\n" + "".join(f'{i}[ label="n{i}"];\n' for i in range(MOST_NODES + 100)) + "}"
    nodes, _ = parse_plan_graph(dot)
    assert len(nodes) == MOST_NODES


def test_layers_follow_the_longest_path():
    assert layers(["a", "b", "c", "d"], [("a", "b"), ("b", "c"), ("a", "c"), ("d", "c")]) == {
        "a": 0,
        "b": 1,
        "c": 2,
        "d": 0,
    }
