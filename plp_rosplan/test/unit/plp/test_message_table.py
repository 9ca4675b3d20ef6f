"""Tables of messages by object name: reading, errors with their line, and the messages they make."""

import pytest
from geometry_msgs.msg import Point, Pose2D

from plp_rosplan.kb.table_messages import table_messages
from plp_rosplan.plp.message_table import TableError, read_table


def test_entries_take_the_table_type_or_their_own(tmp_path):
    path = tmp_path / "places.yaml"
    path.write_text(
        "# places\ntype: geometry_msgs/Pose2D\nmessages:\n"
        "  wp1: {x: 1.0, y: 0.5, theta: 0.0}\n"
        "  Dock:\n    type: geometry_msgs/Point\n    fields: {x: 2}\n"
    )
    table = read_table(path)
    assert [(e.name, e.type_name, e.line) for e in table.entries] == [
        ("wp1", "geometry_msgs/Pose2D", 4),
        ("Dock", "geometry_msgs/Point", 5),
    ]
    assert table.entry("dock").fields == {"x": 2}
    assert table_messages(table) == [("wp1", Pose2D(1.0, 0.5, 0.0)), ("Dock", Point(2.0, 0.0, 0.0))]


def test_json_is_a_table_too(tmp_path):
    path = tmp_path / "places.json"
    path.write_text('{"type": "geometry_msgs/Point",\n "messages": {"wp1": {"x": 1}}}')
    assert table_messages(read_table(path)) == [("wp1", Point(1.0, 0.0, 0.0))]


@pytest.mark.parametrize(
    "text, message",
    [
        ("messages:\n  wp1: {x: 1}\n", ":2: entry 'wp1' has no type"),
        (
            "type: geometry_msgs/Point\nmessages:\n  wp1: {x: 1}\n  WP1: {x: 2}\n",
            ":4: a second entry 'WP1' (the first is at line 3)",
        ),
        ("type: geometry_msgs/Point\nplaces:\n  wp1: {x: 1}\n", ":1: unknown key(s) places"),
        ("type: geometry_msgs/Point\nmessages:\n  wp1: [1, 2\n", ":4: not YAML or JSON"),
        ("type: geometry_msgs/Point\nmessages:\n  wp1: 3\n", ":3: entry 'wp1' must be a mapping"),
    ],
)
def test_a_bad_table_is_reported_with_its_line(tmp_path, text, message):
    path = tmp_path / "t.yaml"
    path.write_text(text)
    with pytest.raises(TableError) as raised:
        read_table(path)
    assert str(raised.value).startswith(str(path)) and message in str(raised.value)


@pytest.mark.parametrize(
    "entry, message",
    [
        ("{type: geometry_msgs/Pointt, fields: {x: 1}}", "geometry_msgs.msg has no message type Pointt"),
        ("{x: 1, z_: 2}", "entry 'wp1'"),
    ],
)
def test_a_bad_entry_names_the_entry_and_its_line(tmp_path, entry, message):
    path = tmp_path / "t.yaml"
    path.write_text(f"type: geometry_msgs/Point\nmessages:\n  wp1: {entry}\n")
    with pytest.raises(TableError) as raised:
        table_messages(read_table(path))
    assert f"{path}:3: " in str(raised.value) and message in str(raised.value)
