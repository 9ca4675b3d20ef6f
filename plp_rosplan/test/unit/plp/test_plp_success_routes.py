"""An achieve PLP that no run can succeed by (the dispatcher's success rules) is a validate warning."""

from pathlib import Path

import pytest

from plp_rosplan import cli
from plp_rosplan.plp.glue import ANSWERING_KINDS
from plp_rosplan.plp.library_loader import survey
from plp_rosplan.runs.transports import TRANSPORTS

ROOT = Path(__file__).resolve().parents[3]
FIXTURES = ROOT / "test" / "fixtures"
NEVER = "can never succeed, so every run of it would time out"

SHIPPED = [
    ROOT / "plps",
    ROOT / "plps_fleet",
    FIXTURES / "reference" / "plp-examples",
    FIXTURES / "plp" / "good",
    FIXTURES / "plp" / "sources",
    FIXTURES / "go_to_point" / "plps",
    FIXTURES / "monitor" / "plps",
    *(FIXTURES / "dispatch" / name for name in ("answer_first", "fetch", "kinds", "places", "untyped")),
]

PLP = """<?xml version="1.0" encoding="utf-8"?>
<plps:achieve_plp name="wave" version="1.0" xmlns:plps="PLP-schemas">
  <parameters>
    <execution_parameters><param name="gesture" /></execution_parameters>
    <output_parameters><param name="waved" /></output_parameters>
  </parameters>
  <achievement_goal>
    <predicate_condition name="greeted" />
  </achievement_goal>
{terminations}</plps:achieve_plp>
"""
GLUE = """<?xml version="1.0" encoding="utf-8"?>
<plps:code_generator_glue xmlns:plps="PLP-schemas">
  <parameter_location>
    <param name="gesture" />
    <ROS_{kind} name="/wave" {type}><field_in_message field_name="{field}" /></ROS_{kind}>
  </parameter_location>
{extra}</plps:code_generator_glue>
"""
TOPIC = {"kind": "topic", "type": 'message_type="std_msgs/String"', "field": "data"}
SERVICE = {"kind": "service", "type": 'service_type="std_srvs/SetBool"', "field": "data"}
WAVED = """  <success_termination_condition>
    <formula_condition key_description="waved">
      <expression value="waved" /><operator type="=" /><expression value="TRUE" />
    </formula_condition>
  </success_termination_condition>
"""
WAVED_ON_TOPIC = """  <parameter_location>
    <param name="waved" />
    <ROS_topic name="/wave/done" message_type="std_msgs/Bool">
      <field_in_message field_name="data" />
    </ROS_topic>
  </parameter_location>
"""


def library(tmp_path, channel, terminations="", extra=""):
    (tmp_path / "wave.xml").write_text(PLP.format(terminations=terminations))
    (tmp_path / "wave_glue.xml").write_text(GLUE.format(extra=extra, **channel))
    return [(d.line, d.message) for d in survey([tmp_path])[1]]


def test_a_topic_command_whose_goal_only_the_action_writes_is_warned_about_at_the_glue(tmp_path):
    [(line, message)] = library(tmp_path, TOPIC)
    assert line == 2 and message.startswith(f"wave {NEVER}: it is started on a topic")
    assert "achievement goal (line 8)" in message
    assert 'add <done_when_sent settle_time="1"/> to this glue' in message


def test_a_termination_condition_on_a_value_nobody_reads_does_not_help(tmp_path):
    [(_, message)] = library(tmp_path, TOPIC, terminations=WAVED)
    assert NEVER in message


@pytest.mark.parametrize(
    "channel, terminations, extra",
    [
        (TOPIC, "", '  <done_when_sent settle_time="2" />\n'),
        (TOPIC, WAVED, WAVED_ON_TOPIC),
        (SERVICE, "", ""),  # its answer ends the run
    ],
    ids=["done_when_sent", "termination_read_from_a_topic", "service_answer"],
)
def test_each_way_the_dispatcher_can_end_with_success_silences_it(tmp_path, channel, terminations, extra):
    assert library(tmp_path, channel, terminations, extra) == []


def test_done_when_sent_beside_a_trigger_that_answers_is_an_error(tmp_path):
    [(line, message)] = library(tmp_path, SERVICE, extra="  <done_when_sent />\n")
    assert line == 7
    assert message.startswith("<done_when_sent> is for a module that answers nothing, but wave is started")


def test_a_negative_settle_time_is_refused_by_the_schema(tmp_path):
    [(line, message)] = library(tmp_path, TOPIC, extra='  <done_when_sent settle_time="-1" />\n')
    assert line == 7 and "settle_time" in message


@pytest.mark.parametrize("folder", SHIPPED, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_shipped_library_is_warned_about(folder):
    assert [str(d) for d in survey([folder])[1] if NEVER in d.message] == []


def test_the_answering_channel_kinds_are_those_whose_transport_answers():
    answering = {kind for kind, t in TRANSPORTS.items() if t.answer_part is not None}
    assert answering == ANSWERING_KINDS


def test_validate_ends_with_a_summary_line(capsys, tmp_path):
    assert cli.run(["validate", str(ROOT / "plps")]) == 0
    assert capsys.readouterr().out == f"{ROOT / 'plps'}: 10 PLPs, 10 glue files, 0 errors, 0 warnings\n"
    library(tmp_path, TOPIC)
    assert cli.run(["validate", str(tmp_path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert NEVER in lines[0] and lines[1:] == [f"{tmp_path}: 1 PLP, 1 glue file, 0 errors, 1 warning"]


def test_the_summary_follows_the_errors(capsys, tmp_path):
    library(tmp_path, SERVICE, extra="  <done_when_sent />\n")
    (tmp_path / "broken.xml").write_text(
        '<plps:achieve_plp name="broken" version="1.0" xmlns:plps="PLP-schemas"><bogus /></plps:achieve_plp>'
    )
    assert cli.run(["validate", str(tmp_path), "--strict"]) == 1
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 3 and all(": error: " in line for line in lines[:2])
    assert lines[2] == f"{tmp_path}: 2 PLPs, 1 glue file, 2 errors, 0 warnings"
