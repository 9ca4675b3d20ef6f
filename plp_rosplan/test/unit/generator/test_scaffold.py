"""plp scaffold without a master: every kind and channel drafts files that validate with no warning,
compile and generate as written; the kind defaults by what the channel answers."""

import pytest

from plp_rosplan import cli
from plp_rosplan.compiler.compilation import compile_library
from plp_rosplan.generator.codegen import generate
from plp_rosplan.generator.scaffold import CHOICE_BEGIN, without_choices
from plp_rosplan.pddl.writer import write_domain
from plp_rosplan.plp.library_loader import load_library, survey

GET_PLAN = ("--service", "/planner/make_plan", "nav_msgs/GetPlan")  # answers data: a plan
TRIGGER = ("--service", "/arm/home", "std_srvs/Trigger")  # answers success and message only
MOVE_BASE = ("--action", "/move_base", "move_base_msgs/MoveBaseAction")
TWIST = ("--topic", "/cmd_vel", "geometry_msgs/Twist")  # a command, no reply


def scaffold(out, channel, *options):
    flag, name, type_name = channel
    return cli.run(["scaffold", flag, name, "--type", type_name, "--out", str(out), *options])


def drafted(tmp_path, channel, *options):
    out = tmp_path / "plps"
    assert scaffold(out, channel, *options) == 0
    [plp_file] = [p for p in out.glob("*.xml") if not p.name.endswith("_glue.xml")]
    return out, plp_file.read_text(), next(out.glob("*_glue.xml")).read_text()


@pytest.mark.parametrize(
    "channel, options, kind",
    [
        (GET_PLAN, (), "observe"),
        (TRIGGER, (), "achieve"),
        (MOVE_BASE, (), "achieve"),
        (TWIST, (), "achieve"),
        (GET_PLAN, ("--kind", "achieve"), "achieve"),
        (GET_PLAN, ("--kind", "maintain"), "maintain"),
        (TRIGGER, ("--kind", "detect"), "detect"),
        (TRIGGER, ("--kind", "maintain"), "maintain"),
        (MOVE_BASE, ("--kind", "maintain"), "maintain"),
        (TWIST, ("--kind", "maintain"), "maintain"),
    ],
)
def test_each_kind_and_channel_drafts_files_that_validate_compile_and_generate(
    tmp_path, capsys, channel, options, kind
):
    out, plp_text, _ = drafted(tmp_path, channel, *options)
    assert capsys.readouterr().out.endswith(f" {kind} PLP)\n")
    assert plp_text.count(f"<plps:{kind}_plp ") == 1 and CHOICE_BEGIN in plp_text
    assert [str(d) for d in survey([out])[1]] == []
    compilation = compile_library(load_library(out))
    assert compilation.ok, [str(d) for d in compilation.report.diagnostics]
    assert generate(out, tmp_path / "out").ok


def test_a_service_that_answers_data_is_an_observe_plp_of_its_answer_per_request(tmp_path):
    out, plp_text, glue = drafted(tmp_path, GET_PLAN, "--name", "make_plan")
    assert (out / "make_plan.xml").exists()
    assert '<expression value="plan(start, goal, tolerance)" />' in plp_text
    indexed = '<param name="plan">\n        <field value="start" />'
    assert indexed in plp_text and '<param name="plan">\n      <field value="start" />' in glue
    domain = write_domain(compile_library(load_library(out)).domain)
    assert "(at start (not (kv_plan ?start ?goal ?tolerance)))" in domain
    assert "(at end (kv_plan ?start ?goal ?tolerance))" in domain


def test_a_topic_command_is_done_when_sent_and_a_reply_that_says_failure_fails_the_run(tmp_path):
    _, _, glue = drafted(tmp_path / "twist", TWIST)
    assert '<done_when_sent settle_time="1" />' in glue
    _, plp_text, glue = drafted(tmp_path / "trigger", TRIGGER)
    assert "done_when_sent" not in glue
    assert (
        '<expression value="success" />\n      <operator type="=" />\n      <expression value="FALSE" />'
        in (plp_text)
    )


@pytest.mark.parametrize(
    "channel, kind, message",
    [
        (
            TWIST,
            "observe",
            "--kind observe needs a module that answers with the value it observes, but "
            "ROS_topic /cmd_vel answers nothing (a topic has no reply)",
        ),
        (TWIST, "detect", "--kind detect needs a module that answers with whether it detected"),
        (
            GET_PLAN,
            "detect",
            "--kind detect needs a bool field in the answer of /planner/make_plan to say "
            "whether it detected; its fields: plan; use --kind observe",
        ),
    ],
)
def test_a_kind_the_channel_cannot_serve_is_refused(tmp_path, capsys, channel, kind, message):
    assert scaffold(tmp_path / "plps", channel, "--kind", kind) == 1
    assert capsys.readouterr().err.startswith(f"plp scaffold: {message}")
    assert not (tmp_path / "plps").exists()


def test_a_name_that_is_no_plp_name_is_refused(tmp_path, capsys):
    assert scaffold(tmp_path / "plps", TWIST, "--name", "2fast") == 1
    assert capsys.readouterr().err.startswith('plp scaffold: --name "2fast" is not a PLP name')


def test_an_action_skeleton_maps_every_field_and_validates(tmp_path):
    out = tmp_path / "plps"
    assert scaffold(out, MOVE_BASE) == 0
    glue = (out / "move_base_glue.xml").read_text()
    assert (
        'field_name="target_pose" part="goal"' in glue
        and 'field_name="base_position" part="feedback"' in glue
    )
    assert CHOICE_BEGIN in (out / "move_base.xml").read_text()
    assert [str(d) for d in survey([out])[1]] == []
    assert generate(out, tmp_path / "out").ok
    assert scaffold(out, MOVE_BASE) == 1


def test_edits_inside_the_choices_leave_the_rest_as_scaffold_wrote_it():
    text = f"a {CHOICE_BEGIN} x -->\n  one\n  <!-- END CHOICE -->\n b"
    edited = text.replace("one", "two")
    assert without_choices(text) == without_choices(edited) == "a \n b"


@pytest.mark.parametrize("flag", ["--action", "--service", "--topic"])
def test_asking_a_master_that_is_not_running_says_to_start_it_or_give_the_type(
    tmp_path, capsys, monkeypatch, flag
):
    monkeypatch.setenv("ROS_MASTER_URI", "http://127.0.0.1:1")
    assert cli.run(["scaffold", flag, "/go_to_room", "--out", str(tmp_path)]) == 1
    assert capsys.readouterr().err == (
        "plp scaffold: no ROS master answers at http://127.0.0.1:1 (ROS_MASTER_URI): start roscore and "
        "your module, or give the channel's type with --type pkg/Type\n"
    )
    assert list(tmp_path.iterdir()) == []


def test_every_channel_option_says_what_it_names(capsys):
    with pytest.raises(SystemExit):
        cli.run(["scaffold", "--help"])
    shown = " ".join(capsys.readouterr().out.split())
    assert "--service NAME a service the module serves, e.g. /where_is" in shown
