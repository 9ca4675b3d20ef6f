"""What the monitor listens to, from the glue: trigger topics and actions, services that cannot be
seen, stop messages, and parameters read from trigger and dispatch messages."""

from geometry_msgs.msg import Point
from std_msgs.msg import String

from plp_rosplan.monitor.watch import arguments, dispatched_arguments, is_stop, watch
from plp_rosplan.plp.library_loader import load_glue, load_plp

GLUE = """<plps:code_generator_glue xmlns:plps="PLP-schemas">
  <parameter_location><param name="spot" />
    <ROS_service name="/place" service_type="my_msgs/Place">
      <field_in_message field_name="where" part="request" />
    </ROS_service>
  </parameter_location>
  <parameter_location><param name="result" />
    <ROS_topic name="/place/result" message_type="std_msgs/String">
      <field_in_message field_name="data" /></ROS_topic>
  </parameter_location>
  <stop><ROS_topic name="/place/result" message_type="std_msgs/String">
    <field_value field_name="data" value="'abort'" /></ROS_topic></stop>
</plps:code_generator_glue>
"""


def test_topic_triggers_carry_the_execution_parameters(library):
    watched = watch(library.plps["toy_fetch"], library.glue_for("toy_fetch"))
    [trigger] = watched.seen_triggers
    assert trigger.channel.name == "/toy_fetch/cmd"
    assert not watched.seen_only_through_dispatcher
    values, problems = arguments(trigger.writings, String("cup"))
    assert ({p.name: v for p, v in values.items()}, problems) == ({"target": "cup"}, [])
    values, problems = arguments(trigger.writings, Point(1.0, 2.0, 3.0))
    assert values == {} and "target from /toy_fetch/cmd" in problems[0]
    subscribed = {c.name for c in watched.wiring.subscriptions}
    assert subscribed == {"/toy_fetch/load", "/toy_fetch/result"}


def test_an_explicit_trigger_without_parameters(library):
    watched = watch(library.plps["toy_guard"], library.glue_for("toy_guard"))
    assert [t.channel.name for t in watched.seen_triggers] == ["/toy_guard/start"]
    assert watched.triggered_parameters == frozenset()


def test_a_service_trigger_is_seen_only_through_the_dispatcher(library, plp_dir, tmp_path):
    glue_path = tmp_path / "toy_place_glue.xml"
    glue_path.write_text(GLUE)
    plp = load_plp(plp_dir / "toy_place.xml")
    watched = watch(plp, load_glue(glue_path, plp))
    assert watched.seen_only_through_dispatcher
    assert [t.channel.name for t in watched.unseen_triggers] == ["/place"]
    spot = plp.parameter("spot")
    assert dispatched_arguments(plp, {"s": "spot"}, {"s": "table", "x": "y"}) == {spot: "table"}
    stop = watched.stop
    assert is_stop(stop, stop.channel, String("abort"))
    assert not is_stop(stop, stop.channel, String("placed"))
    assert not is_stop(None, stop.channel, String("abort"))
