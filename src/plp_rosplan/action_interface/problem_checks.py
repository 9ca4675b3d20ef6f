"""Checks of a library against a problem before anything runs (``plp generate --problem FILE``).

For every glue ``field_value`` that looks a value up by a PDDL argument (see
:mod:`plp_rosplan.plp.value_sources`), every object of the problem that the argument can take (its
PLP parameter's type, subtypes included, constants of the domain too) must have that value:

- ``stored(p)`` with ``<message_table>``s: an entry in one of the tables (without a table the
  value may come from another module at run time, and nothing is said);
- a KB function ``f(p)``: ``(= (f obj) v)`` in the problem's ``:init``.

ROS parameters are only known on the running system and are not checked.  Each missing value is one
error at the first field_value's line that reads it, naming the object, where the problem declares
it, the table and every field that reads it.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from pathlib import Path

from plp_rosplan.pddl.model import Domain, Problem
from plp_rosplan.plp.diagnostics import Diagnostic, DiagnosticSink
from plp_rosplan.plp.glue import Glue
from plp_rosplan.plp.library_loader import Library
from plp_rosplan.plp.message_table import Table, TableError, read_table
from plp_rosplan.plp.plp_model import PLP
from plp_rosplan.plp.value_sources import SourceKind, SourceUse, argument_parameter, source_uses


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


def check_problem(library: Library, domain: Domain, problem: Problem, problem_path: Path) -> list[Diagnostic]:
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
        # One missing value is one error however many fields read it: (kind, source, object) ->
        # the first line, the parameter and the fields.
        missing: dict[tuple[SourceKind, str, str], tuple[int, str, list[str]]] = {}
        for value in glue.trigger.field_values:
            for use in source_uses(value.value, plp.declared_names):
                for obj, parameter in _objects(plp, domain, problem, use):
                    if use.kind is SourceKind.MESSAGE_STORE and glue.message_tables:
                        absent = not any(t.entry(obj) is not None for t in tables)
                    elif use.kind is SourceKind.KB_FUNCTION:
                        absent = (use.name, (obj.lower(),)) not in values
                    else:
                        continue
                    if absent:
                        line, _, fields = missing.setdefault(
                            (use.kind, use.name, obj), (value.line, parameter, [])
                        )
                        fields.append(str(value.path))
        for (kind, source, obj), (line, parameter, fields) in missing.items():
            shown = f"object '{obj}' ({problem_path}:{where.get(obj.lower(), 0)})"
            readers = _readers(fields)
            if kind is SourceKind.MESSAGE_STORE:
                files = " or ".join(str(t.path) for t in glue.message_tables)
                sink.error(
                    line,
                    f"{shown} has no entry in {files}, which {readers} as stored({parameter}): "
                    f"add '{obj}:' to the table",
                )
            else:
                sink.error(
                    line,
                    f"{shown} has no value of ({source} {obj}) in the problem's :init, which {readers}: "
                    f"add (= ({source} {obj}) VALUE)",
                )
        found += sink.diagnostics
    return found


def _readers(fields: list[str]) -> str:
    if len(fields) == 1:
        return f"field_value '{fields[0]}' reads"
    named = [f"'{f}'" for f in dict.fromkeys(fields)]
    return f"field_values {', '.join(named[:-1])} and {named[-1]} read"


def _tables(glue: Glue, sink: DiagnosticSink) -> list[Table]:
    tables = []
    for declared in glue.message_tables:
        try:
            tables.append(read_table(declared.path))
        except (TableError, OSError) as error:
            sink.error(declared.line, f"message_table: {error}")
    return tables


def _objects(plp: PLP, domain: Domain, problem: Problem, use: SourceUse) -> Iterable[tuple[str, str]]:
    """The objects a one-argument lookup can be asked about, with the parameter that names them."""
    if len(use.args) != 1:
        return ()
    name = argument_parameter(use.args[0])
    parameter = plp.parameter(name) if name is not None else None
    if parameter is None or parameter not in plp.execution_parameters or not parameter.type:
        return ()
    return ((obj, parameter.name) for obj in objects_of_type(domain, problem, parameter.type))
