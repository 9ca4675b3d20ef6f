"""The expression grammar, AST, printer, name listing and bare-word rule."""

import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import pytest

from plp_rosplan.plp.expression_tree import (
    Absolute,
    Arithmetic,
    ArithmeticOperator,
    Boolean,
    Call,
    Compare,
    Comparison,
    Field,
    FieldPath,
    Index,
    Indexed,
    Logical,
    LogicalOperator,
    Name,
    Negate,
    Not,
    Null,
    Number,
    ParseError,
    Pi,
    Previous,
    String,
    bare_words_as_strings,
    format_expression,
    names_used,
)
from plp_rosplan.plp.expressions import (
    _expression_by_grammar,
    _lone_token,
    parse_expression,
    parse_field_path,
)

REFERENCE_EXPRESSIONS = [
    "(|gateway_location(gateway).angle|/angular_speed)+(gateway_location(gateway).distance/linear_speed)",
    "angular_speed-aspeed_offset",
    "angular_speed+aspeed_offset",
    "gateway_blocked ",
    "distance_to_target@pre",
    "energy_level - energy_consumed",
]

ROUND_TRIP = [
    *REFERENCE_EXPRESSIONS,
    "a - (b - c)",
    "(a - b) - c",
    "a / (b * c)",
    "-(-x)",
    "-x.y",
    "(a + b).x",
    "(a + b)@pre",
    "||a| - 1|",
    "x@pre.angle",
    "p(a, b).c[2]",
    "min(scan.ranges)",
    "max(1, 2.5, x)",
    "not a = b",
    "not (a and b)",
    "a or b and c",
    "(a or b) and c",
    "(a = b) = c",
    "x less_equal 3",
    "x greater_equal y",
    "x less 1 or x greater 2",
    "x != NULL",
    "TRUE",
    "false",
    "Null",
    "PI / 2",
    "'single'",
    '"esc\\"aped\\\\"',
    "0.1",
    "1e-05",
    ".5",
    "3 * -2",
    "sqrt(hypot(a, b))",
    "r[-1]",
    "a.b.c[1 + 2]@pre",
]


@pytest.mark.parametrize("text", ROUND_TRIP)
def test_parse_print_parse_gives_the_same_ast(text):
    ast = parse_expression(text)
    printed = format_expression(ast)
    assert parse_expression(printed) == ast
    assert format_expression(parse_expression(printed)) == printed


def test_reference_runtime_bound_parses_to_the_expected_tree():
    ast = parse_expression(REFERENCE_EXPRESSIONS[0])
    location = Indexed("gateway_location", (Name("gateway"),))
    assert ast == Arithmetic(
        ArithmeticOperator.ADD,
        Arithmetic(ArithmeticOperator.DIV, Absolute(Field(location, "angle")), Name("angular_speed")),
        Arithmetic(ArithmeticOperator.DIV, Field(location, "distance"), Name("linear_speed")),
    )


@pytest.mark.parametrize(
    "word, symbol, operator",
    [
        ("less", "<", Comparison.LT),
        ("less_equal", "<=", Comparison.LE),
        ("greater", ">", Comparison.GT),
        ("greater_equal", ">=", Comparison.GE),
        ("=", "=", Comparison.EQ),
        ("!=", "!=", Comparison.NE),
    ],
)
def test_operator_words_map_to_the_right_comparison(word, symbol, operator):
    assert Comparison.from_text(word) is operator
    ast = parse_expression(f"x {word} 1")
    assert ast == Compare(operator, Name("x"), Number(1))
    assert format_expression(ast) == f"x {symbol} 1"


def test_unknown_operator_word_is_refused():
    with pytest.raises(ParseError, match="unknown comparison operator 'lesser'"):
        Comparison.from_text("lesser")


def test_literals_and_keywords():
    assert parse_expression("TRUE") == Boolean(True)
    assert parse_expression("False") == Boolean(False)
    assert parse_expression("NULL") == Null()
    assert parse_expression("PI") == Pi()
    assert parse_expression("Pi") == Name("Pi")
    assert parse_expression("trueish") == Name("trueish")
    assert parse_expression("less_than") == Name("less_than")
    assert parse_expression("7") == Number(7) and isinstance(parse_expression("7").value, int)
    assert parse_expression("7.") == Number(7.0)
    assert parse_expression(r'"a\"b"') == String('a"b')


def test_calls_are_only_whitelisted_functions_everything_else_is_an_indexed_parameter():
    assert parse_expression("min(a, b)") == Call("min", (Name("a"), Name("b")))
    assert parse_expression("gateway_location(gateway)") == Indexed("gateway_location", (Name("gateway"),))
    assert parse_expression("system(x)") == Indexed("system", (Name("x"),))


def test_logic_and_not():
    assert parse_expression("a and not b or c") == Logical(
        LogicalOperator.OR, Logical(LogicalOperator.AND, Name("a"), Not(Name("b"))), Name("c")
    )
    assert parse_expression("-x@pre") == Negate(Previous(Name("x")))
    assert parse_expression("a[0]") == Index(Name("a"), Number(0))


@pytest.mark.parametrize(
    "text, message",
    [
        ("a +", "unexpected end of text at column 3"),
        ("a b", "unexpected 'b' at column 3"),
        ("1 = 2 = 3", "unexpected '=' at column 7"),
        ("((a)", "1 '(' never closed"),
        ("a)", "1 ')' too many"),
        ("x.1", "unexpected '1' at column 3"),
        ("a ++ b", "unexpected '+' at column 4"),
        ("  ", "empty expression"),
        ('__import__("os").system("touch /tmp/x")', "unexpected '(' at column 24"),
    ],
)
def test_syntax_errors_say_where(text, message):
    with pytest.raises(ParseError) as raised:
        parse_expression(text)
    assert message in str(raised.value)


def test_names_used_lists_each_name_once_in_order_without_functions_or_fields():
    ast = parse_expression("|gateway_location(gateway).angle| / speed + min(scan.ranges) + speed@pre")
    assert names_used(ast) == ("gateway_location", "gateway", "speed", "scan")
    assert names_used(parse_expression("PI * 2 + TRUE")) == ()


def test_bare_words_in_value_positions_become_strings_when_undeclared():
    declared = {"result", "other"}
    assert bare_words_as_strings(parse_expression("result = success"), declared) == Compare(
        Comparison.EQ, Name("result"), String("success")
    )
    assert bare_words_as_strings(parse_expression("result != other"), declared) == Compare(
        Comparison.NE, Name("result"), Name("other")
    )
    # left-hand sides and ordered comparisons keep their names, so that they are reported
    assert bare_words_as_strings(parse_expression("typo = 0"), declared) == Compare(
        Comparison.EQ, Name("typo"), Number(0)
    )
    assert bare_words_as_strings(parse_expression("result < limit"), declared) == Compare(
        Comparison.LT, Name("result"), Name("limit")
    )
    assert bare_words_as_strings(parse_expression("idle"), declared, is_value=True) == String("idle")
    assert bare_words_as_strings(parse_expression("a = b and not c = d"), declared) == Logical(
        LogicalOperator.AND,
        Compare(Comparison.EQ, Name("a"), String("b")),
        Not(Compare(Comparison.EQ, Name("c"), String("d"))),
    )


def test_field_paths():
    assert parse_field_path("pose.position.x") == FieldPath(("pose", "position", "x"))
    assert parse_field_path("status_list[0].status") == FieldPath(("status_list", 0, "status"))
    assert str(parse_field_path("a[0].b[-1]")) == "a[0].b[-1]"
    for bad in ("pose..x", "a[x]", "a.b(c)", "1a", ""):
        with pytest.raises(ParseError):
            parse_field_path(bad)


LONE_TOKENS = [
    "0",
    "1",
    "10",
    "007",
    "0.9",
    " 0.2 ",
    "1.",
    ".5",
    "1e5",
    "1E+5",
    "2.5e-3",
    ".5e2",
    "\t3\n",
    "123456789012345678901234567890",
    "battery",
    " clear_path ",
    "_x1",
    "abs",
    "min",
    "e5",
    "TRUE",
    "true",
    "False",
    "fAlSe",
    "NULL",
    "null",
    "PI",
    "truex",
    "nullable",
    "andy",
    "pie",
]
LEFT_TO_THE_GRAMMAR = [
    "and",
    "OR",
    "not",
    "pi",
    "Pi",
    "less",
    "greater_equal",
    "1 + 2",
    "-1",
    "x.y",
    "f(x)",
    "1 2",
    "1e",
    "'0.9'",
    "x@pre",
    "(1)",
]


@pytest.mark.parametrize("text", LONE_TOKENS)
def test_lone_numbers_and_words_skip_lark_and_give_the_grammars_node(text):
    assert _lone_token(text) is not None
    # repr, because Number(1) == Number(1.0)
    assert repr(parse_expression(text)) == repr(_expression_by_grammar(text))


@pytest.mark.parametrize("text", LEFT_TO_THE_GRAMMAR)
def test_reserved_words_and_anything_longer_go_through_lark(text):
    assert _lone_token(text) is None


def test_each_distinct_text_is_parsed_once_and_its_tree_shared():
    text = "(|gateway_location(gateway).angle|/angular_speed) + 0.5"
    first = parse_expression(text)
    assert parse_expression(text) is first
    assert parse_expression(f" {text}") == first  # another text, parsed on its own
    assert parse_field_path("pose.position.x") is parse_field_path("pose.position.x")


def test_shared_trees_cannot_be_changed():
    tree = parse_expression("speed * 2 + offset")
    with pytest.raises(dataclasses.FrozenInstanceError):
        tree.left = Name("other")
    assert format_expression(parse_expression("speed * 2 + offset")) == "speed * 2 + offset"


@pytest.mark.parametrize("text, message", [("((a)", "1 '(' never closed"), ("pose..x", "unexpected")])
def test_a_text_that_does_not_parse_fails_every_time_with_the_same_message(text, message):
    parse = parse_field_path if ".." in text else parse_expression
    messages = []
    for _ in range(2):
        with pytest.raises(ParseError) as raised:
            parse(text)
        messages.append(str(raised.value))
    assert messages[0] == messages[1]
    assert message in messages[0] and text in messages[0]


_PARSED_IN_A_FRESH_PROCESS = """
from plp_rosplan.plp.expressions import parse_expression
from plp_rosplan.plp.expression_tree import ParseError
for text in ["a + 2 * b", "not (x.y[3] >= 1e-3) or |d - e| < PI", "f(a, 'b c')@pre", "a +", "(a", "1 ==== 2"]:
    try:
        print(repr(parse_expression(text)))
    except ParseError as error:
        print("error:", error)
"""


def _parse_in_a_fresh_process(cache_home: Path) -> str:
    environment = {**os.environ, "XDG_CACHE_HOME": str(cache_home)}
    code = [sys.executable, "-c", _PARSED_IN_A_FRESH_PROCESS]
    done = subprocess.run(code, capture_output=True, text=True, check=True, env=environment)
    assert done.stderr == ""  # nothing about the cache reaches a node's log
    return done.stdout


def test_the_analysed_grammar_kept_for_the_next_process_parses_the_same(tmp_path):
    first = _parse_in_a_fresh_process(tmp_path)
    kept = list((tmp_path / "plp_rosplan").glob("expression_parser_*.pickle"))
    assert len(kept) == 1
    assert _parse_in_a_fresh_process(tmp_path) == first
    assert "error: unexpected end of text" in first and "Arithmetic(" in first
    kept[0].write_bytes(b"not what lark wrote\n")  # a damaged file is analysed again
    assert _parse_in_a_fresh_process(tmp_path) == first


def test_expressions_parse_without_a_cache_folder_to_write(tmp_path):
    not_a_folder = tmp_path / "file"
    not_a_folder.write_text("")
    assert "Arithmetic(" in _parse_in_a_fresh_process(not_a_folder)
