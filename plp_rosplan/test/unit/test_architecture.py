"""The shape of the code base: layers point one way, rospy stays at the ROS edge, module names are unique.

The layer order is written here and nowhere else.  A package may import itself and packages of lower
layers only; a new package must be given a layer before it can be imported by anything.
"""

from __future__ import annotations

import ast
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[2] / "src" / "plp_rosplan"

LAYERS: tuple[tuple[str, ...], ...] = (
    # ROS helper modules shared by every node, and owner-only files a node leaves for its successor;
    # they import nothing of ours.
    ("ros_node_support", "private_files"),
    # Models with their readers and writers.
    ("pddl", "plp"),
    # What is built on one model: the knowledge base core, the PLP compiler, the rules of a PLP run.
    ("kb", "compiler", "runs"),
    # Plans: their actions and effects, POPF plan lines, the Esterel graph.
    ("plans",),
    # The embedded planner.
    ("planner",),
    # The planning system: problem, plan dispatch, replanning, and their nodes.
    ("planning",),
    # Runtimes over a plan's actions: PLP dispatchers, monitors, ROSPlan's YAML-configured interfaces.
    ("plp_dispatcher", "monitor", "yaml_interfaces"),
    # What configures the runtimes (the generator), and what an execution tells a person.
    ("generator", "report", "dashboard"),
    # One run of a library against its goal: preparation, the launched system, its story and outcome.
    ("session",),
    # Programs: the demo, the simulated building, the plp command, how node programs start.
    ("demo", "mock", "cli", "node_start"),
)

LAYER_OF = {name: level for level, names in enumerate(LAYERS) for name in names}

# Modules that may import rospy: the ROS edge.
EDGE_PACKAGES = ("planning/nodes", "mock", "demo")
EDGE_SUFFIXES = ("_node.py", "_client.py")
# What the nodes share, and the ports a runtime reaches ROS through.
EDGE_PREFIX = "ros_"
# More modules than this in one package, and a change there means reading too much of it.
MOST_MODULES_IN_A_PACKAGE = 20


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
        path.name.startswith(EDGE_PREFIX)
        or relative.endswith(EDGE_SUFFIXES)
        or relative.startswith(tuple(p + "/" for p in EDGE_PACKAGES))
    )


def test_no_package_holds_more_modules_than_a_reader_takes_in():
    crowded = {
        folder.relative_to(SOURCE).as_posix(): count
        for folder in [SOURCE, *(p for p in SOURCE.rglob("*") if p.is_dir() and p.name != "__pycache__")]
        if (count := len([m for m in folder.glob("*.py") if m.name != "__init__.py"]))
        > MOST_MODULES_IN_A_PACKAGE
    }
    assert crowded == {}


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


# ---------------------------------------------------------------- package docstrings

# In a package's docstring, a name in double back-quotes that is a bare lower-case identifier is a
# module: one of the package's, or a package of plp_rosplan; ``module.name`` (also as the start of a
# call, ``module.function(args)``) names something the module defines; ``name.py`` a module file and
# ``name/`` a folder of the package; :mod:`x` a module (``.x`` in the package).  Anything else (a
# class's field, a command line) is written otherwise, e.g. ``Class.field`` or with spaces.
_QUOTED = re.compile(r"``([^`]+)``")
_IDENTIFIER = re.compile(r"[a-z][a-z0-9_]*")
_DOTTED_START = re.compile(r"([a-z][a-z0-9_]*(?:\.[A-Za-z_]\w*)+)(?![\w.])")
_MODULE_ROLE = re.compile(r":mod:`~?([.\w]+)`")


def _defined_names(module: Path) -> set[str]:
    names: set[str] = set()
    for node in ast.parse(module.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            names.add(node.name)
        elif isinstance(node, ast.Assign):
            names |= {t.id for t in node.targets if isinstance(t, ast.Name)}
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.ImportFrom):
            names |= {alias.asname or alias.name for alias in node.names}
    return names


def _module_or_package(folder: Path, name: str) -> Path | None:
    for candidate in (folder / name / "__init__.py", folder / f"{name}.py"):
        if candidate.exists():
            return candidate
    return None


def _resolves(dotted: str, package: Path, anywhere: bool = True) -> bool:
    """Whether ``dotted`` starts with a module (of ``package``, else, when ``anywhere``, a package of
    plp_rosplan; or absolute) and goes on with a module or a name defined in the one before."""
    first, *rest = dotted.split(".")
    if first == "plp_rosplan":
        found: Path | None = SOURCE / "__init__.py"
    else:
        found = _module_or_package(package, first) or (
            _module_or_package(SOURCE, first) if anywhere else None
        )
    for part in rest:
        if found is None:
            return False
        inner = _module_or_package(found.parent, part) if found.name == "__init__.py" else None
        if inner is None:
            return part in _defined_names(found)  # what follows is the name's own attribute
        found = inner
    return found is not None


def docstring_references(text: str) -> Iterator[tuple[str, str]]:
    """(kind, reference) of every module reference the docstring rule above covers."""
    for quoted in _QUOTED.findall(text):
        if _IDENTIFIER.fullmatch(quoted):
            yield "module", quoted
        elif re.fullmatch(r"[a-z][a-z0-9_]*\.py", quoted):
            yield "file", quoted
        elif re.fullmatch(r"[a-z][a-z0-9_]*/", quoted):
            yield "folder", quoted
        elif match := _DOTTED_START.match(quoted):
            yield "dotted", match.group(1)
    for module in _MODULE_ROLE.findall(text):
        yield "module", module


def unresolved_references(init: Path) -> list[str]:
    package = init.parent
    text = ast.get_docstring(ast.parse(init.read_text(encoding="utf-8"))) or ""
    missing = []
    for kind, reference in docstring_references(text):
        if kind == "file":
            ok = (package / reference).is_file()
        elif kind == "folder":
            ok = (package / reference).is_dir()
        elif reference.startswith("."):
            ok = _resolves(reference[1:], package, anywhere=False)
        else:
            ok = _resolves(reference, package)
        if not ok:
            missing.append(f"{kind} {reference}")
    return missing


@pytest.mark.parametrize(
    "init", sorted(SOURCE.rglob("__init__.py")), ids=lambda p: str(p.parent.relative_to(SOURCE.parent))
)
def test_every_module_a_package_docstring_names_exists(init):
    assert unresolved_references(init) == []
