"""The per-PLP mapping that dispatchers use to write observations into the KB."""

import pytest
from compiler_support import REFERENCE

from plp_rosplan.compiler.compilation import compile_library
from plp_rosplan.compiler.mapping import action_mapping, mappings
from plp_rosplan.compiler.options import CompileOptions
from plp_rosplan.plp.library_loader import load_library
from plp_rosplan.plp.plp_model import PLPKind


@pytest.fixture(scope="module")
def gateway():
    return load_library(REFERENCE)


def test_parameters_in_action_order_with_dispatch_names_and_plp_names(gateway):
    walk = action_mapping("walk_through_gateway", gateway)
    assert walk.action_name == "walk_through_gateway" and walk.kind is PLPKind.ACHIEVE
    assert [(p.name, p.plp_name, p.type) for p in walk.parameters] == [
        ("areaa", "areaA", "object"),
        ("areab", "areaB", "object"),
        ("gateway", "gateway", "object"),
    ]
    assert walk.parameter("areaB").name == "areab" and walk.dispatcher_filled == ()
    assert walk.durative and walk.duration == 10 and walk.cost == 744


def test_observed_values_map_to_the_kv_fact_consumers_need(gateway):
    observe = action_mapping("observe_gateway", gateway)
    walk = action_mapping("walk_through_gateway", gateway)
    produced = observe.produces
    assert (produced.predicate, produced.args, produced.value, produced.fields) == (
        "kv_gateway_location",
        ("?gateway",),
        "gateway_location",
        ("gateway",),
    )
    assert produced.keys == ("gateway",)
    assert produced.ground_fields({"gateway": "door1"}) == ("kv_gateway_location", ("door1",))
    assert produced.ground({"areaa": "a", "areab": "b", "gateway": "door1"}) == (
        "kv_gateway_location",
        ("door1",),
    )
    assert [r.predicate for r in walk.requires] == ["kv_gateway_location"]


def test_grounding_names_a_missing_dispatch_parameter(gateway):
    produced = action_mapping("observe_gateway", gateway).produces
    with pytest.raises(ValueError, match="needs the action parameter 'gateway'"):
        produced.ground({"areaa": "a"})


def test_resources_and_locks_are_listed_only_for_temporal_domains(gateway):
    temporal = action_mapping("observe_gateway", gateway)
    classical = action_mapping("observe_gateway", gateway, CompileOptions(temporal=False))
    assert temporal.resources == ("free_robot_wheels",) and temporal.lock == "idle_observe_gateway"
    assert classical.resources == () and classical.lock is None and not classical.durative


def test_sensing_modules_give_the_sensed_literal(coffee):
    library = load_library(coffee)
    look = action_mapping("observe_cup", library)
    assert look.kind is PLPKind.OBSERVE
    assert [(s.predicate, s.args, s.keys, s.positive) for s in look.sensed] == [
        ("cup_at", ("?cup", "?room"), ("cup", "room"), True)
    ]
    assert look.sensed[0].ground({"cup": "cup1", "room": "kitchen"}) == ("cup_at", ("cup1", "kitchen"))
    assert look.produces.predicate == "kv_cup_pose"
    assert action_mapping("detect_person", library).sensed[0].predicate == "person_at"
    assert action_mapping("navigate", library).sensed == ()


def test_observed_execution_parameters_are_filled_by_the_dispatcher(tmp_path):
    (tmp_path / "grasp.xml").write_text(
        '<plps:achieve_plp xmlns:plps="PLP-schemas" name="grasp" version="1"><parameters>'
        '<execution_parameters><param name="cup"/><param name="cup_pose"><field value="cup"/>'
        "</param></execution_parameters></parameters></plps:achieve_plp>"
    )
    (tmp_path / "look.xml").write_text(
        '<plps:observe_plp xmlns:plps="PLP-schemas" name="look" version="1"><parameters>'
        '<execution_parameters><param name="cup"/></execution_parameters></parameters>'
        '<observation_goal_parameter><param name="cup_pose"><field value="cup"/></param>'
        "</observation_goal_parameter></plps:observe_plp>"
    )
    grasp = action_mapping("grasp", load_library(tmp_path))
    assert [p.plp_name for p in grasp.parameters] == ["cup"]
    assert grasp.dispatcher_filled == ("cup_pose",)
    assert grasp.requires[0].ground({"cup": "cup1"}) == ("kv_cup_pose", ("cup1",))


def test_every_plp_has_a_mapping_and_unknown_names_are_refused(coffee):
    library = load_library(coffee)
    assert sorted(mappings(compile_library(library))) == sorted(library.plps)
    with pytest.raises(ValueError, match="no PLP named 'fly'"):
        action_mapping("fly", library)
