"""The KB keys of the compiled domain's predicates: the library's predicates.pddl, else the types."""

import shutil
from pathlib import Path

from plp_rosplan import cli
from plp_rosplan.pddl.reader import read_domain_file

GO_TO_POINT = Path(__file__).resolve().parents[2] / "fixtures" / "go_to_point" / "plps"

PATROL = """<?xml version="1.0" encoding="utf-8"?>
<plps:achieve_plp name="patrol" version="1.0" xmlns:plps="PLP-schemas">
  <parameters>
    <execution_parameters>
      <param name="here" type="waypoint"/>
      <param name="there" type="waypoint"/>
      <param name="guard"/>
    </execution_parameters>
  </parameters>
  <preconditions>
    <predicate_condition name="connected"><field value="here"/><field value="there"/></predicate_condition>
    <predicate_condition name="on_duty"><field value="guard"/><field value="here"/></predicate_condition>
  </preconditions>
  <achievement_goal>
    <predicate_condition name="robot_at"><field value="there"/></predicate_condition>
  </achievement_goal>
  <success_probability><probability value="0.9"/></success_probability>
</plps:achieve_plp>
"""


def labels_of(plps: Path, tmp_path: Path) -> dict[str, list[tuple[str, str]]]:
    out = tmp_path / "out"
    assert cli.run(["compile", str(plps), "-o", str(out)]) == 0
    domain = read_domain_file(str(out / "domain.pddl"))
    return {s.name: [(p.name, p.type) for p in s.params] for s in (*domain.predicates, *domain.functions)}


def test_without_declarations_a_typed_argument_is_labelled_by_its_type(tmp_path):
    assert labels_of(GO_TO_POINT, tmp_path)["robot_at"] == [("?waypoint", "waypoint")]
    plps = tmp_path / "plps"
    plps.mkdir()
    (plps / "patrol.xml").write_text(PATROL)
    found = labels_of(plps, tmp_path)
    assert found["connected"] == [("?waypoint1", "waypoint"), ("?waypoint2", "waypoint")]
    # an untyped position keeps the first use's parameter name
    assert found["on_duty"] == [("?guard", "object"), ("?waypoint", "waypoint")]


def test_predicates_pddl_beside_the_plps_gives_the_labels(tmp_path):
    plps = tmp_path / "plps"
    shutil.copytree(GO_TO_POINT, plps)
    (plps / "patrol.xml").write_text(PATROL)
    (plps / "predicates.pddl").write_text(
        "; the KB keys of our facts\n(:types waypoint)\n"
        "(:predicates (robot_at ?place - waypoint)\n   (connected ?from ?to - waypoint))\n"
    )
    found = labels_of(plps, tmp_path)
    assert found["robot_at"] == [("?place", "waypoint")]
    assert found["connected"] == [("?from", "waypoint"), ("?to", "waypoint")]
    assert found["on_duty"] == [("?guard", "object"), ("?waypoint", "waypoint")]


def test_a_declaration_that_does_not_fit_is_a_warning_at_its_line(tmp_path, capsys):
    plps = tmp_path / "plps"
    shutil.copytree(GO_TO_POINT, plps)
    (plps / "predicates.pddl").write_text("(:types place)\n(:predicates\n  (robot_at ?p ?q - place))\n")
    assert labels_of(plps, tmp_path)["robot_at"] == [("?waypoint", "waypoint")]
    assert (
        f"{plps}/predicates.pddl:3: warning: 'robot_at' is declared with 2 argument(s) but the PLPs use 1; "
        "its labels are not used"
    ) in capsys.readouterr().out


def test_a_declaration_file_that_does_not_read_is_one_error(tmp_path, capsys):
    plps = tmp_path / "plps"
    shutil.copytree(GO_TO_POINT, plps)
    (plps / "predicates.pddl").write_text("(:predicates\n  (robot_at ?p - place))\n")
    assert cli.run(["compile", str(plps), "-o", str(tmp_path / "out")]) == 1
    printed = capsys.readouterr()
    assert f"{plps}/predicates.pddl:2: error: undeclared type 'place'" in printed.out + printed.err
