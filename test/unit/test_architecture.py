"""The shape of the code base: layers point one way, rospy stays at the ROS edge, module names are unique.

The layer order is written here and nowhere else.  A package may import itself and packages of lower
layers only; a new package must be given a layer before it can be imported by anything.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[2] / "src" / "plp_rosplan"

LAYERS: tuple[tuple[str, ...], ...] = (
    # ROS helper modules shared by every node; they import nothing of ours.
    ("ros_node_support",),
    # Models with their readers and writers.
    ("pddl", "plp"),
    # What is built on one model: the knowledge base core, the PLP compiler, the rules of a PLP run.
    ("kb", "compiler", "runs"),
    # Problem, planners, plan text, Esterel graph, plan dispatch, replanning.
    ("planning",),
    # Runtimes over a plan's actions: PLP dispatchers, monitors, ROSPlan-compatible interfaces.
    ("action_interface", "monitor", "compat"),
    # What an execution tells a person.
    ("report",),
    # Programs: the demo, the simulated building, the plp command, how node programs start.
    ("demo", "mock", "cli", "node_start"),
)

LAYER_OF = {name: level for level, names in enumerate(LAYERS) for name in names}

# Modules that may import rospy: the ROS edge.
EDGE_PACKAGES = ("planning/nodes", "mock", "demo")
EDGE_SUFFIXES = ("_node.py", "_client.py")
EDGE_MODULES = ("ros_node_support.py",)


def modules() -> Iterator[Path]:
    yield from sorted(p for p in SOURCE.rglob("*.py") if "__pycache__" not in p.parts)


def unit_of(path: Path) -> str:
    """The top-level package or module of ``plp_rosplan`` that ``path`` belongs to."""
    first = path.relative_to(SOURCE).parts[0]
    return first[:-3] if first.endswith(".py") else first


def imported_modules(path: Path, text: str | None = None) -> Iterator[tuple[int, str]]:
    """(line, dotted name) of every module ``path`` (or ``text`` as if it were there) imports,
    relative imports made absolute."""
    package = ["plp_rosplan", *path.relative_to(SOURCE).parent.parts]
    tree = ast.parse(path.read_text(encoding="utf-8") if text is None else text, str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                stem = ".".join([*base, node.module] if node.module else base)
            else:
                stem = node.module or ""
            yield node.lineno, stem
            for alias in node.names:
                yield node.lineno, f"{stem}.{alias.name}"


def internal_unit(dotted: str) -> str | None:
    parts = dotted.split(".")
    if parts[0] != "plp_rosplan" or len(parts) < 2:
        return None
    candidate = SOURCE / parts[1]
    if candidate.is_dir() or candidate.with_suffix(".py").is_file():
        return parts[1]
    return None


def test_every_package_has_a_layer():
    units = {unit_of(path) for path in modules()} - {"__init__"}
    assert sorted(units - LAYER_OF.keys()) == [], "give each new package a layer in LAYERS"


def test_no_import_runs_up_the_layers():
    violations = []
    for path in modules():
        unit = unit_of(path)
        if unit == "__init__":
            continue
        for line, dotted in imported_modules(path):
            target = internal_unit(dotted)
            if target is None or target == unit or target not in LAYER_OF:
                continue
            if LAYER_OF[target] >= LAYER_OF[unit]:
                violations.append(f"{path.relative_to(SOURCE)}:{line}: {unit} imports {dotted}")
    assert sorted(set(violations)) == []


def is_edge(path: Path) -> bool:
    relative = path.relative_to(SOURCE).as_posix()
    return (
        relative in EDGE_MODULES
        or relative.endswith(EDGE_SUFFIXES)
        or relative.startswith(tuple(p + "/" for p in EDGE_PACKAGES))
    )


ROS_CLIENT_LIBRARIES = {"rospy", "actionlib", "rosgraph", "roslaunch", "rosservice", "rostopic"}


def test_ros_client_libraries_only_at_the_edge():
    offenders = sorted(
        f"{path.relative_to(SOURCE)}:{line}: {dotted}"
        for path in modules()
        if not is_edge(path)
        for line, dotted in imported_modules(path)
        if dotted.split(".")[0] in ROS_CLIENT_LIBRARIES
    )
    assert offenders == []


def test_no_two_modules_share_a_name():
    seen: dict[str, list[str]] = {}
    for path in modules():
        if path.name != "__init__.py":
            seen.setdefault(path.name, []).append(path.relative_to(SOURCE).as_posix())
    assert {name: paths for name, paths in seen.items() if len(paths) > 1} == {}


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        ("from plp_rosplan.pddl.model import Domain\n", {"plp_rosplan.pddl.model"}),
        ("from ...kb import items\n", {"plp_rosplan.kb", "plp_rosplan.kb.items"}),
        ("from . import supervisor_node\n", {"plp_rosplan.planning.nodes.supervisor_node"}),
        ("import rospy\n", {"rospy"}),
    ],
)
def test_the_import_walk_sees_every_form(source, expected):
    module = SOURCE / "planning" / "nodes" / "example_for_the_walk.py"
    found = {dotted for _, dotted in imported_modules(module, source)}
    assert expected <= found
    assert is_edge(module) and not is_edge(SOURCE / "planning" / "dispatch.py")
