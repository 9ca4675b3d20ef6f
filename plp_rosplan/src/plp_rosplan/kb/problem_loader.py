"""Turns a parsed PDDL problem into KB items, as ROSPlan's problem loading does.

* ``:objects`` become instances of their declared type, in file order;
* ``:init`` atoms become FACTs (``(not p)`` negative), ``(= (f a) v)`` FUNCTIONs, all stamped ``now``;
  ``(at T lit)`` becomes timed knowledge at ``now + T`` that fires later;
* ``:goal`` is flattened: conjunctions descended, atoms become FACT goals (negative under an odd
  number of ``not``), comparisons INEQUALITY goals.  Like ROSPlan, ``or``/``imply``/quantified goals
  are walked as if conjunctive; that loses meaning, so each is reported in the returned warnings;
* ``:metric`` becomes the EXPRESSION item, its time left 0 as ROSPlan leaves it;
* a contingent ``(oneof p q ...)`` of ``:init`` becomes a one-of constraint of FACTs.

Values are keyed by the predicate's (or function's) declared parameter names without ``?``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import cast

from plp_rosplan.kb.items import EXPRESSION, FACT, FUNCTION, INEQUALITY, INSTANCE, KnowledgeItem
from plp_rosplan.pddl.model import (
    And,
    Atom,
    Comparison,
    Domain,
    Exists,
    Forall,
    Formula,
    FunctionTerm,
    Imply,
    InitFact,
    InitFunction,
    Not,
    Or,
    Problem,
    Term,
    Timed,
)
from plp_rosplan.pddl.rosplan_formulas import FormulaRef, comparison_inequality, expression_tokens
from plp_rosplan.pddl.walk import children

_NS = 1_000_000_000


@dataclass
class ProblemItems:
    instances: list[KnowledgeItem] = field(default_factory=list)
    knowledge: list[KnowledgeItem] = field(default_factory=list)  # facts, functions, timed (future)
    goals: list[KnowledgeItem] = field(default_factory=list)
    metric: KnowledgeItem | None = None
    oneof: list[list[KnowledgeItem]] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def problem_items(domain: Domain, problem: Problem, now: int) -> ProblemItems:
    labels = _Labels(domain)
    out = ProblemItems()
    out.instances = [
        KnowledgeItem(INSTANCE, now, instance_type=o.type, instance_name=o.name) for o in problem.objects
    ]
    for fact in problem.facts:
        out.knowledge.append(labels.fact_item(fact, now))
    for value in problem.functions:
        out.knowledge.append(labels.function_item(value, now))
    for timed in problem.timed:
        stamp = now + round(timed.time * _NS)
        item = timed.item
        out.knowledge.append(
            labels.fact_item(item, stamp) if isinstance(item, InitFact) else labels.function_item(item, stamp)
        )
    for atoms in problem.oneof:
        out.oneof.append([labels.fact_item(InitFact(atom), 0) for atom in atoms])
    if problem.goal is not None:
        labels.goals(problem.goal, False, out)
    if problem.metric is not None:
        out.metric = KnowledgeItem(
            EXPRESSION,
            0,  # ROSPlan's metric item keeps its default time, which state/metric returns
            optimization=problem.metric.optimization,
            expr=expression_tokens(problem.metric.expr, labels.function_ref, uminus_as_sub_zero=True),
        )
    return out


class _Labels:
    def __init__(self, domain: Domain):
        self.predicates = {p.name: tuple(x.name.lstrip("?") for x in p.params) for p in domain.predicates}
        self.functions = {f.name: tuple(x.name.lstrip("?") for x in f.params) for f in domain.functions}

    def values(
        self, table: dict[str, tuple[str, ...]], name: str, args: Sequence[Term]
    ) -> tuple[tuple[str, str], ...]:
        labels = table.get(name, ())
        return tuple((labels[i] if i < len(labels) else "", arg.name) for i, arg in enumerate(args))

    def fact_item(self, fact: InitFact, stamp: int) -> KnowledgeItem:
        return KnowledgeItem(
            FACT,
            stamp,
            fact.negative,
            attribute_name=fact.atom.predicate,
            values=self.values(self.predicates, fact.atom.predicate, fact.atom.args),
        )

    def function_item(self, value: InitFunction, stamp: int) -> KnowledgeItem:
        return KnowledgeItem(
            FUNCTION,
            stamp,
            attribute_name=value.term.name,
            values=self.values(self.functions, value.term.name, value.term.args),
            function_value=value.value,
        )

    def function_ref(self, term: FunctionTerm) -> FormulaRef:
        return FormulaRef(term.name, self.values(self.functions, term.name, term.args))

    def goals(self, f: Formula, negated: bool, out: ProblemItems) -> None:
        if isinstance(f, And):
            for part in f.operands:
                self.goals(part, negated, out)
        elif isinstance(f, Not):
            self.goals(f.operand, not negated, out)
        elif isinstance(f, Atom):
            if f.predicate == "=":
                out.warnings.append(f"goal line {f.line}: object equality is not a KB goal; ignored")
                return
            out.goals.append(
                KnowledgeItem(
                    FACT,
                    0,
                    negated,
                    attribute_name=f.predicate,
                    values=self.values(self.predicates, f.predicate, f.args),
                )
            )
        elif isinstance(f, Comparison):
            out.goals.append(
                KnowledgeItem(
                    INEQUALITY,
                    0,
                    negated,
                    ineq=comparison_inequality(f, self.function_ref, uminus_as_sub_zero=True),
                )
            )
        elif isinstance(f, (Or, Imply, Forall, Exists)):
            kind = type(f).__name__.lower()
            out.warnings.append(
                f"goal contains '{kind}': its parts are stored as separate goals, "
                "as ROSPlan does, which asks for all of them"
            )
            for part in cast(tuple[Formula, ...], children(f)):  # a goal's parts are goals
                self.goals(part, negated, out)
        elif isinstance(f, Timed):
            out.warnings.append("timed goal ignored (as in ROSPlan)")
