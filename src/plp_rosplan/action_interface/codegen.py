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
to hold no TODO before it is written.
"""

from __future__ import annotations

import ast
import os
import re
import stat
import textwrap
from dataclasses import dataclass
from pathlib import Path

import jinja2

from plp_rosplan.action_interface.configure import import_types
from plp_rosplan.action_interface.problem_checks import ParameterNames, problem_diagnostics
from plp_rosplan.action_interface.templates import TEMPLATE_DIR
from plp_rosplan.compiler.compilation import ASSUMPTIONS_FILE, Compilation, compile_library
from plp_rosplan.compiler.mapping import ActionMapping, mappings
from plp_rosplan.compiler.options import CompileOptions
from plp_rosplan.plp.diagnostics import Diagnostic, DiagnosticSink, has_errors
from plp_rosplan.plp.glue import Glue
from plp_rosplan.plp.library_loader import Library, survey
from plp_rosplan.plp.plp_model import PLP, ParameterGroup
from plp_rosplan.plp.robot_scope import is_templated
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


def dispatcher_file_name(plp_name: str) -> str:
    return f"plp_{plp_name}_dispatcher.py"


# ---------------------------------------------------------------- checks


def check_dispatcher(
    plp: PLP, glue: Glue | None, mapping: ActionMapping, library: Library, allow_missing_types: bool
) -> list[Diagnostic]:
    """Every problem that would keep ``plp``'s generated dispatcher from working."""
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


def _environment() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR)),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
        autoescape=False,
    )


def _relative(target: Path, start: Path) -> str:
    """``target`` from ``start``: relative when they share a folder below the root (the output
    moves with its project), else absolute."""
    target, start = target.resolve(), start.resolve()
    if os.path.commonpath([target, start]) == target.anchor:
        return str(target)
    return os.path.relpath(target, start)


def package_location(target: Path) -> str | None:
    """``$(find pkg)/sub/dir`` when ``target`` lies in a catkin package (the nearest folder above it
    with a package.xml), so that the generated files keep finding it wherever they are moved."""
    target = target.resolve()
    for folder in (target, *target.parents):
        manifest = folder / "package.xml"
        if manifest.is_file():
            match = re.search(r"<name>\s*([^<\s]+)\s*</name>", manifest.read_text(encoding="utf-8"))
            if match is None:
                return None
            inside = target.relative_to(folder).as_posix()
            return f"$(find {match.group(1)})" + (f"/{inside}" if inside != "." else "")
    return None


def _location(target: Path, start: Path) -> str:
    """How a generated file names ``target``: by its package, else relative to ``start``."""
    return package_location(target) or _relative(target, start)


def _from_launch(target: Path, launch_dir: Path) -> str:
    path = _location(target, launch_dir)
    return path if os.path.isabs(path) or path.startswith("$(") else f"$(dirname)/{path}"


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
    summary = "\n".join(
        textwrap.fill(text, 96, subsequent_indent="    ")
        for text in (
            f"Dispatched action: ({signature})",
            f"Starts the module: {_describe_trigger(wiring)}",
            f"Reads: {_describe_readings(wiring)}",
        )
    )
    return (
        _environment()
        .get_template("dispatcher.py.j2")
        .render(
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
    )


def _verified(text: str, name: str) -> str:
    """Generated code must parse and hold no TODO, or it is a generator bug."""
    ast.parse(text, filename=name)
    if "TODO" in text:
        raise AssertionError(f"generated {name} contains TODO")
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
    library, diagnostics = survey([plp_dir])
    if has_errors(diagnostics) or not library.plps:
        if not library.plps and not has_errors(diagnostics):
            sink = DiagnosticSink(plp_dir)
            sink.error(0, "no PLP file in this folder")
            diagnostics = sink.diagnostics
        return Generated((), tuple(diagnostics))
    compilation: Compilation = compile_library(library, options.compile_options)
    found = list(diagnostics) + [d for d in compilation.report.diagnostics if d.is_error]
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
    return Generated(tuple(_write(library, mapped, plp_dir, out_dir, options)), tuple(found))


def _assumptions_path(out_dir: Path, options: GenerateOptions) -> Path | None:
    if not options.compile_options.po:
        return None
    if options.assumptions_file:
        return Path(options.assumptions_file)
    return out_dir / ASSUMPTIONS_FILE


def _write(
    library: Library, mapped: dict[str, ActionMapping], plp_dir: Path, out_dir: Path, options: GenerateOptions
) -> list[Path]:
    package = options.package
    script_dir = out_dir / "scripts" if package else out_dir
    launch_dir = out_dir / "launch" if package else out_dir
    script_dir.mkdir(parents=True, exist_ok=True)
    launch_dir.mkdir(parents=True, exist_ok=True)
    assumptions = _assumptions_path(out_dir, options)
    written: list[Path] = []
    nodes: list[dict[str, object]] = []
    files_by_scope: dict[bool, list[str]] = {}  # per robot or not: the files a host node runs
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
        path.write_text(text, encoding="utf-8")
        path.chmod(path.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
        written.append(path)
        per_robot = is_templated(library.glue_for(name))
        from_launch = _from_launch(path, launch_dir)
        nodes.append(
            {
                "name": f"plp_{name}_dispatcher",
                "pkg": package or "plp_rosplan",
                "type": file_name if package else RUNNER,
                "args": "" if package else f' args="{from_launch}"',
                "per_robot": per_robot,
            }
        )
        files_by_scope.setdefault(per_robot, []).append(from_launch)
    hosts = [
        {"per_robot": per_robot, "args": "\n              ".join(files)}
        for per_robot, files in sorted(files_by_scope.items())
    ]
    environment = _environment()
    launch = environment.get_template("dispatchers.launch.j2").render(
        plp_dir=plp_dir,
        nodes=nodes,
        hosts=hosts,
        launch_hint=f"{package} {LAUNCH_FILE}" if package else str(out_dir / LAUNCH_FILE),
        monitor_plp_dir=_from_launch(plp_dir, launch_dir),
        tables=" ".join(
            dict.fromkeys(
                _from_launch(table.path, launch_dir)
                for glue in library.glues.values()
                for table in glue.message_tables
            )
        ),
    )
    launch_path = launch_dir / LAUNCH_FILE
    launch_path.write_text(launch, encoding="utf-8")
    written.append(launch_path)
    if package:
        for template, target in (("package.xml.j2", "package.xml"), ("CMakeLists.txt.j2", "CMakeLists.txt")):
            path = out_dir / target
            path.write_text(
                environment.get_template(template).render(
                    package=package,
                    plp_dir=plp_dir,
                    dependencies=_dependencies(library),
                    scripts=[p.name for p in written if p.suffix == ".py"],
                ),
                encoding="utf-8",
            )
            written.append(path)
    return written


def describe(generated: Generated) -> list[str]:
    """What ``plp generate`` prints."""
    lines = [str(d) for d in generated.diagnostics]
    if generated.ok:
        lines.append("wrote " + ", ".join(str(p) for p in generated.files))
    else:
        errors = sum(1 for d in generated.diagnostics if d.is_error)
        lines.append(f"plp generate: nothing written: {errors} error(s)")
    return lines
