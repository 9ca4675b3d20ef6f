"""plp scaffold without a master: the skeleton of an action server validates and generates as written."""

from plp_rosplan import cli
from plp_rosplan.generator.codegen import generate
from plp_rosplan.generator.scaffold import CHOICE_BEGIN, without_choices
from plp_rosplan.plp.library_loader import survey


def scaffold_move_base(out):
    return cli.run(
        ["scaffold", "--action", "/move_base", "--type", "move_base_msgs/MoveBaseAction", "--out", str(out)]
    )


def test_an_action_skeleton_maps_every_field_and_validates(tmp_path):
    out = tmp_path / "plps"
    assert scaffold_move_base(out) == 0
    glue = (out / "move_base_glue.xml").read_text()
    assert (
        'field_name="target_pose" part="goal"' in glue
        and 'field_name="base_position" part="feedback"' in glue
    )
    assert CHOICE_BEGIN in (out / "move_base.xml").read_text()
    assert [str(d) for d in survey([out])[1]] == []
    assert generate(out, tmp_path / "out").ok
    assert scaffold_move_base(out) == 1


def test_edits_inside_the_choices_leave_the_rest_as_scaffold_wrote_it():
    text = f"a {CHOICE_BEGIN} x -->\n  one\n  <!-- END CHOICE -->\n b"
    edited = text.replace("one", "two")
    assert without_choices(text) == without_choices(edited) == "a \n b"
