"""The per-kind semantics: observe a parameter, observe a condition, detect, maintain."""

from compiler_support import action, compile_plps, execution, messages, parts

from plp_rosplan.plp.conditions import ParameterRef, PredicateCondition
from plp_rosplan.plp.plp_model import (
    AchievePLP,
    ConditionObservation,
    DetectPLP,
    MaintainPLP,
    ObservePLP,
    Parameter,
    ParameterGroup,
    ParameterObservation,
)

DOOR_OPEN = PredicateCondition("door_open", ("door",))


def observe_location() -> ObservePLP:
    return ObservePLP(
        name="observe_gateway",
        execution_parameters=execution("gateway"),
        observation_goal=ParameterObservation(ParameterRef("location", ("gateway",))),
    )


def walker(field: str = "gw", group: ParameterGroup = ParameterGroup.INPUT) -> AchievePLP:
    return AchievePLP(
        name="walk",
        execution_parameters=execution(field),
        input_parameters=(Parameter("location", group, (field,)),),
        achievement_goal=PredicateCondition("through", (field,)),
    )


def test_observing_a_parameter_makes_its_value_known():
    compiled = compile_plps(observe_location(), walker())
    assert "(at end (kv_location ?gateway))" in parts(compiled, "observe_gateway")[1]


def test_consumers_require_the_known_value_with_their_own_field_names():
    compiled = compile_plps(observe_location(), walker("gw"))
    assert "(at start (kv_location ?gw))" in parts(compiled, "walk")[0]


def test_observed_execution_parameters_are_required_known_and_not_action_parameters():
    observer = ObservePLP(name="find_target", observation_goal=ParameterObservation(ParameterRef("target")))
    user = AchievePLP(
        name="reach",
        execution_parameters=execution("robot", "target"),
        achievement_goal=PredicateCondition("moved", ("robot",)),
    )
    compiled = compile_plps(observer, user)
    assert "(at start (kv_target))" in parts(compiled, "reach")[0]
    assert [p.name for p in action(compiled, "reach").params] == ["?robot"]
    assert any(
        "execution parameter 'target' is observed by find_target: not an action parameter" in m
        for m in messages(compiled)
    )


def test_indexed_execution_parameters_are_values_not_action_parameters():
    user = AchievePLP(
        name="grasp",
        execution_parameters=(*execution("cup"), Parameter("cup_pose", ParameterGroup.EXECUTION, ("cup",))),
    )
    compiled = compile_plps(observe_location(), user)
    assert [p.name for p in action(compiled, "grasp").params] == ["?cup"]
    assert any("'cup_pose(cup)' is indexed, a value rather than an object" in m for m in messages(compiled))


def test_a_consumer_indexing_the_value_differently_is_reported():
    user = AchievePLP(name="walk", input_parameters=(Parameter("location", ParameterGroup.INPUT),))
    compiled = compile_plps(observe_location(), user)
    assert not any("kv_" in c for c in parts(compiled, "walk")[0])
    assert any(
        "'location' has 0 index field(s) but observe_gateway observe(s) it with 1" in m
        for m in messages(compiled)
    )


def sensing(kind: str):
    if kind == "observe":
        return ObservePLP(
            name="check_door",
            execution_parameters=execution("door"),
            observation_goal=ConditionObservation(DOOR_OPEN, "door_state"),
        )
    return DetectPLP(name="wait_door", execution_parameters=execution("door"), detection_goal=DOOR_OPEN)


def test_observing_a_condition_senses_it_and_does_not_make_it_true():
    compiled = compile_plps(sensing("observe"))
    effects = parts(compiled, "check_door")[1]
    assert "(at end (kv_door_state ?door))" in effects
    assert not any("door_open" in e for e in effects)
    assert compiled.schemas[0].sensed is not None


def test_detecting_senses_and_uses_its_own_name_without_a_result_parameter():
    compiled = compile_plps(sensing("detect"))
    effects = parts(compiled, "wait_door")[1]
    assert "(at end (kv_wait_door ?door))" in effects
    assert not any("door_open" in e for e in effects)


def test_the_result_of_a_sensing_module_is_a_value_its_consumers_need():
    user = AchievePLP(
        name="cross",
        execution_parameters=execution("door"),
        input_parameters=(Parameter("door_state", ParameterGroup.INPUT, ("door",)),),
        achievement_goal=PredicateCondition("crossed", ("door",)),
    )
    compiled = compile_plps(sensing("observe"), user)
    assert "(at start (kv_door_state ?door))" in parts(compiled, "cross")[0]


def maintain(initially_true: bool) -> MaintainPLP:
    return MaintainPLP(
        name="hold_door",
        execution_parameters=execution("door"),
        maintained_condition=DOOR_OPEN,
        initially_true=initially_true,
    )


def test_maintain_initially_false_holds_the_condition_while_it_runs():
    conditions, effects = parts(compile_plps(maintain(False)), "hold_door")
    assert "(over all (door_open ?door))" in conditions
    assert "(at start (door_open ?door))" not in conditions
    assert "(at start (door_open ?door))" in effects
    assert "(at end (not (door_open ?door)))" in effects


def test_maintain_initially_true_needs_the_condition_and_keeps_it():
    conditions, effects = parts(compile_plps(maintain(True)), "hold_door")
    assert conditions[0] == "(at start (door_open ?door))"
    assert "(over all (door_open ?door))" in conditions
    assert "(at start (door_open ?door))" in effects
    assert not any("not (door_open" in e for e in effects)


def test_classical_maintain_has_the_condition_as_its_effect():
    false_first = parts(compile_plps(maintain(False), temporal=False), "hold_door")
    true_first = parts(compile_plps(maintain(True), temporal=False), "hold_door")
    assert false_first == ([], ["(door_open ?door)", "(increase (total-cost) 0)"])
    assert true_first == (["(door_open ?door)"], ["(door_open ?door)", "(increase (total-cost) 0)"])


def test_every_kind_gives_an_action():
    compiled = compile_plps(
        observe_location(), walker(), sensing("observe"), sensing("detect"), maintain(True)
    )
    assert [a.name for a in compiled.domain.actions] == [
        "check_door",
        "hold_door",
        "observe_gateway",
        "wait_door",
        "walk",
    ]
    assert all(action(compiled, a.name).durative for a in compiled.domain.actions)
