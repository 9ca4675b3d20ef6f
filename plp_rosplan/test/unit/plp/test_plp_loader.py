"""Loading PLP files: the reference examples, one PLP of each kind, original-schema documents, and
one broken file per kind of error."""

import shutil

import pytest
from lxml import etree

from plp_rosplan.plp.conditions import (
    AssignmentEffect,
    ConditionalEffect,
    ExistsCondition,
    ForallEffect,
    FormulaCondition,
    NotCondition,
    NotEffect,
    OrCondition,
    ParameterRef,
    PredicateCondition,
    PredicateEffect,
    QuantifiedVariable,
    RangeCondition,
)
from plp_rosplan.plp.diagnostics import DiagnosticSink, PLPError, Severity
from plp_rosplan.plp.expression_tree import Comparison, Name, Null, Number, String, Unparsed
from plp_rosplan.plp.library_loader import check_plp, load_library, load_plp, survey
from plp_rosplan.plp.model_builder import read_plp
from plp_rosplan.plp.plp_model import (
    AchievePLP,
    Concurrency,
    ConditionObservation,
    DetectPLP,
    Exponential,
    Gamma,
    MaintainPLP,
    Normal,
    ObservePLP,
    OtherDistribution,
    ParameterGroup,
    ParameterObservation,
    ResourceUse,
    TimeException,
    Uniform,
    ValueType,
)
from plp_rosplan.plp.validate_command import validate_paths
from plp_rosplan.plp.xmlio import SchemaMismatch, parse_root

ORIGINAL_SCHEMA = {
    "achieve_plp": "AchievePLP_schema.xsd",
    "observe_plp": "ObservePLP_schema.xsd",
    "maintain_plp": "MaintainPLP_schema.xsd",
    "detect_plp": "DetectPLP_schema.xsd",
}


def warnings_of(diagnostics):
    return [(d.line, d.message) for d in diagnostics if d.severity is Severity.WARNING]


# ---------------------------------------------------------------- the reference examples


def test_reference_walk_through_gateway_loads_and_warns_about_undeclared_names(reference):
    path = reference / "plp-examples" / "walk_through_gateway.xml"
    plp, diagnostics = check_plp(path)
    assert isinstance(plp, AchievePLP)
    assert not [d for d in diagnostics if d.is_error]
    undeclared = [
        (line, message.split("'")[1])
        for line, message in warnings_of(diagnostics)
        if "declared nowhere" in message
    ]
    assert undeclared == [
        (66, "begin_Aspeed"),
        (72, "begin_Lspeed"),
        (207, "begin_Aspeed"),
        (213, "begin_Lspeed"),
    ]
    unparsed = [line for line, message in warnings_of(diagnostics) if "not an expression" in message]
    assert unparsed == [166, 268]  # the upper bounds miss a closing parenthesis
    assert all(d.file == str(path) for d in diagnostics)


def test_reference_walk_through_gateway_model(reference):
    plp = load_plp(reference / "plp-examples" / "walk_through_gateway.xml")
    assert plp.name == "walk_through_gateway" and plp.version == 1.0
    assert plp.glue_file_location == "walk_through_gateway_glue.xml"
    assert [p.name for p in plp.execution_parameters] == ["areaA", "areaB", "gateway"]
    gateway_location = plp.input_parameters[0]
    assert gateway_location.ref == ParameterRef("gateway_location", ("gateway",))
    assert gateway_location.group is ParameterGroup.INPUT
    assert plp.input_parameters[1].read_frequency == 5.0
    assert plp.required_resources[0].status is ResourceUse.EXCLUSIVE
    assert plp.preconditions[1] == PredicateCondition("connected", ("areaA", "areaB", "gateway"))
    assert plp.preconditions[2] == FormulaCondition(
        "no_angular_speed", Name("begin_Aspeed"), Comparison.EQ, Number(0)
    )
    assert plp.concurrent_modules[0].concurrency_type is Concurrency.MUTEX
    effect = plp.side_effects[0]
    assert isinstance(effect, ForallEffect) and effect.variables[0].name == "gw"
    assert effect.body == AssignmentEffect(
        "losing_observed_locations", ParameterRef("gateway_location", ("gw",)), Null()
    )
    progress = plp.progress_measures[0]
    assert progress.frequency == 1.0 and isinstance(progress.condition, OrCondition)
    assert all(isinstance(c, RangeCondition) for c in progress.condition.operands)
    assert plp.achievement_goal == PredicateCondition("at", ("areaB",))
    assert plp.success_termination_conditions[0].right == String("success")
    assert [c.probability.value for c in plp.success_probability.conditional] == [Number(0.95), Number(0)]
    assert len(plp.failure_modes) == 2
    assert isinstance(plp.failure_modes[1].condition.operands[0], NotCondition)
    assert plp.failure_termination_conditions[0].right == String("failed")
    runtime = plp.runtime_given_success.unconditional
    assert isinstance(runtime, Uniform) and not isinstance(runtime.lower_bound, Unparsed)
    assert isinstance(runtime.upper_bound, Unparsed)
    assert plp.repeat is None


def test_reference_observe_gateway_loads_without_warnings(reference):
    plp, diagnostics = check_plp(reference / "plp-examples" / "observe_gateway.xml")
    assert isinstance(plp, ObservePLP) and diagnostics == []
    assert plp.observation_goal == ParameterObservation(ParameterRef("gateway_location", ("gateway",)))
    assert len(plp.failure_to_observe_probability.conditional) == 2
    correct = plp.correct_param_observation_probability.probability_given_observed_value
    assert correct.unconditional.value == Number(0.95)
    assert isinstance(plp.runtime_given_success.unconditional, Normal)


def test_validate_reference_folder_reports_warnings_with_file_and_line_and_no_error(reference):
    folder = reference / "plp-examples"
    diagnostics = validate_paths([folder])
    assert diagnostics and not [d for d in diagnostics if d.is_error]
    walk = folder / "walk_through_gateway.xml"
    assert (
        f"{walk}:66: warning: 'begin_Aspeed' is used but declared nowhere in "
        "walk_through_gateway (not a parameter, variable or constant)" in map(str, diagnostics)
    )
    strict = validate_paths([folder], strict=True)
    assert len(strict) == len(diagnostics) and all(d.is_error for d in strict)


# ---------------------------------------------------------------- documents of the original schemas


def original_documents(reference, fixtures):
    return sorted((reference / "plp-examples").glob("*gateway.xml")) + sorted(
        (fixtures / "compat").glob("*.xml")
    )


def test_every_compat_document_is_valid_for_the_original_schema_and_loads(reference, fixtures):
    documents = original_documents(reference, fixtures)
    assert len(documents) == 6
    for path in documents:
        root = etree.parse(str(path)).getroot()
        schema = etree.XMLSchema(
            etree.parse(str(reference / "plp-schemas" / ORIGINAL_SCHEMA[etree.QName(root).localname]))
        )
        assert schema.validate(root), f"{path}: {schema.error_log}"
        plp, diagnostics = check_plp(path)
        assert plp is not None, [str(d) for d in diagnostics]


def test_legacy_detect_namespace_and_empty_plp_load(fixtures):
    detect = load_plp(fixtures / "compat" / "legacy_detect.xml")
    assert isinstance(detect, DetectPLP) and detect.name == "detect_wall"
    assert detect.detection_goal.operator is Comparison.LT
    assert detect.success_prob_given_condition.unconditional.value == Number(0.99)
    idle, diagnostics = check_plp(fixtures / "compat" / "empty_achieve.xml")
    assert idle == AchievePLP(name="idle")
    assert warnings_of(diagnostics) == [
        (3, "achieve PLP idle has no achievement_goal; it cannot be planned with or monitored")
    ]


def test_original_maintain_and_observe_parameter_documents(fixtures):
    hold = load_plp(fixtures / "compat" / "maintain_original.xml")
    assert hold.initially_true is True and hold.time_until_true is None
    assert hold.success_termination_condition == TimeException(Number(30))
    assert hold.failure_termination_conditions == (TimeException(Number(45)),)
    assert hold.failure_modes[0].description == "arm drops under load"
    assert isinstance(hold.runtime_given_success.conditional[0].distribution, Exponential)
    assert hold.variables[1].possible_values == (String("idle"), String("holding"))
    assert hold.input_parameters[0].error_param == "joint_error"
    assert hold.required_resources[0].quantity == 2.0
    assert hold.required_resources[0].frequency == 50.0
    measure = load_plp(fixtures / "compat" / "observe_parameter_original.xml")
    correct = measure.correct_param_observation_probability
    assert correct.confidence_interval.lower_bound == -0.01
    assert correct.confidence_interval.upper_inclusive is False
    assert correct.confidence_level == 0.95 and measure.complete_mutex
    assert measure.runtime_given_success.unconditional == Gamma(Number(3), Number(0.5))


# ---------------------------------------------------------------- one PLP of each kind


def test_achieve_fixture(fixtures):
    plp = load_plp(fixtures / "good" / "navigate.xml")
    assert isinstance(plp, AchievePLP)
    assert [p.type for p in plp.execution_parameters] == ["area", "area"]
    assert plp.variables[0].type is ValueType.REAL
    assert plp.constants[0].value == Number(0.5)
    assert plp.concurrency_conditions[0].operator is Comparison.GT
    assert plp.progress_measures[0].condition.operator is Comparison.LE
    assert isinstance(plp.side_effects[0], NotEffect)
    assert plp.side_effects[1].variables[0].type == "area"
    assert plp.failure_modes[1].condition is None
    assert plp.runtime_given_failure.unconditional == Gamma(Number(2), Number(3))


def test_effects_nest_as_the_schema_allows(tmp_path):
    path = tmp_path / "close_doors.xml"
    path.write_text(
        '<plps:achieve_plp xmlns:plps="PLP-schemas" name="close_doors">\n'
        "  <side_effects>\n"
        '    <conditional_effect><predicate_condition name="alarm"/>\n'
        '      <forall_effect><param name="d" type="door"/>\n'
        '        <not_effect><predicate_effect name="open"><field value="d"/></predicate_effect>'
        "</not_effect>\n"
        "      </forall_effect>\n"
        "    </conditional_effect>\n"
        '    <forall_effect><param name="d"/><assignment_effect key_description="reset">'
        '<param name="count"/><expression value="0"/></assignment_effect></forall_effect>\n'
        "  </side_effects>\n"
        "</plps:achieve_plp>\n"
    )
    plp, _ = check_plp(path)
    door = QuantifiedVariable("d", "door")
    assert plp.side_effects == (
        ConditionalEffect(
            PredicateCondition("alarm"),
            ForallEffect((door,), NotEffect(PredicateEffect("open", ("d",)))),
        ),
        ForallEffect(
            (QuantifiedVariable("d"),),
            AssignmentEffect("reset", ParameterRef("count"), Number(0)),
        ),
    )
    assert [e.line for e in plp.side_effects] == [3, 8]


def test_reading_a_document_without_its_schema_check_names_what_it_lacks(tmp_path):
    path = tmp_path / "unchecked.xml"
    path.write_text(
        '<plps:achieve_plp xmlns:plps="PLP-schemas" name="unchecked">\n'
        "  <preconditions>\n"
        "    <predicate_condition/>\n"
        "  </preconditions>\n"
        "</plps:achieve_plp>\n"
    )
    sink = DiagnosticSink(path)
    document = parse_root(path, sink)
    assert document is not None and not sink.diagnostics
    with pytest.raises(SchemaMismatch, match="line 3: <predicate_condition> has no name, which the schema"):
        read_plp(document, sink)


def test_maintain_fixture(fixtures):
    plp = load_plp(fixtures / "good" / "keep_distance.xml")
    assert isinstance(plp, MaintainPLP) and plp.initially_true is False
    assert isinstance(plp.maintained_condition, RangeCondition)
    assert plp.maintained_condition.range.max_inclusive is False
    assert plp.time_until_true.unconditional == Exponential(Number(0.5))
    assert plp.runtime_given_success.unconditional == Gamma(Number(2), Number(10))
    assert isinstance(plp.failure_termination_conditions[1], TimeException)
    assert plp.general_failure_probability.unconditional.value == Number(0.15)


def test_observe_fixture(fixtures):
    plp = load_plp(fixtures / "good" / "observe_door.xml")
    assert isinstance(plp.observation_goal, ConditionObservation)
    assert plp.observation_goal.result_parameter_name == "door_state"
    assert isinstance(plp.preconditions[0], ExistsCondition)
    assert isinstance(plp.failure_to_observe_probability.conditional[1].condition, NotCondition)
    assert plp.correct_condition_observation_probability.unconditional.value == Number(0.9)
    assert plp.runtime_given_failure.unconditional == OtherDistribution("timeout after 5 s")


def test_detect_fixture(fixtures):
    plp = load_plp(fixtures / "good" / "detect_person.xml")
    assert isinstance(plp, DetectPLP) and plp.result_parameter_name == "detected_person"
    assert plp.detection_goal.variables[0].type == "person"
    assert plp.failure_termination_conditions[0].operator is Comparison.GE


def test_repeat_fixture(fixtures):
    plp = load_plp(fixtures / "good" / "plan_path.xml")
    assert plp.repeat is not None and plp.repeat.period == 2.0
    assert plp.output_parameters[0].fields == ("goal_area",)


def test_good_fixtures_validate_without_any_problem(fixtures):
    assert validate_paths([fixtures / "good"]) == []


# ---------------------------------------------------------------- broken files


BROKEN = [
    ("malformed.xml", "not well-formed XML: Opening and ending tag mismatch"),
    ("wrong_namespace.xml", "must be in namespace 'PLP-schemas'"),
    ("not_a_plp.xml", "root element <launch_plp> is not a PLP or glue file"),
    (
        "schema_violation.xml",
        "schema: Element 'formula_condition': The attribute 'key_description' is required",
    ),
    ("probability_range.xml", "probability 1.5 is outside [0, 1]"),
    (
        "probability_sum.xml",
        "P(success | clear = TRUE) 0.7 (line 22) + P(failure mode at line 26 | "
        "clear = TRUE) 0.5 (line 38) = 1.2 > 1",
    ),
    ("duplicate_name.xml", "'speed' is declared twice (first at line 6)"),
    ("bad_distribution.xml", "uniform distribution with lower_bound 10 above upper_bound 2"),
    ("bad_frequency.xml", "progress_measure frequency 0 must be positive"),
]


@pytest.mark.parametrize("name, message", BROKEN)
def test_each_broken_file_gives_one_precise_error(fixtures, line_of_marker, name, message):
    path = fixtures / "broken" / name
    plp, diagnostics = check_plp(path)
    errors = [d for d in diagnostics if d.is_error]
    assert plp is None
    assert len(errors) == 1, [str(e) for e in errors]
    assert errors[0].line == line_of_marker(path, "DEFECT")
    assert message in errors[0].message
    with pytest.raises(PLPError) as raised:
        load_plp(path)
    assert str(errors[0]) in str(raised.value)


def test_one_exception_lists_every_problem_of_a_file(tmp_path):
    broken = tmp_path / "two_problems.xml"
    broken.write_text("""<plps:achieve_plp name="two" xmlns:plps="PLP-schemas">
  <achievement_goal><predicate_condition name="done" /></achievement_goal>
  <success_probability><probability value="1.5" /></success_probability>
  <runtime_given_success>
    <distribution><normal><mean value="1" /><variance value="-2" /></normal></distribution>
  </runtime_given_success>
</plps:achieve_plp>""")
    with pytest.raises(PLPError) as raised:
        load_plp(broken)
    errors = [(d.line, d.message) for d in raised.value.diagnostics if d.is_error]
    assert errors == [
        (3, "probability 1.5 is outside [0, 1]"),
        (5, "normal distribution with negative variance -2"),
    ]


def test_warnings_only_file_loads_and_strict_makes_them_errors(fixtures, line_of_marker):
    path = fixtures / "broken" / "warnings.xml"
    plp, diagnostics = check_plp(path)
    assert plp is not None
    assert warnings_of(diagnostics) == [
        (
            line_of_marker(path, "UNDECLARED"),
            "'spede' is used but declared nowhere in warnings (not a parameter, variable or constant)",
        ),
        (line_of_marker(path, "NO-TYPE"), "formula 'no_type' has an <operator> without type; read as '='"),
        (
            line_of_marker(path, "UNPARSED"),
            '<mean value="(speed + 1"> is not an expression: '
            "unexpected end of text at column 10 (1 '(' never "
            "closed); what uses it is unusable",
        ),
    ]
    assert plp.preconditions[1].operator is Comparison.EQ
    strict = validate_paths([path], strict=True)
    assert strict and all(d.is_error for d in strict)


def test_duplicate_plp_names_in_a_library(fixtures, line_of_marker):
    folder = fixtures / "broken" / "duplicate_names"
    with pytest.raises(PLPError) as raised:
        load_library(folder)
    errors = [d for d in raised.value.diagnostics if d.is_error]
    assert len(errors) == 1 and errors[0].file.endswith("second.xml")
    assert errors[0].line == line_of_marker(folder / "second.xml", "DEFECT")
    assert "a second PLP named 'twin'" in errors[0].message


def test_missing_path_is_an_error(tmp_path):
    diagnostics = validate_paths([tmp_path / "nothing.xml"])
    assert [str(d) for d in diagnostics] == [f"{tmp_path / 'nothing.xml'}: error: no such file or folder"]


# ---------------------------------------------------------------- libraries and glue discovery


def test_library_of_the_good_fixtures(fixtures):
    library = load_library(fixtures / "good")
    assert sorted(library.plps) == ["detect_person", "keep_distance", "navigate", "observe_door", "plan_path"]
    assert sorted(library.glues) == sorted(library.plps)
    assert library.glue_for("navigate").source.name == "navigate_glue.xml"
    assert library.diagnostics == ()


def test_glue_found_by_name_when_glue_file_location_is_wrong(fixtures, tmp_path):
    for name in ("keep_distance.xml", "keep_distance_glue.xml"):
        shutil.copy(fixtures / "good" / name, tmp_path / name)
    plp_path = tmp_path / "keep_distance.xml"
    plp_path.write_text(
        plp_path.read_text().replace(
            'name="keep_distance"', 'name="keep_distance" glue_file_location="elsewhere.xml"'
        )
    )
    library, diagnostics = survey([tmp_path])
    assert "keep_distance" in library.glues
    assert [str(d) for d in diagnostics] == [
        f"{plp_path}:4: warning: glue_file_location 'elsewhere.xml' does not exist (looked for "
        f"{tmp_path / 'elsewhere.xml'})"
    ]


def test_plp_without_glue_is_reported_once(fixtures, tmp_path):
    shutil.copy(fixtures / "good" / "navigate.xml", tmp_path / "navigate.xml")
    diagnostics = validate_paths([tmp_path / "navigate.xml"])
    assert [d.message for d in diagnostics] == [
        "glue_file_location 'navigate_glue.xml' does not exist (looked for "
        f"{tmp_path / 'navigate_glue.xml'})",
        f"no glue file for navigate (looked for {tmp_path / 'navigate_glue.xml'}): its execution "
        "parameters (origin, destination) have no mapping",
    ]


def test_a_doctype_entity_is_an_error_not_a_crash(tmp_path):
    path = tmp_path / "entity.xml"
    path.write_text(
        '<?xml version="1.0"?>\n<!DOCTYPE x [<!ENTITY e "boom">]>\n'
        '<plps:detect_plp xmlns:plps="PLP-schemas" name="ent">&e;</plps:detect_plp>\n'
    )
    plp, diagnostics = check_plp(path)
    assert plp is None
    assert [(d.line, d.severity.value) for d in diagnostics] == [(3, "error")]
    assert "must not use DOCTYPE entities" in diagnostics[0].message
