import pytest
from geometry_msgs.msg import PoseStamped
from std_srvs.srv import TriggerResponse

from plp_rosplan.yaml_interfaces.action_config import (
    ConfigError,
    fill_message,
    message_matches,
    read_actions,
    substitute,
)

PARAMS = {"/waypoints/wp1": [4.5, 1.0], "/frame": "map", "/names/kenny": "wp1"}


def rosparam(name):
    return PARAMS[name]


GOTO = {
    "name": "goto_waypoint",
    "interface_type": "actionlib",
    "default_actionlib_topic": "move_base",
    "default_actionlib_msg_type": "move_base_msgs/MoveBase",
    "default_actionlib_goal": {"target_pose.pose.position.x": "($rosparam /waypoints/($pddlparam to))[0]"},
}
PICK = {
    "name": "pick",
    "interface_type": "service",
    "default_service": "/pick",
    "default_service_type": "std_srvs/Trigger",
    "default_service_response": {"success": True},
    "pddl_parameters": ["p"],
    "parameter_values": [{"values": ["letter"], "service": "/pick_gently"}],
}


def test_substitution_keeps_types_takes_elements_and_nests():
    bindings = {"to": "wp1", "v": "kenny"}
    assert substitute("($rosparam /waypoints/($pddlparam to))[0]", bindings, rosparam) == 4.5
    assert substitute("($rosparam /waypoints/($pddlparam to))", bindings, rosparam) == [4.5, 1.0]
    assert (
        substitute("frame ($rosparam /frame) of ($pddlparam v)", bindings, rosparam) == "frame map of kenny"
    )
    assert (
        substitute("($rosparam /waypoints/($rosparam /names/($pddlparam v)))[1]", bindings, rosparam) == 1.0
    )
    assert substitute(3, bindings, rosparam) == 3
    assert substitute("__import__('os')", bindings, rosparam) == "__import__('os')"  # text, never run


@pytest.mark.parametrize(
    "text, message",
    [
        ("($pddlparam from)", "no parameter 'from'"),
        ("($rosparam /nowhere)", "no ROS parameter '/nowhere'"),
        ("($rosparam /waypoints/wp1)[7]", "has no element 7"),
        ("($rosparam /waypoints/wp1)[x]", r"\[N\]"),
        ("($pddlparam to", "no closing"),
        ("($eval 1)", "unknown substitution"),
    ],
)
def test_substitution_errors_say_what_is_wrong(text, message):
    with pytest.raises(ConfigError, match=message):
        substitute(text, {"to": "wp1"}, rosparam)


def test_targets_with_defaults_and_parameter_overrides():
    goto, pick = read_actions([GOTO, PICK])
    target = goto.target({"to": "wp1"})
    assert (target.kind, target.name, target.ros_type) == (
        "actionlib",
        "move_base",
        "move_base_msgs/MoveBase",
    )
    assert target.fill == GOTO["default_actionlib_goal"] and target.expect == {}
    assert pick.target({"p": "parcel7"}).name == "/pick"
    gentle = pick.target({"p": "letter"})
    assert (gentle.name, gentle.ros_type, gentle.expect) == (
        "/pick_gently",
        "std_srvs/Trigger",
        {"success": True},
    )


@pytest.mark.parametrize(
    "entry, message",
    [
        ({**GOTO, "interface_type": "fsm"}, r"~actions\[0\] \(goto_waypoint\): interface_type is 'fsm'"),
        ({**GOTO, "default_actionlib_msg_type": "MoveBase"}, "pkg/Name"),
        (
            {k: v for k, v in GOTO.items() if k != "default_actionlib_topic"},
            "'default_actionlib_topic' is missing",
        ),
        ({**PICK, "parameter_values": [{"values": ["a", "b"]}]}, "2 values for 1 pddl_parameters"),
        ({**GOTO, "default_actionlib_goal": {"pose..x": 1}}, "not a field path"),
        ({"interface_type": "service"}, "'name'"),
    ],
)
def test_config_errors_name_the_entry_and_field(entry, message):
    with pytest.raises(ConfigError, match=message):
        read_actions([entry])


def test_config_needs_a_list_and_unique_names():
    with pytest.raises(ConfigError, match="non-empty list"):
        read_actions(None)
    with pytest.raises(ConfigError, match="configured twice"):
        read_actions([GOTO, GOTO])


def test_fill_converts_to_the_field_types_and_matches_replies():
    goal = PoseStamped()
    fill_message(goal, {"header.frame_id": "map", "pose.position.x": "4.5", "pose.orientation.w": 1})
    assert (goal.header.frame_id, goal.pose.position.x, goal.pose.orientation.w) == ("map", 4.5, 1.0)
    with pytest.raises(ConfigError, match=r"pose\.nothing"):
        fill_message(goal, {"pose.nothing": 1})
    with pytest.raises(ConfigError, match="holds a float"):
        fill_message(goal, {"pose.position.y": "north"})
    assert message_matches(TriggerResponse(True, "ok"), {"success": True}) is None
    assert (
        message_matches(TriggerResponse(False, "no"), {"success": "true"})
        == "'success' is False, expected True"
    )
