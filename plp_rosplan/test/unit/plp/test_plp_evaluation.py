"""The interpreter: values, environments, functions, fields, conditions, and that it cannot run code."""

import math
import os
from collections import namedtuple
from dataclasses import dataclass

import pytest

from plp_rosplan.plp.conditions import (
    AndCondition,
    ExistsCondition,
    ForallCondition,
    FormulaCondition,
    NotCondition,
    OrCondition,
    PredicateCondition,
    QuantifiedVariable,
    Range,
    RangeCondition,
    evaluate_condition,
    format_condition,
)
from plp_rosplan.plp.evaluation import (
    FUNCTIONS,
    Environment,
    EvaluationError,
    UnboundName,
    constant_number,
    evaluate,
    get_field,
    read_path,
    set_field,
    write_path,
)
from plp_rosplan.plp.expression_tree import FUNCTION_NAMES, Call, Comparison, Name, Number, Unparsed
from plp_rosplan.plp.expressions import parse_expression, parse_field_path


class Point:
    """Like a genpy message: data fields are in __slots__."""

    __slots__ = ("x", "y")
    _type = "geometry_msgs/Point"

    def __init__(self, x, y):
        self.x, self.y = x, y

    def norm(self):
        return math.hypot(self.x, self.y)


class Pose:
    __slots__ = ("angle", "hook", "position")

    def __init__(self, position, angle, hook=None):
        self.position, self.angle, self.hook = position, angle, hook


@dataclass
class Scan:
    ranges: list


def value(text, **values):
    return evaluate(parse_expression(text), Environment(values))


def test_arithmetic_comparison_and_logic():
    assert value("1 + 2 * 3 - 4 / 2") == 5
    assert value("|a - 5|", a=2) == 3
    assert value("PI / 2") == pytest.approx(math.pi / 2)
    assert value("x less_equal 3 and not y", x=3, y=False) is True
    assert value("x greater_equal 4 or y", x=3, y=True) is True
    with pytest.raises(UnboundName):  # without the loader's bare-word rule, `success` is a name
        value("result = success", result="success")
    assert value('result = "success"', result="success") is True
    assert value("x = NULL", x=None) is True
    assert value("flag = TRUE", flag=True) is True
    assert value("-x", x=2.5) == -2.5


def test_indexed_parameters_fields_and_pre():
    pose = Pose(Point(3.0, 4.0), -0.5)
    env = Environment(
        {"gateway_location": {"door1": pose}, "gateway": "door1", "link": {("a", "b"): 7}, "distance": 2.0},
        at_start=Environment({"distance": 5.0}),
    )
    assert evaluate(parse_expression("|gateway_location(gateway).angle|"), env) == 0.5
    assert evaluate(parse_expression("gateway_location(gateway).position.x"), env) == 3.0
    assert evaluate(parse_expression('link("a", "b")'), env) == 7
    assert evaluate(parse_expression("distance < distance@pre"), env) is True
    with pytest.raises(UnboundName, match=r"'gateway_location\(door2\)' has no value"):
        evaluate(parse_expression('gateway_location("door2")'), env)
    with pytest.raises(EvaluationError, match="needs the values at module start"):
        value("distance@pre", distance=1)


def test_unbound_names_are_reported_by_name():
    with pytest.raises(UnboundName) as raised:
        value("speed + 1")
    assert raised.value.name == "speed"


@pytest.mark.parametrize(
    "text, expected",
    [
        ("min(scan.ranges)", 0.5),
        ("max(scan.ranges)", 3.0),
        ("sum(scan.ranges)", 5.5),
        ("len(scan.ranges)", 3),
        ("min(2, 1, 3)", 1),
        ("sqrt(16)", 4.0),
        ("hypot(3, 4)", 5.0),
        ("abs(-2)", 2),
        ("floor(2.7)", 2),
        ("ceil(2.1)", 3),
        ("atan2(0, 1)", 0.0),
        ("sin(0) + cos(0)", 1.0),
        ("scan.ranges[-1]", 2.0),
    ],
)
def test_whitelisted_functions(text, expected):
    assert value(text, scan=Scan([0.5, 3.0, 2.0])) == pytest.approx(expected)


def test_the_function_table_is_exactly_the_grammar_whitelist():
    assert set(FUNCTIONS) == FUNCTION_NAMES


@pytest.mark.parametrize(
    "text, message",
    [
        ("1 / 0", "division by zero"),
        ("sqrt(-1)", "sqrt()"),
        ("min(scan.ranges)", "min() of no values"),
        ('1 + "a"', "needs a number"),
        ('"a" < 1', "cannot order"),
        ("atan2(1)", "takes 2 argument"),
        ("1 and TRUE", "is not TRUE or FALSE"),
        ("scan.ranges[5]", "out of range"),
    ],
)
def test_evaluation_errors_are_evaluation_errors(text, message):
    with pytest.raises(EvaluationError, match=message.replace("(", r"\(").replace(")", r"\)")):
        value(text, scan=Scan([]))


def test_unknown_function_in_a_hand_built_ast_is_refused():
    with pytest.raises(EvaluationError, match="unknown function 'eval'"):
        evaluate(Call("eval", (Number(1),)), Environment())


def test_unparsed_text_is_never_evaluated():
    with pytest.raises(EvaluationError, match="cannot be evaluated"):
        evaluate(Unparsed("os.system('x')", "bad"), Environment())


def test_constant_number():
    assert constant_number(parse_expression("0.5 * 2")) == 1.0
    assert constant_number(parse_expression("p")) is None
    assert constant_number(parse_expression("TRUE")) is None


# ---------------------------------------------------------------- safety


@pytest.mark.parametrize(
    "text",
    [
        "__import__('os').system('touch /tmp/plp_pwned')",
        '__import__("os")',
        'eval("1")',
        "exec('import os')",
        "open('/etc/passwd')",
        "os.system('touch /tmp/plp_pwned')",
        "x.__class__",
        "x.__class__.__bases__",
        "x._type",
        "x.norm",
        "msg.hook",
        "d._secret",
        "f.__globals__",
        "x.__init__.__globals__",
        "scan.ranges.__len__",
        "mod.system",
    ],
)
def test_hostile_expressions_fail_safely(text, tmp_path):
    marker = "/tmp/plp_pwned"
    if os.path.exists(marker):
        os.remove(marker)
    env = Environment(
        {
            "x": Point(1, 2),
            "msg": Pose(Point(0, 0), 0, hook=print),
            "d": {"_secret": 1},
            "f": test_hostile_expressions_fail_safely,
            "scan": Scan([1.0]),
            "mod": os,
        }
    )
    try:
        ast = parse_expression(text)
    except ValueError:
        ast = None  # refused by the grammar
    if ast is not None:
        with pytest.raises(EvaluationError):
            evaluate(ast, env)
    assert not os.path.exists(marker)


def test_field_accessor_reads_only_declared_data_fields():
    Record = namedtuple("Record", "a b")
    assert get_field(Point(1, 2), "x") == 1
    assert get_field(Scan([1]), "ranges") == [1]
    assert get_field(Record(1, 2), "b") == 2
    assert get_field({"k": 3}, "k") == 3
    for obj, name in [
        (Point(1, 2), "_type"),
        (Point(1, 2), "norm"),
        (Point(1, 2), "z"),
        (Record(1, 2), "count"),
        ("text", "upper"),
        (os, "system"),
    ]:
        with pytest.raises(EvaluationError):
            get_field(obj, name)


def test_field_paths_read_and_write_messages():
    pose = Pose(Point(1.0, 2.0), 0.0)
    assert read_path(pose, parse_field_path("position.y")) == 2.0
    write_path(pose, parse_field_path("position.x"), 9.0)
    assert pose.position.x == 9.0
    scan = Scan([1.0, 2.0])
    write_path(scan, parse_field_path("ranges[1]"), 5.0)
    assert read_path(scan, parse_field_path("ranges[1]")) == 5.0
    with pytest.raises(EvaluationError, match="not writable"):
        set_field(pose, "__class__", dict)
    with pytest.raises(EvaluationError, match="no field 'z'"):
        write_path(pose, parse_field_path("position.z"), 1)


# ---------------------------------------------------------------- conditions


class Facts:
    def __init__(self, facts, objects):
        self.facts, self.all_objects = facts, objects

    def holds(self, predicate, args):
        return (predicate, *args) in self.facts

    def objects(self, variable):
        return self.all_objects[variable.type]


def test_conditions_evaluate_over_facts_and_values():
    world = Facts(
        {("at", "kitchen"), ("door_of", "d1", "kitchen"), ("open", "d1")},
        {"area": ["kitchen", "hall"], "door": ["d1"]},
    )
    env = Environment({"here": "kitchen", "speed": 0.4, "limit": 0.5})
    a = QuantifiedVariable("a", "area")
    at_a = PredicateCondition("at", ("a",))
    slow = FormulaCondition("slow", Name("speed"), Comparison.LT, Name("limit"))
    in_range = RangeCondition("ok", Name("speed"), Range(Number(0), True, Name("limit"), False))
    assert evaluate_condition(PredicateCondition("at", ("here",)), env, world)
    assert evaluate_condition(PredicateCondition("open", ("d1",)), env, world)  # an object name
    assert evaluate_condition(ExistsCondition((a,), at_a), env, world)
    assert not evaluate_condition(ForallCondition((a,), at_a), env, world)
    assert evaluate_condition(AndCondition((slow, in_range)), env, world)
    assert evaluate_condition(OrCondition((NotCondition(slow), in_range)), env, world)
    assert not evaluate_condition(in_range, Environment({"speed": 0.5, "limit": 0.5}), world)
    assert (
        format_condition(ExistsCondition((a,), AndCondition((at_a, slow))))
        == "exists a - area: ((at(a)) and (speed < limit))"
    )


def test_a_bound_name_hides_the_outer_one_and_leaves_the_others_visible():
    outer = Environment({"a": 1, "b": 2}, at_start=Environment({"a": 0, "b": 0}))
    inner = outer.bind("a", 3)
    assert dict(inner.values) == {"a": 3, "b": 2} and len(inner.values) == 2
    assert evaluate(parse_expression("a + b"), inner) == 5
    assert evaluate(parse_expression("a@pre"), inner) == 3  # a quantified variable has one value
    assert dict(outer.bind("c", 4).bind("a", 5).values) == {"a": 5, "c": 4, "b": 2}
    assert dict(outer.values) == {"a": 1, "b": 2}
    with pytest.raises(UnboundName, match="'d' has no value"):
        inner.lookup("d")
