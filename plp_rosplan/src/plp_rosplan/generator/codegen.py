"""``plp generate``: one short dispatcher file per PLP and a launch file starting them all (in one
process by default).

Before anything is written, every PLP and glue file is checked and *all* problems are reported,
each with its file and line (``file:line: error: ...``):

- the library must load and compile (the loader's and the compiler's errors);
- every channel type must import, and every field path (``field_in_message``, a trigger's or a
  stop's ``field_value``) must exist in its message, checked against the genpy classes
  (``__slots__`` / ``_slot_types``);
- every execution parameter must be sent somewhere the module reads (the trigger) and have a way to
  be set: an action parameter, a value another PLP of the library outputs (the message store), or a
  constant of the glue's trigger;
- a parameter may only be read where the dispatcher can read it (a topic, or the trigger's
  response, result or feedback).

With ``allow_missing_types``, a type that cannot be imported here (the reference examples name
``service_robot_msgs/ObGWcmd``, which exists on no machine we know) is a warning instead: the
dispatchers are written, and at run time they log that type and fail every action that needs it
with the same file:line reason, instead of refusing to start.

Each generated file is rendered from ``templates/``, parsed back (:func:`ast.parse`) and checked
to hold no TODO outside its string literals before it is written.
"""

from __future__ import annotations

import ast
import functools
import io
import json
import math
import os
import re
import stat
import textwrap
import tokenize
from dataclasses import dataclass
from pathlib import Path

import jinja2
from markupsafe import Markup

from plp_rosplan.compiler.compilation import ASSUMPTIONS_FILE, Compilation, compile_library
from plp_rosplan.compiler.mapping import ActionMapping, mappings
from plp_rosplan.compiler.options import CompileOptions
from plp_rosplan.generator.problem_checks import ParameterNames, problem_diagnostics
from plp_rosplan.generator.templates import TEMPLATE_DIR
from plp_rosplan.plp.diagnostics import Diagnostic, DiagnosticSink, has_errors
from plp_rosplan.plp.glue import Glue, shown
from plp_rosplan.plp.library_loader import Library, survey
from plp_rosplan.plp.plp_model import PLP, ParameterGroup
from plp_rosplan.plp.robot_scope import is_templated
from plp_rosplan.plp.xmlio import NotXMLText, inert_line, xml_comment_text, xml_escaped
from plp_rosplan.plp_dispatcher.configure import import_types
from plp_rosplan.runs.message_types import MessageTypeError, field_type
from plp_rosplan.runs.timeouts import TimeoutPolicy
from plp_rosplan.runs.transports import transport
from plp_rosplan.runs.wiring import Trigger, Wiring, wire

LAUNCH_FILE = "dispatchers.launch"
RUNNER = "plp_dispatcher"  # the plp_rosplan script that runs a generated file outside a package


@dataclass(frozen=True)
class GenerateOptions:
    compile_options: CompileOptions = CompileOptions()
    assumptions_file: str = ""  # PO mode; default: OUT_DIR/assumptions.json if it exists
    timeouts: TimeoutPolicy = TimeoutPolicy()
    package: str = ""  # non-empty: write a catkin package of that name
    allow_missing_types: bool = False
    problem_file: str = ""  # non-empty: check that every object of it resolves (problem_checks)
    ros_parameters: ParameterNames | None = None  # the ROS parameters known to be set, for that check


@dataclass(frozen=True)
class Generated:
    files: tuple[Path, ...]
    diagnostics: tuple[Diagnostic, ...]

    @property
    def ok(self) -> bool:
        return not has_errors(self.diagnostics)


_DISPATCHER_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")


def dispatcher_file_name(plp_name: str) -> str:
    return f"plp_{plp_name}_dispatcher.py"


# ---------------------------------------------------------------- checks


def check_dispatcher(
    plp: PLP, glue: Glue | None, mapping: ActionMapping, library: Library, allow_missing_types: bool
) -> list[Diagnostic]:
    """Every problem that would keep ``plp``'s generated dispatcher from working."""
    if _DISPATCHER_NAME.fullmatch(plp.name) is None:
        sink = DiagnosticSink(plp.source or "PLP")
        sink.error(
            plp.line,
            f"PLP name {shown(plp.name)} cannot name a dispatcher: its file "
            "plp_<name>_dispatcher.py and its ROS node plp_<name>_dispatcher need a name of letters, "
            'digits and "_", starting with a letter',
        )
        return sink.diagnostics
    if glue is None:
        sink = DiagnosticSink(plp.source or plp.name)
        sink.error(
            plp.line,
            f"{plp.name} has no glue file, so its dispatcher can neither start "
            f"nor watch its module: write {plp.name}_glue.xml beside it",
        )
        return sink.diagnostics
    sink = DiagnosticSink(glue.source or f"{plp.name} glue")
    wiring = wire(plp, glue)
    _check_types(glue, wiring, sink, allow_missing_types)
    _check_routes(plp, glue, wiring, mapping, library, sink)
    return sink.diagnostics


def _check_types(glue: Glue, wiring: Wiring, sink: DiagnosticSink, allow_missing: bool) -> None:
    types, unavailable = import_types(glue)
    for channel, reason in unavailable.items():
        message = f"{channel.kind.value} {channel.name}: {reason}"
        if allow_missing:
            sink.warning(
                channel.line,
                message + "; generated anyway (--allow-missing-types): actions that need it fail at run time",
            )
        else:
            sink.error(channel.line, message + " (--allow-missing-types generates anyway)")
    for location in glue.parameter_locations:
        if location.field is None or location.channel not in types:
            continue
        declared = _group(location.parameter.name, wiring)
        part = location.part(declared) if declared is not None else None
        if part is None:
            continue
        _check_path(
            types[location.channel], part, location.field.path, location.field.line or location.line, sink
        )
    for trigger in wiring.triggers:
        if trigger.channel in types:
            for constant in trigger.constants:
                _check_path(types[trigger.channel], trigger.part, constant.path, constant.line, sink)
    stop = wiring.stop
    if stop is not None and stop.channel in types and not transport(stop.channel).stopped_by_cancelling:
        sent = Trigger(stop.channel).part  # what the dispatcher sends: a message or a request
        for constant in stop.field_values:
            _check_path(types[stop.channel], sent, constant.path, constant.line, sink)


def _group(name: str, wiring: Wiring) -> ParameterGroup | None:
    routes = [*wiring.readings, *wiring.unrouted, *(w for t in wiring.triggers for w in t.writings)]
    return next((r.parameter.group for r in routes if r.parameter.name == name), None)


def _check_path(types, part, path, line: int, sink: DiagnosticSink) -> None:
    try:
        field_type(types.part_class(part), path)
    except MessageTypeError as error:
        sink.error(line, f"field '{path}' of the {part.value} of {types.channel.name}: {error}")


def _check_routes(
    plp: PLP, glue: Glue, wiring: Wiring, mapping: ActionMapping, library: Library, sink: DiagnosticSink
) -> None:
    for route in wiring.unrouted:
        if route.parameter.group is ParameterGroup.EXECUTION:
            where = ", ".join(t.channel.name for t in wiring.triggers) or "nothing"
            sink.error(
                route.location.line,
                f"execution parameter '{route.parameter.ref}' is located in the "
                f"{route.part.value} of {route.channel.name}, but the module is started "
                f"by {where}: it would never be sent",
            )
        else:
            sink.error(
                route.location.line,
                f"'{route.parameter.ref}' is located in the {route.part.value} of "
                f"{route.channel.kind.value} {route.channel.name}, which the dispatcher does "
                "not call: it can read a topic, or what its own trigger answers",
            )
    constants = {c.path for t in wiring.triggers for c in t.constants}
    outputs = {p.name for other in library.plps.values() for p in other.output_parameters}
    for parameter in plp.execution_parameters:
        routes = wiring.routes_of(parameter)
        if not routes:
            # A planning argument the module does not take (the robot's origin room of a
            # navigation) is fine: it comes with the dispatch, and validation already warns.
            if glue.location(parameter.ref) is None and mapping.parameter(parameter.name) is None:
                sink.error(
                    glue.line,
                    f"execution parameter '{parameter.ref}' of {plp.name} (line "
                    f"{parameter.line} of {plp.source}) has no "
                    f"parameter_location and is not a parameter of action "
                    f"{mapping.action_name}: nothing sets it and the module "
                    "cannot receive it",
                )
            continue
        if mapping.parameter(parameter.name) is not None or parameter.name in outputs:
            continue
        if any(r.location.field is not None and r.location.field.path in constants for r in routes):
            continue
        sink.error(
            routes[0].location.line,
            f"execution parameter '{parameter.ref}' has no way to be set: it is not a "
            f"parameter of action {mapping.action_name}, no PLP of the library outputs a "
            "value of that name, and the trigger sets no constant for it",
        )
    if not wiring.triggers and plp.execution_parameters:
        sink.error(
            glue.line, f"nothing starts {plp.name}: locate its execution parameters or add a <trigger>"
        )


# ---------------------------------------------------------------- rendering


class UnrenderableText(ValueError):
    """A value a generated file cannot hold as plain data."""


# Every ``{{ }}`` of a template goes through its file kind's ``finalize``, which writes the value as
# data of that language (or refuses it), so no slot can paste text in raw.  Text the generator
# composed itself as code of that language (a roslaunch substitution, a comment made inert by a
# filter) comes as Markup and is written as it is.  Docstrings and comments have no escapes: their
# slots take the ``docstring``/``comment`` filter, a one-line printable rendition without the
# characters that could end them.


def _python_literal(value: object) -> Markup:
    if isinstance(value, Markup):
        return value
    if isinstance(value, str):
        return Markup(json.dumps(value))  # a valid Python literal: only \", \\, \n-style and \uXXXX escapes
    if isinstance(value, bool) or (isinstance(value, (int, float)) and math.isfinite(value)):
        return Markup(repr(value))
    raise UnrenderableText(f"{value!r} is not a string, a boolean or a finite number")


def _docstring_lines(value: object) -> Markup:
    lines = [value] if isinstance(value, str) else list(value)  # type: ignore[call-overload]
    return Markup("\n".join(inert_line(str(line), '"\\') for line in lines))


def _xml_escaped(text: str) -> str:
    try:
        return xml_escaped(text)
    except NotXMLText as error:
        raise UnrenderableText(str(error)) from None


def _launch_escaped(text: str) -> str:
    """``text`` for roslaunch to read as it is: roslaunch resolves ``$(...)`` in every attribute and
    has no escape for ``$``, so text holding one is refused."""
    if "$" in text:
        raise UnrenderableText(
            f'{text!r} holds a "$", which roslaunch would read as a substitution such as $(eval ...)'
        )
    return _xml_escaped(text)


def _text(value: object) -> str:
    if not isinstance(value, (str, Path)):
        raise UnrenderableText(f"{value!r} is not text")
    return str(value)


def _xml_text(value: object) -> Markup:
    return value if isinstance(value, Markup) else Markup(_xml_escaped(_text(value)))


def _launch_text(value: object) -> Markup:
    return value if isinstance(value, Markup) else Markup(_launch_escaped(_text(value)))


_CMAKE_WORD = re.compile(r"[A-Za-z0-9_.+/-]+")


def _cmake_word(value: object) -> Markup:
    if isinstance(value, Markup):
        return value
    if not isinstance(value, str) or _CMAKE_WORD.fullmatch(value) is None:
        raise UnrenderableText(f"{value!r} is not a plain CMake word (letters, digits, _ . + / -)")
    return Markup(value)


_FILE_KINDS = {
    ".py.j2": (_python_literal, {"docstring": _docstring_lines}),
    ".launch.j2": (_launch_text, {"comment": lambda text: Markup(xml_comment_text(str(text), "$"))}),
    ".xml.j2": (_xml_text, {"comment": lambda text: Markup(xml_comment_text(str(text)))}),
    ".txt.j2": (_cmake_word, {"comment": lambda text: Markup(inert_line(str(text)))}),
}


@functools.cache
def _environment(kind: str) -> jinja2.Environment:
    finalize, filters = _FILE_KINDS[kind]
    environment = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR)),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
        # Autoescape only so that macros and filters hand back Markup, which finalize keeps.
        autoescape=True,
        finalize=finalize,
    )
    environment.filters.update(filters)
    return environment


def render_template(name: str, **slots: object) -> str:
    """Renders the template ``name`` with the escaping of its file kind (its last two suffixes)."""
    kind = next(k for k in _FILE_KINDS if name.endswith(k))
    return _environment(kind).get_template(name).render(**slots)


def _relative(target: Path, start: Path) -> str:
    """``target`` from ``start``: relative when they share a folder below the root (the output
    moves with its project), else absolute."""
    target, start = target.resolve(), start.resolve()
    if os.path.commonpath([target, start]) == target.anchor:
        return str(target)
    return os.path.relpath(target, start)


_PACKAGE_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")  # what rospack finds, old upper-case names too
CATKIN_PACKAGE_NAME = re.compile(r"[a-z][a-z0-9_]*")  # REP 144, for the package plp generate writes


def _package_of(target: Path) -> tuple[str, str] | None:
    """The catkin package ``target`` lies in (the nearest folder above it with a package.xml) and
    the path inside it; None outside a package or when the manifest's name is not a package name."""
    target = target.resolve()
    for folder in (target, *target.parents):
        manifest = folder / "package.xml"
        if manifest.is_file():
            match = re.search(r"<name>\s*([^<\s]+)\s*</name>", manifest.read_text(encoding="utf-8"))
            if match is None or _PACKAGE_NAME.fullmatch(match.group(1)) is None:
                return None
            return match.group(1), target.relative_to(folder).as_posix()
    return None


def package_location(target: Path) -> str | None:
    """``$(find pkg)/sub/dir`` when ``target`` lies in a catkin package, so that the generated files
    keep finding it wherever they are moved."""
    found = _package_of(target)
    if found is None:
        return None
    package, inside = found
    return f"$(find {package})" + (f"/{inside}" if inside != "." else "")


def _location(target: Path, start: Path) -> str:
    """How a generated file names ``target``: by its package, else relative to ``start``."""
    return package_location(target) or _relative(target, start)


def _from_launch(target: Path, launch_dir: Path) -> Markup:
    """How the launch file names ``target``: after the generator's own substitution (``$(find
    pkg)`` or ``$(dirname)``) unless absolute, the path escaped for roslaunch."""
    found = _package_of(target)
    if found is not None:
        package, inside = found
        return Markup(f"$(find {package})" + (_launch_escaped(f"/{inside}") if inside != "." else ""))
    path = _relative(target, launch_dir)
    return Markup(_launch_escaped(path) if os.path.isabs(path) else "$(dirname)/" + _launch_escaped(path))


def _describe_trigger(wiring: Wiring) -> str:
    if not wiring.triggers:
        return "nothing (the dispatcher only watches)"
    parts = []
    for trigger in wiring.triggers:
        filled = ", ".join(f"{w.parameter.ref}" for w in trigger.writings)
        parts.append(
            f"{trigger.channel.kind.value} {trigger.channel.name} "
            f"({trigger.channel.type_name}){' with ' + filled if filled else ''}"
        )
    return "; ".join(parts)


def _describe_readings(wiring: Wiring) -> str:
    read = [f"{r.parameter.ref} from {r.channel.name}" for r in wiring.readings]
    return ", ".join(read) if read else "nothing"


def render_dispatcher(
    plp: PLP,
    mapping: ActionMapping,
    wiring: Wiring,
    script_dir: Path,
    plp_dir: Path,
    options: GenerateOptions,
    assumptions: Path | None,
) -> str:
    signature = " ".join([mapping.action_name, *(f"?{p.name}" for p in mapping.parameters)])
    compile_options = options.compile_options
    summary = [
        line
        for text in (
            f"Dispatched action: ({signature})",
            f"Starts the module: {_describe_trigger(wiring)}",
            f"Reads: {_describe_readings(wiring)}",
        )
        for line in textwrap.wrap(text, 96, subsequent_indent="    ")
    ]
    return render_template(
        "dispatcher.py.j2",
        kind=plp.kind.value,
        plp=plp.name,
        summary=summary,
        plp_dir=_location(plp_dir, script_dir),
        action=mapping.action_name,
        mode=compile_options.mode.value,
        temporal=compile_options.temporal,
        numeric=compile_options.numeric,
        domain_name=compile_options.domain_name,
        assumptions=_location(assumptions, script_dir) if assumptions is not None else "",
        timeout_quantile=options.timeouts.quantile,
        timeout_floor=options.timeouts.floor,
        default_timeout=options.timeouts.default,
        timeout_margin=options.timeouts.margin,
    )


def _verified(text: str, name: str) -> str:
    """Generated code must parse and hold no TODO outside its string literals, or it is a generator
    bug.  Literals hold the user's names and paths, which may say TODO; the templates' own text is
    held to the same rule by the tests."""
    ast.parse(text, filename=name)
    for token in tokenize.generate_tokens(io.StringIO(text).readline):
        if token.type != tokenize.STRING and "TODO" in token.string:
            raise AssertionError(f"generated {name} contains TODO at line {token.start[0]}")
    return text


def _dependencies(library: Library) -> list[str]:
    packages = set()
    for glue in library.glues.values():
        for imported in glue.imports:
            if imported.module:
                packages.add(imported.module.split(".")[0])
        for channel in glue.channels():
            resolved = glue.resolve_type(channel)
            if resolved is not None:
                packages.add(resolved.module.split(".")[0])
    return sorted(packages - {"plp_rosplan"})


def generate(
    plp_dir: str | Path, out_dir: str | Path, options: GenerateOptions = GenerateOptions()
) -> Generated:
    """Checks the library, then writes the dispatchers and the launch file (nothing on errors)."""
    plp_dir, out_dir = Path(plp_dir), Path(out_dir)
    refused = _option_diagnostics(options)
    library, diagnostics = survey([plp_dir])
    if has_errors(diagnostics) or not library.plps:
        if not library.plps and not has_errors(diagnostics):
            sink = DiagnosticSink(plp_dir)
            sink.error(0, "no PLP file in this folder")
            diagnostics = sink.diagnostics
        return Generated((), tuple(refused + list(diagnostics)))
    compilation: Compilation = compile_library(library, options.compile_options)
    found = refused + list(diagnostics) + [d for d in compilation.report.diagnostics if d.is_error]
    if not compilation.ok:
        return Generated((), tuple(sorted(set(found))))
    mapped = mappings(compilation)
    for name in sorted(library.plps):
        found += check_dispatcher(
            library.plps[name], library.glue_for(name), mapped[name], library, options.allow_missing_types
        )
    if options.problem_file:
        found += problem_diagnostics(
            library, compilation.domain, Path(options.problem_file), options.ros_parameters
        )
    found = sorted(set(found))
    if has_errors(found):
        return Generated((), tuple(found))
    try:
        files = _render_files(library, mapped, plp_dir, out_dir, options)
    except UnrenderableText as error:
        sink = DiagnosticSink(out_dir)
        sink.error(0, f"a generated file cannot hold a name or path: {error}")
        return Generated((), tuple(found + sink.diagnostics))
    return Generated(tuple(_write(files)), tuple(found))


def _option_diagnostics(options: GenerateOptions) -> list[Diagnostic]:
    sink = DiagnosticSink("--package")
    if options.package and CATKIN_PACKAGE_NAME.fullmatch(options.package) is None:
        sink.error(
            0,
            f"{shown(options.package)} is not a catkin package name: lower-case letters, digits "
            'and "_", starting with a letter (e.g. my_robot_dispatchers)',
        )
    return sink.diagnostics


def _assumptions_path(out_dir: Path, options: GenerateOptions) -> Path | None:
    if not options.compile_options.po:
        return None
    if options.assumptions_file:
        return Path(options.assumptions_file)
    return out_dir / ASSUMPTIONS_FILE


@dataclass(frozen=True)
class _File:
    path: Path
    text: str
    executable: bool = False


def _render_files(
    library: Library, mapped: dict[str, ActionMapping], plp_dir: Path, out_dir: Path, options: GenerateOptions
) -> list[_File]:
    """Every file to write, rendered before any is written, so a value no file can hold leaves
    nothing half written."""
    package = options.package
    script_dir = out_dir / "scripts" if package else out_dir
    launch_dir = out_dir / "launch" if package else out_dir
    assumptions = _assumptions_path(out_dir, options)
    files: list[_File] = []
    nodes: list[dict[str, object]] = []
    files_by_scope: dict[bool, list[Markup]] = {}  # per robot or not: the files a host node runs
    for name in sorted(library.plps):
        plp = library.plps[name]
        file_name = dispatcher_file_name(name)
        text = _verified(
            render_dispatcher(
                plp,
                mapped[name],
                wire(plp, library.glue_for(name)),
                script_dir,
                plp_dir,
                options,
                assumptions,
            ),
            file_name,
        )
        path = script_dir / file_name
        files.append(_File(path, text, executable=True))
        per_robot = is_templated(library.glue_for(name))
        from_launch = _from_launch(path, launch_dir)
        nodes.append(
            {
                "name": f"plp_{name}_dispatcher",
                "pkg": package or "plp_rosplan",
                "type": file_name if package else RUNNER,
                "args": "" if package else from_launch,
                "per_robot": per_robot,
            }
        )
        files_by_scope.setdefault(per_robot, []).append(from_launch)
    hosts = [
        {"per_robot": per_robot, "args": Markup("\n              ").join(scoped)}
        for per_robot, scoped in sorted(files_by_scope.items())
    ]
    launch = render_template(
        "dispatchers.launch.j2",
        plp_dir=plp_dir,
        nodes=nodes,
        hosts=hosts,
        launch_hint=f"{package} {LAUNCH_FILE}" if package else str(out_dir / LAUNCH_FILE),
        monitor_plp_dir=_from_launch(plp_dir, launch_dir),
        tables=Markup(" ").join(_from_launch(path, launch_dir) for path in library.message_tables()),
    )
    files.append(_File(launch_dir / LAUNCH_FILE, launch))
    if package:
        scripts = [f.path.name for f in files if f.path.suffix == ".py"]
        for template, target in (("package.xml.j2", "package.xml"), ("CMakeLists.txt.j2", "CMakeLists.txt")):
            text = render_template(
                template,
                package=package,
                plp_dir=plp_dir,
                dependencies=_dependencies(library),
                scripts=scripts,
            )
            files.append(_File(out_dir / target, text))
    return files


def _write(files: list[_File]) -> list[Path]:
    for file in files:
        file.path.parent.mkdir(parents=True, exist_ok=True)
        file.path.write_text(file.text, encoding="utf-8")
        if file.executable:
            file.path.chmod(file.path.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
    return [file.path for file in files]


def describe(generated: Generated) -> list[str]:
    """What ``plp generate`` prints."""
    lines = [str(d) for d in generated.diagnostics]
    if generated.ok:
        lines.append("wrote " + ", ".join(str(p) for p in generated.files))
    else:
        errors = sum(1 for d in generated.diagnostics if d.is_error)
        lines.append(f"plp generate: nothing written: {errors} error(s)")
    return lines
