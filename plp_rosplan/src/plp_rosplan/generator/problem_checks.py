"""Checks of a library against a problem before anything runs (``plp generate|validate --problem FILE``).

For every glue ``field_value`` that looks a value up by a PDDL argument (see
:mod:`plp_rosplan.plp.value_sources`), every object of the problem that the argument can take (its
PLP parameter's type, subtypes included, constants of the domain too) must have that value:

- ``stored(p)`` with ``<message_table>``s: an entry in one of the tables (without a table the
  value may come from another module at run time, and nothing is said);
- a KB function ``f(p)``: ``(= (f obj) v)`` in the problem's ``:init``.

- ``ros_param('/waypoints', p, 'x')``: when the caller knows the parameters (``--parameters FILE``, a
  file as ``rosparam load`` takes), ``/waypoints/<obj>/x`` must be set; otherwise they are only
  known on the running system and are not checked.

Each missing value is one error at the first field_value's line that reads it, naming the object,
where the problem declares it, the table (or the parameters) and every field that reads it.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from plp_rosplan.pddl.model import Domain, PDDLError, Problem
from plp_rosplan.pddl.reader import read_problem_file
from plp_rosplan.plp.diagnostics import Diagnostic, DiagnosticSink
from plp_rosplan.plp.glue import Glue
from plp_rosplan.plp.library_loader import Library
from plp_rosplan.plp.message_table import Table, TableError, read_table
from plp_rosplan.plp.plp_model import PLP
from plp_rosplan.plp.value_sources import (
    SourceKind,
    SourceUse,
    argument_parameter,
    constant_text,
    ros_parameter_name,
    source_uses,
)


def _descendants(domain: Domain, type_name: str) -> set[str]:
    found = {type_name}
    grew = True
    while grew:
        more = {t.name for t in domain.types if t.type in found} - found
        found |= more
        grew = bool(more)
    return found


def objects_of_type(domain: Domain, problem: Problem, type_name: str) -> list[str]:
    types = _descendants(domain, type_name)
    named = [*domain.constants, *problem.objects]
    return list(dict.fromkeys(o.name for o in named if o.type in types or type_name == "object"))


def _object_lines(problem_path: Path) -> dict[str, int]:
    """Where each object is first named in the problem file (lower case)."""
    lines: dict[str, int] = {}
    try:
        text = problem_path.read_text(encoding="utf-8")
    except OSError:
        return lines
    for number, line in enumerate(text.splitlines(), 1):
        for word in re.findall(r"[A-Za-z][\w-]*", line.split(";")[0]):
            lines.setdefault(word.lower(), number)
    return lines


ParameterNames = Callable[[str], bool]  # is this ROS parameter set?


def check_problem(
    library: Library,
    domain: Domain,
    problem: Problem,
    problem_path: Path,
    ros_parameters: ParameterNames | None = None,
) -> list[Diagnostic]:
    found: list[Diagnostic] = []
    where = _object_lines(problem_path)
    values = {
        (f.term.name, tuple(str(getattr(a, "name", a)).lower() for a in f.term.args))
        for f in problem.functions
    }
    for name in sorted(library.plps):
        plp, glue = library.plps[name], library.glue_for(name)
        if glue is None or glue.trigger is None:
            continue
        sink = DiagnosticSink(glue.source or f"{name} glue")
        tables = _tables(glue, sink)
        # One missing value is one error however many fields read it.
        missing: dict[tuple[SourceKind, str, str], _Missing] = {}
        for value in glue.trigger.field_values:
            for use in source_uses(value.value, plp.declared_names):
                for obj, parameter in _objects(plp, domain, problem, use):
                    absent = ""
                    if use.kind is SourceKind.MESSAGE_STORE and glue.message_tables:
                        absent = "" if any(t.entry(obj) is not None for t in tables) else obj
                    elif use.kind is SourceKind.KB_FUNCTION:
                        absent = "" if (use.name, (obj.lower(),)) in values else obj
                    elif use.kind is SourceKind.ROS_PARAMETER and ros_parameters is not None:
                        named = _ros_parameter(use, parameter, obj)
                        absent = named if named is not None and not ros_parameters(named) else ""
                    if absent:
                        entry = missing.setdefault((use.kind, use.name, obj), _Missing(value.line, parameter))
                        entry.fields.append(str(value.path))
                        entry.names.append(absent)
        for (kind, source, obj), entry in missing.items():
            shown = f"object '{obj}' ({problem_path}:{where.get(obj.lower(), 0)})"
            readers = _readers(entry.fields)
            if kind is SourceKind.MESSAGE_STORE:
                files = " or ".join(str(t.path) for t in glue.message_tables)
                message = (
                    f"{shown} has no entry in {files}, which {readers} as stored({entry.parameter}): "
                    f"add '{obj}:' to the table"
                )
            elif kind is SourceKind.ROS_PARAMETER:
                names = _listed(entry.names)
                message = (
                    f"{shown} has no ROS parameter {names}, which {readers}: set it (a <param> or "
                    "<rosparam> in the launch file, and in the --parameters file)"
                )
            else:
                message = (
                    f"{shown} has no value of ({source} {obj}) in the problem's :init, which {readers}: "
                    f"add (= ({source} {obj}) VALUE)"
                )
            sink.error(entry.line, message)
        found += sink.diagnostics
    return found


@dataclass
class _Missing:
    line: int
    parameter: str
    fields: list[str] = field(default_factory=list)
    names: list[str] = field(default_factory=list)


def _ros_parameter(use: SourceUse, parameter: str, obj: str) -> str | None:
    """The parameter name ``use`` reads for ``obj``, when every other part of it is a constant."""
    parts = []
    for arg in use.args:
        text = obj if argument_parameter(arg) == parameter else constant_text(arg)
        if text is None:
            return None
        parts.append(text)
    return ros_parameter_name(tuple(parts))


def problem_diagnostics(
    library: Library, domain: Domain, path: Path, ros_parameters: ParameterNames | None = None
) -> list[Diagnostic]:
    """:func:`check_problem` for the problem file at ``path``; a file that does not read is one error."""
    try:
        problem = read_problem_file(str(path), domain)
    except (PDDLError, OSError) as error:
        sink = DiagnosticSink(path)
        sink.error(getattr(error, "line", 0), getattr(error, "message", str(error)))
        return sink.diagnostics
    return check_problem(library, domain, problem, path, ros_parameters)


class ParametersFileError(ValueError):
    """A ``--parameters`` file that does not read (the message names the file and line)."""


def parameters_in_file(path: Path) -> ParameterNames:
    """The parameters a YAML file sets as ``rosparam load FILE`` would (names from the root)."""
    try:
        loaded = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise ParametersFileError(f"{path}: {error.strerror or error}") from error
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        raise ParametersFileError(f"{path}{line}: not YAML: {getattr(error, 'problem', error)}") from error

    def is_set(name: str) -> bool:
        node: Any = loaded
        for part in name.strip("/").split("/"):
            if not isinstance(node, dict) or part not in node:
                return False
            node = node[part]
        return True

    return is_set


def _listed(items: list[str]) -> str:
    unique = list(dict.fromkeys(items))
    return ", ".join(unique[:-1]) + f" and {unique[-1]}" if len(unique) > 1 else unique[0]


def _readers(fields: list[str]) -> str:
    named = [f"'{f}'" for f in dict.fromkeys(fields)]
    if len(named) == 1:
        return f"field_value {named[0]} reads"
    return f"field_values {_listed(named)} read"


def _tables(glue: Glue, sink: DiagnosticSink) -> list[Table]:
    tables = []
    for declared in glue.message_tables:
        try:
            tables.append(read_table(declared.path))
        except (TableError, OSError) as error:
            sink.error(declared.line, f"message_table: {error}")
    return tables


def _objects(plp: PLP, domain: Domain, problem: Problem, use: SourceUse) -> Iterable[tuple[str, str]]:
    """The objects a lookup by one PDDL argument can be asked about, with the parameter that names
    them (a ROS parameter name may have constant parts too)."""
    named = [n for n in map(argument_parameter, use.args) if n is not None]
    if len(named) != 1 or (use.kind is not SourceKind.ROS_PARAMETER and len(use.args) != 1):
        return ()
    parameter = plp.parameter(named[0])
    if parameter is None or parameter not in plp.execution_parameters or not parameter.type:
        return ()
    return ((obj, parameter.name) for obj in objects_of_type(domain, problem, parameter.type))
