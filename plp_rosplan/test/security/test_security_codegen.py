"""Glue and PLP text never becomes code in what ``plp generate`` and ``plp scaffold`` write.

Attack: a glue file whose topic name closes the dispatcher's docstring and goes on in Python passed
``plp validate``, and loading the generated dispatcher ran it; the same text in a launch file could
run ``$(eval ...)`` inside roslaunch.  Two defences are tested apart: validation refuses names that
are not ROS names, and every template slot is escaped for its file's language (the render tests
bypass validation and put hostile text in every slot, so the escaping itself is what passes).
"""

from __future__ import annotations

import ast
import shutil
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import pytest
from lxml import etree

from plp_rosplan import cli
from plp_rosplan.generator import codegen
from plp_rosplan.generator.scaffold import ScaffoldError, skeleton
from plp_rosplan.plp.conditions import ParameterRef
from plp_rosplan.plp.diagnostics import DiagnosticSink
from plp_rosplan.plp.expression_tree import FieldPath
from plp_rosplan.plp.glue import (
    Channel,
    ChannelKind,
    Glue,
    MessageField,
    MessagePart,
    MessageTable,
    ParameterLocation,
    PythonImport,
    check_names,
    is_message_type,
    is_ros_name,
)
from plp_rosplan.plp.validate_command import validate_paths

ROOT = Path(__file__).resolve().parents[2]
PLPS = ROOT / "plps"
PAYLOAD = '"""+__import__("os").system("touch\\x20/tmp/pwned")+"""'

# Text that breaks out of a Python string or docstring, an XML attribute, text or comment, a CDATA
# section, a Jinja expression, a roslaunch substitution or a line.
BREAKOUTS = [
    '"""',
    "'''",
    "\\",
    "\\N{BULLET}",
    "a\nb",
    "a\r\nb",
    "a\rb",
    "{{ 7 * 7 }}{% if true %}",
    "</node><node name='x' pkg='p' type='t'/>",
    "<!-- x -->",
    "-->",
    "]]>",
    "&amp; & &#10;",
    "'\"",
    "tab\there",
    "\u2028\u2029\x85",
    "\x00",
    "\x1b[2J",
    "/o" + PAYLOAD,
]
SUBSTITUTIONS = ["$(find x)", "$(eval __import__('os').system('id'))", "$(arg robot)", "$$(env HOME)"]
HOSTILE = BREAKOUTS + SUBSTITUTIONS
XML_CANNOT_CARRY = ("\x00", "\x1b")  # XML 1.0 has no way to write these, not even as &#N;


# ---------------------------------------------------------------- the dispatcher (Python)

DISPATCHER_SLOTS = {
    "kind": "achieve",
    "plp": "navigate",
    "summary": ["Dispatched action: (navigate ?to)"],
    "plp_dir": "../plps",
    "action": "navigate",
    "mode": "nfo",
    "temporal": True,
    "numeric": True,
    "domain_name": "plp_domain",
    "assumptions": "",
    "timeout_quantile": 0.99,
    "timeout_floor": 5.0,
    "default_timeout": 60.0,
    "timeout_margin": 1.0,
}
DOCSTRING_SLOTS = ("kind", "plp", "summary")
ALLOWED_NAMES = {"DispatcherFile", "run_dispatcher", "DISPATCHER", "__file__", "__name__"}


def _module_shape(tree: ast.Module) -> list[str]:
    return [type(statement).__name__ for statement in tree.body]


def _dispatcher_keywords(tree: ast.Module) -> dict[str, ast.expr]:
    assignment = tree.body[3]
    assert isinstance(assignment, ast.Assign) and isinstance(assignment.value, ast.Call)
    return {k.arg: k.value for k in assignment.value.keywords if k.arg is not None}


def _assert_only_expected_code(tree: ast.Module) -> None:
    assert _module_shape(tree) == ["Expr", "ImportFrom", "ImportFrom", "Assign", "If"]
    docstring = tree.body[0]
    assert isinstance(docstring, ast.Expr) and isinstance(docstring.value, ast.Constant)
    assert isinstance(docstring.value.value, str)
    names = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}
    assert names <= ALLOWED_NAMES
    assert not any(
        isinstance(n, (ast.Attribute, ast.Subscript, ast.BinOp, ast.Lambda)) for n in ast.walk(tree)
    )
    calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call)]
    assert [c.func.id for c in calls if isinstance(c.func, ast.Name)] == ["DispatcherFile", "run_dispatcher"]
    for value in _dispatcher_keywords(tree).values():
        assert isinstance(value, ast.Constant)


def test_the_benign_dispatcher_slots_render_the_expected_module():
    text = codegen.render_template("dispatcher.py.j2", **DISPATCHER_SLOTS)
    tree = ast.parse(text)
    _assert_only_expected_code(tree)
    values = {k: ast.literal_eval(v) for k, v in _dispatcher_keywords(tree).items()}
    assert values["plp_dir"] == "../plps" and values["temporal"] is True and values["timeout_floor"] == 5.0


@pytest.mark.parametrize("slot", sorted(DISPATCHER_SLOTS))
@pytest.mark.parametrize("hostile", HOSTILE, ids=repr)
def test_hostile_text_in_any_dispatcher_slot_stays_a_string(slot, hostile):
    text = codegen.render_template("dispatcher.py.j2", **{**DISPATCHER_SLOTS, slot: hostile})
    tree = ast.parse(text)
    _assert_only_expected_code(tree)
    keywords = _dispatcher_keywords(tree)
    if slot in keywords:
        assert ast.literal_eval(keywords[slot]) == hostile
    docstring = ast.get_docstring(tree, clean=False) or ""
    # The docstring holds a one-line, printable-ASCII rendition of its slots, without quotes or
    # backslashes: nothing there can end it or escape from it.
    assert all(c == "\n" or (" " <= c <= "~" and c not in '"\\') for c in docstring)
    assert docstring.count("\n") == ast.get_docstring(
        ast.parse(codegen.render_template("dispatcher.py.j2", **DISPATCHER_SLOTS)), clean=False
    ).count("\n")


@pytest.mark.parametrize("hostile", HOSTILE, ids=repr)
def test_the_docstring_keeps_the_summary_lines_and_only_them(hostile):
    summary = ["Dispatched action: (navigate ?to)", "Reads: odometry from /odom", hostile]
    text = codegen.render_template("dispatcher.py.j2", **{**DISPATCHER_SLOTS, "summary": summary})
    tree = ast.parse(text)
    _assert_only_expected_code(tree)
    docstring = ast.get_docstring(tree, clean=False)
    assert docstring.endswith("\n".join(summary[:2]) + "\n" + docstring.splitlines()[-1] + "\n")
    assert all(c == "\n" or (" " <= c <= "~" and c not in '"\\') for c in docstring)


# ---------------------------------------------------------------- the launch file (roslaunch XML)


def _launch_slots(value: object) -> dict[str, object]:
    return {
        "plp_dir": value,
        "launch_hint": value,
        "monitor_plp_dir": value,
        "tables": value,
        "hosts": [{"per_robot": False, "args": value}],
        "nodes": [{"name": value, "pkg": value, "type": value, "args": value, "per_robot": True}],
    }


def _top_comments(text: str) -> list[str]:
    root = etree.fromstring(text.encode())
    return [c.text for c in root.itersiblings(preceding=True) if isinstance(c, etree._Comment)]


def _substitutions(text: str) -> int:
    return text.count("$")


BENIGN_LAUNCH = codegen.render_template("dispatchers.launch.j2", **_launch_slots("plps"))


def test_the_launch_slots_land_in_the_expected_attributes():
    root = ElementTree.fromstring(BENIGN_LAUNCH.encode())
    nodes = root.findall("node")
    assert [n.get("name") for n in nodes] == ["plp_dispatchers", "plps", "plp_load_tables", "plp_monitor"]
    assert nodes[0].get("args") == "plps" and nodes[1].get("args") == "plps"
    assert nodes[1].get("pkg") == "plps" and nodes[1].get("type") == "plps"
    assert nodes[3].get("args") == "plps"
    args = {a.get("name"): a.get("default") for a in root.findall("arg")}
    assert args["message_tables"] == "plps"


@pytest.mark.parametrize(
    "hostile", [h for h in BREAKOUTS if not set(h) & set("".join(XML_CANNOT_CARRY))], ids=repr
)
def test_hostile_text_in_the_launch_file_round_trips_as_attribute_values(hostile):
    text = codegen.render_template("dispatchers.launch.j2", **_launch_slots(hostile))
    root = ElementTree.fromstring(text.encode())
    nodes = root.findall("node")
    assert len(nodes) == 4 and len(root.findall("arg")) == len(
        ElementTree.fromstring(BENIGN_LAUNCH).findall("arg")
    )
    generated, per_plp, _, monitor = nodes
    assert generated.get("args") == hostile and monitor.get("args") == hostile
    assert [per_plp.get(a) for a in ("name", "pkg", "type", "args")] == [hostile] * 4
    assert {a.get("name"): a.get("default") for a in root.findall("arg")}["message_tables"] == hostile
    # Only the template's own substitutions are left for roslaunch to resolve.
    assert _substitutions(text) == _substitutions(BENIGN_LAUNCH)


@pytest.mark.parametrize("slot", ["monitor_plp_dir", "tables", "hosts", "nodes"])
@pytest.mark.parametrize("hostile", SUBSTITUTIONS + list(XML_CANNOT_CARRY), ids=repr)
def test_text_roslaunch_would_resolve_or_xml_cannot_hold_is_refused(slot, hostile):
    slots = {**_launch_slots("plps"), slot: _launch_slots(hostile)[slot]}
    with pytest.raises(codegen.UnrenderableText):
        codegen.render_template("dispatchers.launch.j2", **slots)


@pytest.mark.parametrize("hostile", HOSTILE, ids=repr)
def test_the_launch_comments_hold_an_inert_rendition(hostile):
    text = codegen.render_template(
        "dispatchers.launch.j2", **{**_launch_slots("plps"), "plp_dir": hostile, "launch_hint": hostile}
    )
    comments = _top_comments(text)
    assert len(comments) == 1 and comments[0].count("\n") == _top_comments(BENIGN_LAUNCH)[0].count("\n")
    assert "$" not in comments[0]
    assert _substitutions(text) == _substitutions(BENIGN_LAUNCH)
    assert ElementTree.tostring(ElementTree.fromstring(text.encode())) == ElementTree.tostring(
        ElementTree.fromstring(BENIGN_LAUNCH.encode())
    )


# ---------------------------------------------------------------- the catkin package


@pytest.mark.parametrize(
    "hostile", [h for h in HOSTILE if not set(h) & set("".join(XML_CANNOT_CARRY))], ids=repr
)
def test_hostile_text_in_package_xml_round_trips(hostile):
    text = codegen.render_template(
        "package.xml.j2", package=hostile, plp_dir=hostile, dependencies=[hostile], scripts=[]
    )
    root = ElementTree.fromstring(text.encode())
    assert root.findtext("name") == hostile
    assert hostile in root.findtext("description")
    assert [e.text for e in root.findall("exec_depend")] == ["plp_rosplan", hostile]


CMAKE_SLOTS = {"package": "my_dispatchers", "plp_dir": "/x/plps", "dependencies": [], "scripts": ["a.py"]}


@pytest.mark.parametrize("hostile", HOSTILE, ids=repr)
def test_hostile_text_in_the_cmake_comment_stays_in_the_comment(hostile):
    benign = codegen.render_template("CMakeLists.txt.j2", **CMAKE_SLOTS).splitlines()
    lines = codegen.render_template("CMakeLists.txt.j2", **{**CMAKE_SLOTS, "plp_dir": hostile}).splitlines()
    assert lines[1:] == benign[1:]
    assert lines[0].startswith("# ") and all(" " <= c <= "~" for c in lines[0])


@pytest.mark.parametrize("slot", ["package", "scripts"])
@pytest.mark.parametrize("hostile", HOSTILE, ids=repr)
def test_cmake_code_slots_refuse_anything_but_a_plain_name(slot, hostile):
    value = [hostile] if slot == "scripts" else hostile
    with pytest.raises(codegen.UnrenderableText):
        codegen.render_template("CMakeLists.txt.j2", **{**CMAKE_SLOTS, slot: value})


# ---------------------------------------------------------------- scaffold (PLP and glue XML)


@pytest.mark.parametrize(
    "hostile", [h for h in HOSTILE if not set(h) & set("".join(XML_CANNOT_CARRY))], ids=repr
)
def test_scaffold_writes_hostile_names_as_attribute_values(hostile):
    made = skeleton(
        ChannelKind.ACTION,
        hostile,
        hostile,
        {MessagePart.GOAL: [("x", "float64")], MessagePart.RESULT: [("ok", "bool")]},
    )
    glue = etree.fromstring(made.glue_text.encode())
    channels = glue.findall(".//ROS_action")
    assert channels and all(c.get("name") == hostile and c.get("action_type") == hostile for c in channels)
    plp = etree.fromstring(made.plp_text.encode())
    assert plp.get("name") == made.plp_name and plp.get("glue_file_location") == f"{made.plp_name}_glue.xml"
    assert all(c in "abcdefghijklmnopqrstuvwxyz0123456789_" for c in made.plp_name)
    for text in (made.glue_text, made.plp_text):
        # The one comment about the channel is still one comment: nothing closed it early.
        assert len(_top_comments(text)) == 1


@pytest.mark.parametrize("hostile", HOSTILE, ids=repr)
def test_scaffold_refuses_a_plp_name_that_is_not_one(hostile):
    with pytest.raises(ScaffoldError, match="is not a PLP name"):
        skeleton(
            ChannelKind.TOPIC,
            "/cmd",
            "std_msgs/String",
            {MessagePart.MESSAGE: [("data", "string")]},
            plp_name=f"ok{hostile}",
        )


def test_plp_scaffold_refuses_a_channel_name_that_is_not_a_ros_name(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_status:
        cli.main(["scaffold", "--topic", "/o" + PAYLOAD, "--type", "std_msgs/String", "--out", str(tmp_path)])
    assert exit_status.value.code == 1
    assert "is not a ROS name" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


# ---------------------------------------------------------------- end to end: validate and generate


def _hostile_library(folder: Path, old: str, new: str) -> tuple[Path, int]:
    """plps/navigate with ``old`` replaced by ``new`` in its glue file; the glue file and the line."""
    folder.mkdir()
    shutil.copy(PLPS / "navigate.xml", folder)
    glue = folder / "navigate_glue.xml"
    text = (PLPS / "navigate_glue.xml").read_text(encoding="utf-8")
    assert old in text
    glue.write_text(text.replace(old, new, 1), encoding="utf-8")
    line = text[: text.index(old)].count("\n") + 1
    return glue, line


HOSTILE_GLUE = [
    (
        'name="/odom"',
        'name="/o&quot;&quot;&quot;+__import__(&quot;os&quot;).system(&quot;id&quot;)+&quot;&quot;&quot;"',
    ),
    ('name="/odom"', 'name="/odom&#10;import os"'),
    ('name="/odom"', 'name="/odom//x"'),
    ('name="/odom"', 'name="/odom/"'),
    ('name="/odom"', 'name="$(eval 1)"'),
    ('message_type="nav_msgs/Odometry"', 'message_type="nav_msgs/Odometry&quot;)+print(1)#"'),
    ('action_type="move_base_msgs/MoveBaseAction">', 'action_type="move_base_msgs/Move Base">'),
]


@pytest.mark.parametrize(("old", "new"), HOSTILE_GLUE, ids=[n for _, n in HOSTILE_GLUE])
def test_plp_validate_refuses_a_glue_name_that_is_not_a_ros_name(tmp_path, capsys, old, new):
    glue, line = _hostile_library(tmp_path / "plps", old, new)
    with pytest.raises(SystemExit) as exit_status:
        cli.main(["validate", str(tmp_path / "plps")])
    assert exit_status.value.code == 1
    errors = [e for e in capsys.readouterr().out.splitlines() if ": error: " in e]
    assert errors and errors[0].startswith(f"{glue}:{line}: error: ")


@pytest.mark.parametrize(("old", "new"), HOSTILE_GLUE[:2], ids=["docstring breakout", "newline"])
def test_plp_generate_refuses_it_and_writes_nothing(tmp_path, old, new):
    glue, line = _hostile_library(tmp_path / "plps", old, new)
    out = tmp_path / "out"
    generated = codegen.generate(tmp_path / "plps", out)
    assert not generated.ok and generated.files == ()
    assert any(d.file == str(glue) and d.line == line and d.is_error for d in generated.diagnostics)
    assert not out.exists() or not list(out.iterdir())


def test_plp_generate_refuses_a_package_name_that_catkin_would_not_take(tmp_path):
    generated = codegen.generate(
        PLPS, tmp_path, codegen.GenerateOptions(package="x)\nexecute_process(COMMAND id)#")
    )
    assert not generated.ok and generated.files == ()
    assert any("--package" in str(d) and "catkin package name" in d.message for d in generated.diagnostics)
    assert not list(tmp_path.iterdir())


def test_every_shipped_and_reference_glue_file_still_validates():
    folders = [PLPS, ROOT / "plps_fleet", ROOT / "test" / "fixtures" / "reference" / "plp-examples"]
    for folder in folders:
        assert [d for d in validate_paths([folder]) if d.is_error or "ROS name" in d.message] == []


def test_plp_generate_refuses_a_plp_name_that_cannot_name_a_file_or_a_node(tmp_path):
    folder = tmp_path / "plps"
    folder.mkdir()
    shutil.copy(PLPS / "navigate_glue.xml", folder)
    text = (PLPS / "navigate.xml").read_text(encoding="utf-8")
    (folder / "navigate.xml").write_text(
        text.replace('name="navigate"', 'name="../../x"', 1), encoding="utf-8"
    )
    generated = codegen.generate(folder, tmp_path / "out" / "deep")
    assert not generated.ok and generated.files == ()
    assert any("cannot name a dispatcher" in d.message for d in generated.diagnostics)
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["navigate.xml", "navigate_glue.xml", "plps"]


def test_plp_generate_refuses_a_folder_whose_path_roslaunch_would_resolve(tmp_path):
    folder = tmp_path / "plps$(eval __import__('os').system('id'))"
    folder.mkdir()
    for name in ("navigate.xml", "navigate_glue.xml"):
        shutil.copy(PLPS / name, folder)
    out = tmp_path / "out"
    generated = codegen.generate(folder, out)
    assert not generated.ok and generated.files == ()
    assert any("roslaunch would read as a substitution" in d.message for d in generated.diagnostics)
    assert not out.exists()


# ---------------------------------------------------------------- the name grammars

ROS_NAMES = ["/move_base/result", "move_base", "~cmd", "~/cmd", "/${robot}/arm", "${robot}/arm", "/a_1/_b/2c"]
NOT_ROS_NAMES = [
    "",
    "/",
    "~",
    "/a//b",
    "/a/",
    "1abc",
    "_abc",
    "/a b",
    "/a-b",
    "/a.b",
    "/a$b",
    "/a${x y}",
    "/\u00e9",
    "/a\n",
]


@pytest.mark.parametrize("name", ROS_NAMES)
def test_ros_names_are_accepted(name):
    assert is_ros_name(name)


@pytest.mark.parametrize("name", NOT_ROS_NAMES + HOSTILE, ids=repr)
def test_what_is_not_a_ros_name_is_refused(name):
    assert not is_ros_name(name)


@pytest.mark.parametrize("name", ["/${robot}", "/robots/", "/"])
def test_a_namespace_may_end_with_a_slash(name):
    assert is_ros_name(name, namespace=True)


@pytest.mark.parametrize(
    "name", ["geometry_msgs/PoseStamped", "ROSARIA/BumperState", "Odometry", " String ", "a.msg.B"]
)
def test_message_types_are_accepted(name):
    assert is_message_type(name)


@pytest.mark.parametrize(
    "name",
    ["pkg/", "/Type", "pkg/Type/x", "pkg//Type", "1pkg/Type", "pkg/Ty pe", "a..b", "", *HOSTILE],
    ids=repr,
)
def test_what_is_not_a_message_type_is_refused(name):
    assert not is_message_type(name)


def test_every_glue_name_reaching_a_generated_file_is_checked_at_its_line():
    odom = Channel(ChannelKind.TOPIC, "/odom", "nav_msgs/Odometry", 3)
    glue = Glue(
        namespace="/robots\n$(eval 1)",
        line=1,
        imports=(PythonImport('nav_msgs.msg"""', ("Odometry", "Odo metry"), 2),),
        parameter_locations=(
            ParameterLocation(
                ParameterRef("x"), odom, MessageField(FieldPath(("x",)), "float64", None, 4), 3
            ),
            ParameterLocation(
                ParameterRef("y"), odom, MessageField(FieldPath(("y",)), "float64\nimport os", None, 5), 3
            ),
        ),
        message_tables=(MessageTable(Path("$(eval 1).yaml"), 6),),
    )
    sink = DiagnosticSink("glue.xml")
    check_names(glue, sink)
    assert [(d.line, d.message.split(" is not ")[0].split(" holds ")[0]) for d in sink.diagnostics] == [
        (1, 'namespace "/robots\\n$(eval 1)"'),
        (5, 'field_type "float64\\nimport os"'),
        (2, 'import from "nav_msgs.msg\\"\\"\\""'),
        (2, 'python_class "Odo metry"'),
        (6, 'message_table file "$(eval 1).yaml"'),
    ]
    assert all(d.is_error and "\n" not in str(d) for d in sink.diagnostics)


@pytest.mark.parametrize(
    ("old", "new"),
    [
        ('message_type="nav_msgs/Odometry"', 'message_type="planted_module.Odometry"'),
        ('message_type="nav_msgs/Odometry"', 'message_type="planted_module.msg.sub.Odometry"'),
        (
            "  <parameter_location>",
            '  <import from="planted_module"><python_class>Odometry</python_class></import>\n'
            "  <parameter_location>",
        ),
    ],
    ids=["type module", "nested type module", "import"],
)
def test_a_glue_file_cannot_make_the_checker_import_a_module_of_its_choosing(
    tmp_path, capsys, monkeypatch, old, new
):
    """Importing a module runs it: a glue file may name only a ROS package's msg or srv module, so a
    module planted beside the PLPs (or anywhere on the path) is never imported by validate."""
    marker = tmp_path / "imported"
    planted = tmp_path / "path"
    planted.mkdir()
    (planted / "planted_module.py").write_text(f"open({str(marker)!r}, 'w').close()\n")
    monkeypatch.syspath_prepend(str(planted))
    glue, line = _hostile_library(tmp_path / "plps", old, new)
    with pytest.raises(SystemExit) as exit_status:
        cli.main(["validate", "--check-imports", str(tmp_path / "plps")])
    assert exit_status.value.code == 1
    errors = [e for e in capsys.readouterr().out.splitlines() if ": error: " in e]
    assert errors and errors[0].startswith(f"{glue}:{line}: error: ")
    assert not marker.exists()


def test_the_runtime_type_import_refuses_a_module_that_is_not_a_ros_message_module(tmp_path, monkeypatch):
    """Dispatchers and ROSPlan's YAML interfaces import types through ``import_class``: a module a
    data file names that is not a package's msg or srv module is never imported."""
    from plp_rosplan.runs.message_types import MessageTypeError, import_class

    marker = tmp_path / "imported"
    (tmp_path / "planted_module.py").write_text(f"open({str(marker)!r}, 'w').close()\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(MessageTypeError, match="not the msg or srv module of a ROS package"):
        import_class("planted_module", "Odometry")
    assert not marker.exists()
    assert import_class("std_msgs.msg", "String").__name__ == "String"
