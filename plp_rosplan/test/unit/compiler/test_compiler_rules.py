"""One test per translation rule, on PLPs built in code (temporal NFO unless said otherwise)."""

from compiler_support import action, compile_plps, execution, messages, parts

from plp_rosplan.pddl.writer import write_domain, write_problem
from plp_rosplan.plp.conditions import (
    AndCondition,
    AssignmentEffect,
    ConditionalEffect,
    ExistsCondition,
    ForallCondition,
    ForallEffect,
    FormulaCondition,
    NotCondition,
    NotEffect,
    OrCondition,
    ParameterRef,
    PredicateCondition,
    PredicateEffect,
    QuantifiedVariable,
    Range,
    RangeCondition,
)
from plp_rosplan.plp.expression_tree import (
    Arithmetic,
    ArithmeticOperator,
    Boolean,
    Comparison,
    Indexed,
    Name,
    Null,
    Number,
    String,
)
from plp_rosplan.plp.plp_model import (
    AchievePLP,
    Concurrency,
    ConcurrentModule,
    Constant,
    ObservePLP,
    Parameter,
    ParameterGroup,
    ParameterObservation,
    Probability,
    ProbabilityTable,
    Repeat,
    Resource,
    ResourceUse,
    Variable,
)

AT_A = PredicateCondition("at", ("a",))


def achieve(name="go", params=("a", "b"), pre=(), goal=PredicateCondition("at", ("b",)), **fields):
    return AchievePLP(
        name=name, execution_parameters=execution(*params), preconditions=pre, achievement_goal=goal, **fields
    )


def formula_condition(left, operator, right, key="check"):
    return FormulaCondition(key, left, operator, right, line=7)


# ---------------------------------------------------------------- parameters and names


def test_parameters_are_the_execution_parameters_in_order_with_their_types():
    plp = AchievePLP(
        name="Move_Base",
        execution_parameters=(
            Parameter("areaB", ParameterGroup.EXECUTION, type="Room"),
            Parameter("areaA", ParameterGroup.EXECUTION),
        ),
        input_parameters=(Parameter("scan", ParameterGroup.INPUT),),
    )
    compiled = compile_plps(plp)
    move = action(compiled, "move_base")
    assert [(p.name, p.type) for p in move.params] == [("?areab", "room"), ("?areaa", "object")]
    assert [t.name for t in compiled.domain.types] == ["room"]
    assert ":typing" in compiled.domain.requirements


def test_parameter_names_that_collide_in_lower_case_are_an_error():
    plp = AchievePLP(
        name="go",
        execution_parameters=(
            Parameter("area", ParameterGroup.EXECUTION),
            Parameter("AREA", ParameterGroup.EXECUTION),
        ),
    )
    compiled = compile_plps(plp)
    assert not compiled.ok
    assert any("'area' and 'AREA' are both '?area'" in m for m in messages(compiled))


def test_a_parameter_named_duration_is_renamed_in_durative_actions():
    compiled = compile_plps(achieve(params=("duration",), goal=PredicateCondition("done", ("duration",))))
    assert [p.name for p in action(compiled, "go").params] == ["?duration_"]
    assert "(at end (done ?duration_))" in parts(compiled, "go")[1]


def test_reserved_predicate_names_are_an_error():
    compiled = compile_plps(achieve(goal=PredicateCondition("kv_thing", ("a",))))
    assert not compiled.ok
    assert any("predicate name 'kv_thing' is reserved" in m for m in messages(compiled))


def test_one_predicate_with_two_arities_is_an_error():
    compiled = compile_plps(achieve(pre=(AT_A,), goal=PredicateCondition("at", ("a", "b"))))
    assert any("predicate 'at' takes 2 argument(s) here but 1" in m for m in messages(compiled))


# ---------------------------------------------------------------- predicate arguments


def test_predicate_arguments_name_parameters_constants_or_objects():
    plp = achieve(
        pre=(PredicateCondition("near", ("a", "home", "dock", "kitchen")),),
        constants=(Constant("home"), Constant("dock", value=String("Dock_1"))),
    )
    compiled = compile_plps(plp)
    assert "(at start (near ?a home dock_1 kitchen))" in parts(compiled, "go")[0]
    assert [c.name for c in compiled.domain.constants] == ["dock_1", "home", "kitchen"]
    assert any(
        "'kitchen' is declared nowhere in go; it is read as the object 'kitchen'" in m
        for m in messages(compiled)
    )


def test_a_fact_about_an_input_parameter_is_reported_not_planned():
    plp = achieve(
        pre=(PredicateCondition("seen", ("scan",)),),
        input_parameters=(Parameter("scan", ParameterGroup.INPUT),),
    )
    compiled = compile_plps(plp)
    assert not any("seen" in c for c in parts(compiled, "go")[0])
    assert any("'scan' is an input parameter, not an execution parameter" in m for m in messages(compiled))


# ---------------------------------------------------------------- formula conditions


def test_boolean_formulas_are_predicates():
    pre = (
        formula_condition(Name("door_open"), Comparison.EQ, Boolean(True)),
        formula_condition(Name("blocked"), Comparison.EQ, Boolean(False)),
        formula_condition(Name("lit"), Comparison.NE, Boolean(False)),
    )
    conditions = parts(compile_plps(achieve(pre=pre)), "go")[0]
    assert conditions[:3] == ["(at start (door_open))", "(at start (not (blocked)))", "(at start (lit))"]


def test_boolean_formulas_over_plp_variables_are_monitored_unless_an_effect_sets_them():
    pre = (formula_condition(Name("arm_moving"), Comparison.EQ, Boolean(False), "arm_still"),)
    variables = (Variable("arm_moving"),)
    alone = compile_plps(achieve(pre=pre, variables=variables))
    assert not any("arm_moving" in c for c in parts(alone, "go")[0])
    assert any(
        "'arm_moving = FALSE' (arm_still) is monitored at run time" in m and "a PLP variable" in m
        for m in messages(alone)
    )
    setter = achieve(
        name="stop_arm",
        goal=None,
        side_effects=(AssignmentEffect("halt", ParameterRef("arm_moving"), Boolean(False)),),
    )
    planned = compile_plps(achieve(pre=pre, variables=variables), setter)
    assert "(at start (not (arm_moving)))" in parts(planned, "go")[0]


def test_indexed_boolean_formula_takes_its_index_as_arguments():
    indexed = FormulaCondition("open", Indexed("door_open", (Name("a"),)), Comparison.EQ, Boolean(True))
    assert "(at start (door_open ?a))" in parts(compile_plps(achieve(pre=(indexed,))), "go")[0]


def observer(value="pose", index="a"):
    return ObservePLP(
        name="look",
        execution_parameters=execution(index),
        observation_goal=ParameterObservation(ParameterRef(value, (index,))),
    )


def test_null_formulas_test_the_known_value_facts():
    unknown = FormulaCondition("unknown", Indexed("pose", (Name("a"),)), Comparison.EQ, Null())
    known = FormulaCondition("known", Indexed("pose", (Name("b"),)), Comparison.NE, Null())
    conditions = parts(compile_plps(observer(), achieve(pre=(unknown, known))), "go")[0]
    assert "(at start (not (kv_pose ?a)))" in conditions
    assert "(at start (kv_pose ?b))" in conditions


def test_numeric_comparisons_over_fluents_become_numeric_conditions():
    pre = (
        formula_condition(Name("battery"), Comparison.GE, Number(20)),
        formula_condition(Name("battery"), Comparison.NE, Name("reserve")),
    )
    drain = AssignmentEffect(
        "drain", ParameterRef("battery"), Arithmetic(ArithmeticOperator.SUB, Name("battery"), Number(5))
    )
    compiled = compile_plps(
        achieve(pre=pre[:1], side_effects=(drain,), constants=(Constant("reserve", value=Number(3)),))
    )
    conditions, effects = parts(compiled, "go")
    assert "(at start (>= (battery) 20))" in conditions
    assert "(at end (assign (battery) (- (battery) 5)))" in effects
    assert [f.name for f in compiled.domain.functions] == ["total-cost", "battery"]
    assert ":numeric-fluents" in compiled.domain.requirements
    assert any("numeric fluent 'battery' has no value in the template" in m for m in messages(compiled))
    other = compile_plps(
        achieve(pre=pre[1:], side_effects=(drain,), constants=(Constant("reserve", value=Number(3)),))
    )
    assert "(at start (not (= (battery) 3)))" in parts(other, "go")[0]


def test_numeric_comparisons_over_anything_else_are_monitored_and_reported():
    pre = (formula_condition(Name("speed"), Comparison.EQ, Number(0), "stopped"),)
    compiled = compile_plps(achieve(pre=pre))
    assert parts(compiled, "go")[0][0] == "(at start (idle_go))"
    assert any(
        "'speed = 0' (stopped) is monitored at run time, not planned: 'speed' is not a numeric fluent" in m
        for m in messages(compiled)
    )


def test_numeric_fluents_can_be_switched_off_and_are_then_reported():
    pre = (formula_condition(Name("battery"), Comparison.GE, Number(20)),)
    drain = AssignmentEffect("drain", ParameterRef("battery"), Number(0), line=9)
    compiled = compile_plps(achieve(pre=pre, side_effects=(drain,)), numeric=False)
    assert compiled.domain.functions[1:] == []
    assert any("numeric fluents are switched off" in m for m in messages(compiled))
    assert any("(drain) is not planned" in m for m in messages(compiled))


def test_range_conditions_are_two_comparisons():
    drain = AssignmentEffect("drain", ParameterRef("level"), Number(0))
    inside = RangeCondition("ok", Name("level"), Range(Number(1), True, Number(9), False))
    compiled = compile_plps(achieve(pre=(inside,), side_effects=(drain,)))
    assert parts(compiled, "go")[0][:2] == ["(at start (>= (level) 1))", "(at start (< (level) 9))"]


# ---------------------------------------------------------------- logical structure


def test_not_and_or_forall_exists_keep_their_structure():
    x = QuantifiedVariable("x", "room")
    pre = (
        NotCondition(AT_A),
        OrCondition((AT_A, PredicateCondition("at", ("b",)))),
        ForallCondition((x,), NotCondition(PredicateCondition("blocked", ("x",)))),
        ExistsCondition(
            (x,), AndCondition((PredicateCondition("lit", ("x",)), PredicateCondition("at", ("x",))))
        ),
    )
    compiled = compile_plps(achieve(pre=pre))
    assert parts(compiled, "go")[0][:4] == [
        "(at start (not (at ?a)))",
        "(at start (or (at ?a) (at ?b)))",
        "(at start (forall (?x - room) (not (blocked ?x))))",
        "(at start (exists (?x - room) (and (lit ?x) (at ?x))))",
    ]
    requirements = compiled.domain.requirements
    for needed in (
        ":negative-preconditions",
        ":disjunctive-preconditions",
        ":universal-preconditions",
        ":existential-preconditions",
        ":typing",
    ):
        assert needed in requirements


def test_an_or_with_a_monitored_part_is_left_to_the_dispatcher_whole():
    speed = formula_condition(Name("speed"), Comparison.EQ, Number(0))
    compiled = compile_plps(achieve(pre=(OrCondition((AT_A, speed), line=4),)))
    assert not any("or" in c for c in parts(compiled, "go")[0])
    assert any("this OR is not planned because one of its parts is not" in m for m in messages(compiled))


def test_requirements_are_only_what_is_used():
    compiled = compile_plps(achieve(pre=(AT_A,)))
    assert compiled.domain.requirements == (":strips", ":durative-actions", ":action-costs")
    classical = compile_plps(achieve(pre=(AT_A,)), temporal=False)
    assert classical.domain.requirements == (":strips", ":action-costs")


# ---------------------------------------------------------------- effects and goals


def test_effects_at_end_and_forgetting_observed_values_at_start():
    gw = QuantifiedVariable("gw")
    side = (
        PredicateEffect("moved", ("a",)),
        NotEffect(PredicateEffect("at", ("a",))),
        AssignmentEffect("lit", ParameterRef("lights_on"), Boolean(True)),
        ForallEffect((gw,), AssignmentEffect("forget", ParameterRef("pose", ("gw",)), Null())),
    )
    compiled = compile_plps(achieve(side_effects=side), observer(index="g"))
    effects = parts(compiled, "go")[1]
    assert effects[1:7] == [
        "(forall (?gw) (at start (not (kv_pose ?gw))))",
        "(at end (idle_go))",
        "(at end (at ?b))",
        "(at end (moved ?a))",
        "(at end (not (at ?a)))",
        "(at end (lights_on))",
    ]
    assert ":conditional-effects" in compiled.domain.requirements


def test_forgetting_a_value_nobody_observes_is_reported():
    side = (AssignmentEffect("forget", ParameterRef("pose"), Null(), line=12),)
    compiled = compile_plps(achieve(side_effects=side))
    assert any(
        "'pose := NULL' (forget) is not planned: 'pose' is not a value any PLP observes" in m
        for m in messages(compiled)
    )


def test_conditional_effects_become_when_and_wrap_a_forall_from_inside():
    x = QuantifiedVariable("x")
    side = (
        ConditionalEffect(AT_A, PredicateEffect("happy", ("a",))),
        ConditionalEffect(AT_A, ForallEffect((x,), NotEffect(PredicateEffect("dirty", ("x",))))),
    )
    effects = parts(compile_plps(achieve(side_effects=side)), "go")[1]
    assert "(when (at end (at ?a)) (at end (happy ?a)))" in effects
    assert "(forall (?x) (when (at end (at ?a)) (at end (not (dirty ?x)))))" in effects


def test_goals_and_and_forall_and_assignments_become_effects():
    x = QuantifiedVariable("x", "door")
    goal = AndCondition(
        (
            PredicateCondition("at", ("b",)),
            NotCondition(PredicateCondition("at", ("a",))),
            ForallCondition((x,), PredicateCondition("closed", ("x",))),
            formula_condition(Name("level"), Comparison.EQ, Number(4)),
            formula_condition(Name("ready"), Comparison.NE, Boolean(False)),
        )
    )
    effects = parts(compile_plps(achieve(goal=goal)), "go")[1]
    assert effects[2:7] == [
        "(at end (at ?b))",
        "(at end (not (at ?a)))",
        "(forall (?x - door) (at end (closed ?x)))",
        "(at end (assign (level) 4))",
        "(at end (ready))",
    ]


def test_goals_that_choose_no_value_are_reported_not_crashing():
    goal = AndCondition(
        (
            PredicateCondition("at", ("b",)),
            OrCondition((AT_A, PredicateCondition("lit", ("a",))), line=5),
            formula_condition(Name("level"), Comparison.LT, Number(4)),
        )
    )
    compiled = compile_plps(achieve(goal=goal))
    assert [e for e in parts(compiled, "go")[1] if "at ?b" in e] == ["(at end (at ?b))"]
    found = messages(compiled)
    assert any("cannot be made an effect (it says that something holds without saying" in m for m in found)
    assert any("'level < 4' cannot be made an effect" in m for m in found)


# ---------------------------------------------------------------- achieve, temporal and classical


def test_achieve_preconditions_at_start_concurrency_over_all_goal_at_end():
    plp = achieve(pre=(AT_A,), concurrency_conditions=(PredicateCondition("lit", ("a",)),))
    compiled = compile_plps(plp)
    conditions, effects = parts(compiled, "go")
    assert conditions == ["(at start (at ?a))", "(at start (idle_go))", "(over all (lit ?a))"]
    assert effects == [
        "(at start (not (idle_go)))",
        "(at end (idle_go))",
        "(at end (at ?b))",
        "(at end (increase (total-cost) 0))",
    ]
    assert action(compiled, "go").durative


def test_classical_action_has_every_condition_as_precondition_and_no_locks():
    plp = achieve(
        pre=(AT_A,),
        concurrency_conditions=(PredicateCondition("lit", ("a",)),),
        required_resources=(Resource("arm", ResourceUse.EXCLUSIVE),),
    )
    compiled = compile_plps(plp, temporal=False)
    conditions, effects = parts(compiled, "go")
    assert conditions == ["(at ?a)", "(lit ?a)"]
    assert effects == ["(at ?b)", "(increase (total-cost) 0)"]
    assert not action(compiled, "go").durative
    assert compiled.template.facts == []


# ---------------------------------------------------------------- resources, mutexes, repeat


def test_exclusive_resources_are_taken_at_start_and_given_back_at_end():
    plp = achieve(
        required_resources=(
            Resource("robot_wheels", ResourceUse.EXCLUSIVE),
            Resource("wifi", ResourceUse.FREQUENCY, frequency=2, line=3),
        )
    )
    compiled = compile_plps(plp)
    conditions, effects = parts(compiled, "go")
    assert "(at start (free_robot_wheels))" in conditions
    assert "(at start (not (free_robot_wheels)))" in effects
    assert "(at end (free_robot_wheels))" in effects
    assert "(free_robot_wheels)" in write_problem(compiled.template)
    assert "(free_robot_wheels)" in write_domain(compiled.domain)
    assert any("resource 'wifi' is used by frequency" in m for m in messages(compiled))


def test_mutex_modules_wait_for_each_other_both_ways():
    first = achieve(name="observe", concurrent_modules=(ConcurrentModule("walk", Concurrency.MUTEX),))
    second = achieve(name="walk")
    third = achieve(name="talk", concurrent_modules=(ConcurrentModule("walk", Concurrency.PARALLEL),))
    compiled = compile_plps(first, second, third)
    assert "(at start (idle_walk))" in parts(compiled, "observe")[0]
    assert "(at start (idle_observe))" in parts(compiled, "walk")[0]
    assert not any("idle_walk" in c for c in parts(compiled, "talk")[0])


def test_complete_mutex_waits_for_every_other_module():
    alone = achieve(name="alone", complete_mutex=True)
    compiled = compile_plps(alone, achieve(name="a1"), achieve(name="a2"))
    assert {"(at start (idle_a1))", "(at start (idle_a2))"} <= set(parts(compiled, "alone")[0])
    assert "(at start (idle_alone))" in parts(compiled, "a1")[0]


def test_repeat_modules_are_locked_and_reported():
    compiled = compile_plps(achieve(repeat=Repeat(0.5, line=2)))
    assert "(at start (not (idle_go)))" in parts(compiled, "go")[1]
    assert any(
        "repeat module (period 0.5 s): planned as one run; the dispatcher keeps it" in m
        for m in messages(compiled)
    )


# ---------------------------------------------------------------- output


def test_template_has_locks_cost_and_an_empty_goal():
    compiled = compile_plps(achieve(required_resources=(Resource("arm", ResourceUse.EXCLUSIVE),)))
    assert write_problem(compiled.template) == (
        "(define (problem plp_domain_problem)\n  (:domain plp_domain)\n  (:init\n"
        "    (free_arm)\n    (idle_go)\n    (= (total-cost) 0)\n  )\n  (:goal (and))\n"
        "  (:metric minimize (total-cost))\n)\n"
    )


def test_output_does_not_depend_on_the_order_plps_are_given():
    plps = [achieve(name=n, pre=(PredicateCondition(f"p_{n}", ("a",)),)) for n in "zyxw"]
    forward = compile_plps(*plps)
    backward = compile_plps(*reversed(plps))
    assert write_domain(forward.domain) == write_domain(backward.domain)
    assert [a.name for a in forward.domain.actions] == ["w", "x", "y", "z"]


def test_empty_precondition_is_written_as_empty_parentheses():
    classical = compile_plps(achieve(), temporal=False)
    assert ":precondition ()" in write_domain(classical.domain)


def test_success_probability_makes_the_cost():
    plp = achieve(success_probability=ProbabilityTable(Probability(Number(0.5))))
    assert "(at end (increase (total-cost) 693))" in parts(compile_plps(plp), "go")[1]
