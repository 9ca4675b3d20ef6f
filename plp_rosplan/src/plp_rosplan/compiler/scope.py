"""Names while one PLP is compiled: which PLP name is which PDDL term, and the declarations it needs.

A predicate argument (or an index field) is, in this order: a variable bound by a forall/exists, an
execution parameter (an action parameter), a PLP constant (a PDDL constant named by its value when
it has a word value, else by its name), or a name declared nowhere, which the dispatcher reads as an
object of that name, so it becomes a PDDL constant too.  Input, output and non-observable
parameters and variables have no PDDL object: a fact about them cannot be planned, and is reported.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from plp_rosplan.compiler import naming
from plp_rosplan.compiler.findings import Report
from plp_rosplan.compiler.predicate_labels import OBJECT, DeclaredSignatures, declared_labels, labels
from plp_rosplan.compiler.vocabulary import Vocabulary
from plp_rosplan.pddl.model import Constant, Signature, Term, TypedName, Variable
from plp_rosplan.plp.conditions import QuantifiedVariable
from plp_rosplan.plp.expression_tree import String
from plp_rosplan.plp.plp_model import PLP, ParameterGroup

_GROUP_DESCRIPTION = {
    ParameterGroup.INPUT: "an input parameter",
    ParameterGroup.OUTPUT: "an output parameter",
    ParameterGroup.NON_OBSERVABLE: "a non-observable parameter",
}


@dataclass
class _Use:
    arity: int
    types: list[set[str]]
    names: list[str]
    plp: PLP
    line: int

    @property
    def where(self) -> str:
        return f"{self.plp.source.name if self.plp.source else self.plp.name}:{self.line}"


class Signatures:
    """Predicates (or functions) as used across the library: arity, argument types, names."""

    def __init__(self, what: str):
        self.what = what
        self._uses: dict[str, _Use] = {}

    def use(
        self, name: str, args: tuple[Term, ...], types: tuple[str, ...], plp: PLP, line: int, report: Report
    ) -> bool:
        """Records one use; False (and an error) when the arity differs from an earlier use."""
        known = self._uses.get(name)
        if known is None:
            names = [a.name if isinstance(a, Variable) else f"?arg{i + 1}" for i, a in enumerate(args)]
            self._uses[name] = _Use(len(args), [{t} for t in types], names, plp, line)
            return True
        if known.arity != len(args):
            report.error(
                plp,
                line,
                f"{self.what} '{name}' takes {len(args)} argument(s) here but "
                f"{known.arity} at {known.where}; use one arity everywhere",
            )
            return False
        for position, type_name in enumerate(types):
            known.types[position].add(type_name)
        return True

    def __contains__(self, name: str) -> bool:
        return name in self._uses

    def names(self) -> list[str]:
        return sorted(self._uses)

    def first_use(self, name: str) -> tuple[PLP, int]:
        use = self._uses[name]
        return use.plp, use.line

    def declaration(self, name: str, declared: DeclaredSignatures, report: Report) -> Signature:
        """The declaration: a position used with one type keeps it, otherwise ``object``; the labels
        as :mod:`plp_rosplan.compiler.predicate_labels` says."""
        use = self._uses[name]
        types = [next(iter(t)) if len(t) == 1 else OBJECT for t in use.types]
        written, problem = declared_labels(declared, name, types)
        if problem is not None:
            report.warning_in(str(problem.file), problem.line, problem.message)
        names = written or labels(types, use.names)
        return Signature(name, tuple(TypedName(n, t) for n, t in zip(names, types)))

    def declarations(self, declared: DeclaredSignatures, report: Report) -> list[Signature]:
        return [self.declaration(n, declared, report) for n in self.names()]


@dataclass
class Declarations:
    """Everything the domain must declare, filled in while the PLPs are compiled."""

    predicates: Signatures = field(default_factory=lambda: Signatures("predicate"))
    functions: Signatures = field(default_factory=lambda: Signatures("function"))
    constants: dict[str, str] = field(default_factory=dict)  # name -> type
    types: set[str] = field(default_factory=set)

    def object_type(self, written: str | None) -> str:
        """The PDDL type for a PLP ``type`` attribute (declared), ``object`` when there is none."""
        if not written:
            return OBJECT
        type_name = naming.pddl_name(written)
        if type_name != OBJECT:
            self.types.add(type_name)
        return type_name


@dataclass
class Scope:
    """One PLP's names; ``bound`` holds the quantified variables around the current element."""

    plp: PLP
    vocabulary: Vocabulary
    declarations: Declarations
    report: Report
    parameters: dict[str, TypedName]
    numeric: bool = True
    bound: dict[str, TypedName] = field(default_factory=dict)

    def binding(self, variables: tuple[QuantifiedVariable, ...]) -> tuple[Scope, tuple[TypedName, ...]]:
        """A scope with ``variables`` bound, and their PDDL declarations."""
        typed = tuple(
            TypedName(naming.variable(v.name), self.declarations.object_type(v.type)) for v in variables
        )
        bound = dict(self.bound)
        bound.update({v.name: t for v, t in zip(variables, typed)})
        return replace(self, bound=bound), typed

    def term(self, name: str, line: int) -> tuple[Term, str] | None:
        """The PDDL term and type for a predicate argument, or None (reported) if it has none."""
        typed = self.bound.get(name) or self.parameters.get(name)
        if typed is not None:
            return Variable(typed.name), typed.type
        constant = self.plp.constant(name)
        if constant is not None:
            if constant.value is None:
                return self._constant(constant.name), OBJECT
            if isinstance(constant.value, String):
                return self._constant(constant.value.value), OBJECT
            self.report.warning(
                self.plp,
                line,
                f"constant '{name}' has a value that is not a word, "
                "so it names no PDDL object; the fact is not planned",
            )
            return None
        declared = self.plp.parameter(name)
        if declared is not None or self.plp.variable(name) is not None:
            what = _GROUP_DESCRIPTION[declared.group] if declared is not None else "a variable"
            self.report.warning(
                self.plp,
                line,
                f"'{name}' is {what}, not an execution parameter, so the planner "
                "cannot name it; the fact is monitored at run time, not planned",
            )
            return None
        self.report.warning(
            self.plp,
            line,
            f"'{name}' is declared nowhere in {self.plp.name}; it is "
            f"read as the object '{naming.pddl_name(name)}' "
            "(a PDDL constant)",
        )
        return self._constant(name), OBJECT

    def _constant(self, name: str) -> Constant:
        pddl = naming.pddl_name(name)
        self.declarations.constants.setdefault(pddl, OBJECT)
        return Constant(pddl)

    def terms(self, names: tuple[str, ...], line: int) -> tuple[tuple[Term, ...], tuple[str, ...]] | None:
        resolved = [self.term(n, line) for n in names]
        found = [r for r in resolved if r is not None]
        if len(found) < len(resolved):
            return None
        return tuple(r[0] for r in found), tuple(r[1] for r in found)
