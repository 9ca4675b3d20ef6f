import pytest
from std_msgs.msg import Bool, Float32, String

from plp_rosplan.yaml_interfaces.sensing_config import (
    SensedCache,
    SensingConfigError,
    compute,
    groundings,
    parse_operation,
    read_sources,
    sensed_values,
)

INSTANCES = {"waypoint": ["wp0", "wp1", "wp2"], "robot": ["kenny"]}


def test_topic_sources_in_dict_and_list_form():
    sources = read_sources(
        {
            "door_open": {
                "params": ["wp2"],
                "topic": "/door",
                "msg_type": "std_msgs/Bool",
                "operation": "msg.data",
            },
            "robot_at": [
                {"params": ["kenny", "*"], "topic": ["/a", "/b"], "msg_type": "std_msgs/String"},
                {"params": ["kenny", "_"], "topic": "/c", "msg_type": "std_msgs/String"},
            ],
        },
        None,
    )
    assert [(s.predicate, s.channels) for s in sources] == [
        ("door_open", ("/door",)),
        ("robot_at", ("/a", "/b")),
        ("robot_at", ("/c",)),
    ]
    assert groundings(sources[1], ["robot", "waypoint"], INSTANCES.__getitem__) == [
        ("kenny", "wp0"),
        ("kenny", "wp1"),
        ("kenny", "wp2"),
    ]


def test_operations_are_expressions_not_python():
    door = read_sources(
        {"d": {"topic": "/d", "msg_type": "std_msgs/Bool", "operation": "msg.data == True"}}, None
    )
    assert compute(door[0], Bool(True), []) is True
    level = read_sources(
        {"b": {"topic": "/b", "msg_type": "std_msgs/Float32", "operation": "msg.data * 100"}}, None
    )
    assert compute(level[0], Float32(0.5), []) == 50.0
    named = read_sources(
        {"n": {"topic": "/n", "msg_type": "std_msgs/String", "operation": "msg.data == 'a==b'"}}, None
    )
    assert compute(named[0], String("a==b"), []) is True
    with pytest.raises(SensingConfigError, match="operation '__import__"):
        parse_operation("__import__('os').system('true')")
    private = {"n": {"topic": "/n", "msg_type": "std_msgs/String", "operation": "msg._buff"}}
    with pytest.raises(SensingConfigError, match="operation failed"):
        compute(read_sources(private, None)[0], String("x"), [])


@pytest.mark.parametrize(
    "topics, services, message",
    [
        (None, None, "give ~topics or ~services"),
        ({"p": {"msg_type": "std_msgs/Bool"}}, None, "'topic' is missing"),
        ({"p": {"topic": "/p", "msg_type": "Bool"}}, None, "'msg_type' must be pkg/Name"),
        (
            None,
            {"p": {"service": "/s", "srv_type": "std_srvs/Trigger", "request": "TriggerRequest()"}},
            "req_p",
        ),
        ({"p": {"topic": "/p", "msg_type": "std_msgs/Bool", "params": "wp1"}}, None, "must be a list"),
    ],
)
def test_config_errors_name_the_predicate_and_field(topics, services, message):
    with pytest.raises(SensingConfigError, match=message):
        read_sources(topics, services)


def test_params_must_fit_the_predicate_and_the_kb():
    (source,) = read_sources(
        {"door_open": {"params": ["wp9"], "topic": "/d", "msg_type": "std_msgs/Bool"}}, None
    )
    with pytest.raises(SensingConfigError, match="'wp9' is not an instance of type waypoint"):
        groundings(source, ["waypoint"], INSTANCES.__getitem__)
    with pytest.raises(SensingConfigError, match="1 params for a predicate of 2 parameters"):
        groundings(source, ["robot", "waypoint"], INSTANCES.__getitem__)


def test_results_bool_number_and_pairs():
    (source,) = read_sources({"robot_at": {"topic": "/r", "msg_type": "std_msgs/String"}}, None)
    grounded = [("kenny", "wp0"), ("kenny", "wp1")]
    assert sensed_values(source, True, grounded) == {("kenny", "wp0"): True, ("kenny", "wp1"): True}
    assert sensed_values(source, 3, [("kenny",)]) == {("kenny",): 3.0}
    assert sensed_values(source, [("kenny:wp1", True), ("kenny:wp0", False)], grounded) == {
        ("kenny", "wp1"): True,
        ("kenny", "wp0"): False,
    }
    with pytest.raises(SensingConfigError, match="a result is a bool"):
        sensed_values(source, "yes", grounded)


def test_cache_sends_changes_once_and_everything_after_a_foreign_update():
    cache = SensedCache()
    cache.update("door_open", {("wp2",): True})
    cache.update("door_open", {("wp2",): True})
    assert cache.take_unsent() == [("door_open", ("wp2",), True)]
    cache.update("door_open", {("wp2",): True})
    assert cache.take_unsent() == []
    cache.update("door_open", {("wp2",): False})
    cache.resend_all()
    cache.update("level", {("kenny",): 0.5})
    assert cache.take_unsent() == [("door_open", ("wp2",), False), ("level", ("kenny",), 0.5)]
