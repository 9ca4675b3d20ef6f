"""Undoing a dispatcher's KB writes."""

from plp_rosplan.kb.items import ADD_KNOWLEDGE, REMOVE_KNOWLEDGE, fact
from plp_rosplan.plans.action_effects import FactUpdate
from plp_rosplan.plp_dispatcher.kb_writes import undo


def test_undo_restores_world_facts_but_not_a_consumed_observation():
    at_start = [
        FactUpdate(REMOVE_KNOWLEDGE, fact("kv_cup_pose", ("cup", "cup1"))),
        FactUpdate(REMOVE_KNOWLEDGE, fact("idle_grasp", ())),
        FactUpdate(ADD_KNOWLEDGE, fact("arm_busy", ())),
    ]
    assert [(kind, update.attribute_name) for kind, update in undo(at_start)] == [
        (REMOVE_KNOWLEDGE, "arm_busy"),
        (ADD_KNOWLEDGE, "idle_grasp"),
    ]
