"""A PLP library as a PDDL domain and problem template, and writing them out.

PLPs are compiled in name order and every declaration is sorted, so the same library always gives
the same bytes, whatever the file names or the order the loader met them in.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

from plp_rosplan.compiler import emit, naming
from plp_rosplan.compiler.actions import ActionSchema, build_schema
from plp_rosplan.compiler.assumption_file import write_assumptions
from plp_rosplan.compiler.findings import Report
from plp_rosplan.compiler.knowledge import is_world_predicate, know_schema
from plp_rosplan.compiler.options import CompileOptions
from plp_rosplan.compiler.po_problem import po_problem
from plp_rosplan.compiler.predicate_labels import DeclaredSignatures, read_declarations
from plp_rosplan.compiler.robot_resources import with_robot_locks
from plp_rosplan.compiler.scope import Declarations
from plp_rosplan.compiler.vocabulary import build_vocabulary
from plp_rosplan.pddl.model import Domain, Problem, Signature, Variable
from plp_rosplan.pddl.writer import write_domain, write_problem
from plp_rosplan.plp.expression_tree import Name
from plp_rosplan.plp.library_loader import Library
from plp_rosplan.plp.plp_model import PLP, Concurrency
from plp_rosplan.plp.value_sources import SourceKind, source_uses

DOMAIN_FILE = "domain.pddl"
TEMPLATE_FILE = "problem_template.pddl"
PROBLEM_FILE = "problem.pddl"
ASSUMPTIONS_FILE = "assumptions.json"


@dataclass(frozen=True)
class Compilation:
    options: CompileOptions
    domain: Domain
    template: Problem
    schemas: tuple[ActionSchema, ...]  # as the PLPs say, before the PO knowledge translation
    report: Report

    @property
    def ok(self) -> bool:
        return not self.report.has_errors


def _mutex_partners(plps: Mapping[str, PLP], report: Report) -> dict[str, tuple[str, ...]]:
    """For each PLP, the modules that may not run while it runs (the relation is symmetric)."""
    partners: dict[str, set[str]] = {name: set() for name in plps}
    for name in sorted(plps):
        plp = plps[name]
        for module in plp.concurrent_modules:
            if module.concurrency_type is not Concurrency.MUTEX:
                continue
            if module.name not in plps:
                report.warning(
                    plp,
                    module.line,
                    f"mutex module '{module.name}' is not in the library; the exclusion is not planned",
                )
                continue
            partners[name].add(module.name)
            partners[module.name].add(name)
        if plp.complete_mutex:
            for other in plps:
                if other != name:
                    partners[name].add(other)
                    partners[other].add(name)
    return {name: tuple(sorted(found)) for name, found in partners.items()}


def _check_names(schemas: list[ActionSchema], declarations: Declarations, report: Report) -> None:
    seen: dict[str, ActionSchema] = {}
    for schema in schemas:
        first = seen.setdefault(schema.name, schema)
        if first is not schema:
            report.error(
                schema.plp,
                schema.plp.line,
                f"PLPs '{first.plp.name}' and "
                f"'{schema.plp.name}' are both the action "
                f"'{schema.name}' in PDDL; rename one",
            )
    for name in declarations.functions.names():
        plp, line = declarations.functions.first_use(name)
        if name in declarations.predicates:
            report.error(plp, line, f"'{name}' is used both as a fact and as a number; use two names")
        else:
            report.warning(
                plp,
                line,
                f"numeric fluent '{name}' has no value in the template: give "
                f"it one in the problem's :init, e.g. (= ({name} ...) 0)",
            )


def _predicates(
    declarations: Declarations, options: CompileOptions, labelled: DeclaredSignatures, report: Report
) -> list[Signature]:
    declared = []
    for signature in declarations.predicates.declarations(labelled, report):
        declared.append(signature)
        if options.po and is_world_predicate(signature.name):
            declared.append(replace(signature, name=naming.know_true(signature.name)))
            declared.append(replace(signature, name=naming.know_false(signature.name)))
    return declared


def _declare_glue_functions(library: Library, declarations: Declarations, report: Report) -> None:
    """The KB functions a glue reads (``x_of(destination)``) are declared, so that the KB accepts
    their values: one argument per PLP parameter, typed as the parameter."""
    for name in sorted(library.plps):
        plp, glue = library.plps[name], library.glue_for(name)
        if glue is None or glue.trigger is None:
            continue
        for value in glue.trigger.field_values:
            for use in source_uses(value.value, plp.declared_names):
                if use.kind is not SourceKind.KB_FUNCTION:
                    continue
                parameters = [plp.parameter(a.name) if isinstance(a, Name) else None for a in use.args]
                if all(p is not None for p in parameters):
                    declarations.functions.use(
                        use.name,
                        tuple(Variable(f"?{p.name}") for p in parameters if p is not None),
                        tuple(declarations.object_type(p.type) for p in parameters if p is not None),
                        plp,
                        value.line,
                        report,
                    )


def compile_library(
    library: Library | Mapping[str, PLP], options: CompileOptions = CompileOptions()
) -> Compilation:
    """The domain and template of ``library``; check ``compilation.ok`` before using them."""
    plps = dict(library.plps if isinstance(library, Library) else library)
    report = Report()
    vocabulary = build_vocabulary(plps)
    declarations = Declarations()
    partners = _mutex_partners(plps, report)
    schemas = [
        build_schema(plps[name], vocabulary, declarations, report, options, partners[name])
        for name in sorted(plps)
    ]
    if isinstance(library, Library):
        _declare_glue_functions(library, declarations, report)
    _check_names(schemas, declarations, report)
    labelled, problems = read_declarations(plps)
    for problem in problems:
        report.error_in(str(problem.file), problem.line, problem.message)
    emitted = [know_schema(s, report) for s in schemas] if options.po else schemas
    actions = [emit.durative_action(s) if options.temporal else emit.classical_action(s) for s in emitted]
    domain = emit.domain(
        options.domain_name,
        actions,
        declarations.types,
        declarations.constants,
        _predicates(declarations, options, labelled, report),
        declarations.functions.declarations(labelled, report),
    )
    locks = [lock for s in schemas for lock in (s.lock, *s.resources) if lock]
    return Compilation(options, domain, emit.problem_template(domain, locks), tuple(schemas), report)


def complete_problem(template: Problem, problem: Problem) -> Problem:
    """The user's problem with what the template adds: its facts and function values (locks,
    ``(= (total-cost) 0)``) where the user did not state them, and its metric if the user has none."""
    stated = {fact.atom for fact in problem.facts}
    valued = {function.term for function in problem.functions}
    return replace(
        problem,
        facts=[*problem.facts, *(f for f in template.facts if f.atom not in stated)],
        functions=[*problem.functions, *(f for f in template.functions if f.term not in valued)],
        goal=problem.goal if problem.goal is not None else template.goal,
        metric=problem.metric or template.metric,
    )


def write_outputs(
    compilation: Compilation,
    out_dir: str | Path,
    problem: Problem | None = None,
    assume: Mapping[str, bool] = {},
) -> list[Path]:
    """Writes the domain and the template, and ``problem.pddl``: the user's ``problem`` completed
    (:func:`complete_problem`), at knowledge level in PO mode (where the template stands in for a
    missing problem) with ``assumptions.json``.  Returns the files written."""
    out = Path(out_dir)
    texts = {
        DOMAIN_FILE: write_domain(compilation.domain),
        TEMPLATE_FILE: write_problem(compilation.template),
    }
    completed = complete_problem(compilation.template, problem) if problem is not None else None
    if completed is not None:
        completed = with_robot_locks(compilation.domain, completed)
    if compilation.options.po:
        knowledge_problem, assumptions = po_problem(
            compilation.domain, list(compilation.schemas), completed or compilation.template, assume
        )
        texts[PROBLEM_FILE] = write_problem(knowledge_problem)
        texts[ASSUMPTIONS_FILE] = write_assumptions(assumptions)
    elif completed is not None:
        texts[PROBLEM_FILE] = write_problem(completed)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in texts.items():
        path = out / name
        path.write_text(text, encoding="utf-8")
        written.append(path)
    return written
