import pytest

from plp_rosplan.plans.plan_lines import (
    PlanTextError,
    atof,
    bind_plan,
    format_plan_line,
    read_plan_lines,
    read_planner_output,
)

AMAZON_KEYS = {
    "load-truck": ["item", "truck", "loc"],
    "unload-truck": ["item", "truck", "loc"],
    "board-truck": ["driver", "truck", "loc"],
    "get-out": ["driver", "truck", "loc"],
    "drive-truck": ["truck", "loc-from", "loc-to", "driver"],
    "walk": ["driver", "loc-from", "loc-to"],
}


def test_amazon_test_plan_gives_the_first_plan_only(pddl_dir):
    lines = read_plan_lines((pddl_dir / "amazon" / "test_plan.pddl").read_text())
    assert [line.name for line in lines] == [
        "load-truck",
        "walk",
        "board-truck",
        "drive-truck",
        "drive-truck",
        "unload-truck",
    ]
    assert [len(line.arguments) for line in lines] == [3, 3, 3, 4, 4, 3]
    assert [line.duration for line in lines] == [0.001] * 6
    assert [line.dispatch_time for line in lines] == [0, 0, 0.001, 0.002, 0.003, 0.004]


def test_bind_plan_pairs_arguments_with_operator_keys():
    lines = read_plan_lines("0.002: (drive-truck truck amazon london driver)  [0.001]\n")
    (action,) = bind_plan(lines, AMAZON_KEYS.get)
    assert action.action_id == 0
    assert action.parameters == (
        ("truck", "truck"),
        ("loc-from", "amazon"),
        ("loc-to", "london"),
        ("driver", "driver"),
    )
    assert (action.dispatch_time, action.duration) == (0.002, 0.001)


def test_action_ids_count_lines_from_zero():
    text = "0.000: (walk driver home amazon)  [0.001]\n0.001: (walk driver amazon home)  [0.001]\n"
    assert [a.action_id for a in bind_plan(read_plan_lines(text), AMAZON_KEYS.get)] == [0, 1]


def test_grammar_quirks():
    text = (
        "no brackets here: (x)\n"
        "1.5: (movetob ball)  [2.5]\n"
        "2: (noargs)  [1]\n"
        "3: (two  spaces)  [1]\n"
        "x\n"
        "4: (after short line)  [1]\n"
    )
    lines = read_plan_lines(text)
    assert [(line.name, line.arguments, line.dispatch_time, line.duration) for line in lines] == [
        ("movetob", ("ball",), 1.5, 2.5),
        ("noargs", (), 2.0, 1.0),
        ("two", ("", "spaces"), 3.0, 1.0),
    ]


def test_atof_reads_the_leading_number_only():
    assert atof(" 0.25abc") == 0.25
    assert atof("1e-3") == 0.001
    assert atof("abc") == 0.0


def test_unknown_operator_and_missing_arguments_are_errors():
    with pytest.raises(PlanTextError, match=r"plan line 1: 'fly' is not an operator"):
        bind_plan(read_plan_lines("0.0: (fly a)  [1]\n"), AMAZON_KEYS.get)
    with pytest.raises(PlanTextError, match=r"'walk' takes 3 arguments .* gives 1"):
        bind_plan(read_plan_lines("0.0: (walk driver)  [1]\n"), AMAZON_KEYS.get)


def test_format_plan_line_is_popf_style():
    assert format_plan_line(0, "movetob", ["ball"], 0.001) == "0.000: (movetob ball)  [0.001]\n"


def test_popf_output_keeps_the_last_plan_block(pddl_dir):
    output = read_planner_output((pddl_dir / "amazon" / "test_plan.pddl").read_text())
    assert output.solved
    assert output.plan.splitlines() == [
        "0.000: (load-truck mydvd truck amazon)  [0.001]",
        "0.000: (walk driver home amazon)  [0.001]",
        "0.001: (board-truck driver truck amazon)  [0.001]",
        "0.002: (drive-truck truck amazon london driver)  [0.001]",
        "0.003: (drive-truck truck london myhouse driver)  [0.001]",
        "0.004: (unload-truck mydvd truck myhouse)  [0.001]",
    ]
    assert output.plan.endswith("]\n")


def test_popf_output_without_solution_marker_is_unsolved():
    output = read_planner_output("Initial heuristic = 1\n;; Problem unsolvable!\n")
    assert not output.solved and output.plan == ""


def test_popf_empty_plan_is_solved_and_empty():
    assert read_planner_output("; Plan found with metric 0.000\n; Time 0.00\n") == read_planner_output(
        "; Plan found with metric 0.000\n; Time 0.00\n\n"
    )
    assert read_planner_output("; Plan found with metric 0.000\n; Time 0.00\n").plan == ""


def test_ff_output_is_converted_to_popf_lines():
    ff = (
        "ff: parsing domain file\n\nff: found legal plan as follows\n\n"
        "step    0: MOVETOB BALL\n        1: MOVETOA BALL ROOM\n     \n\ntime spent:    0.00 seconds\n"
    )
    output = read_planner_output(ff)
    assert output.solved
    assert output.plan == "0: (movetob ball)  [0.001]\n1: (movetoa ball room)  [0.001]\n"


def test_ff_empty_plan():
    output = read_planner_output("ff: goal can be simplified to TRUE. The empty plan solves it\n")
    assert output.solved and output.plan == ""
