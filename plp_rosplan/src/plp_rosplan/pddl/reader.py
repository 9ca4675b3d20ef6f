"""Fast hand-written PDDL reader: recursive descent over the flat token array of ``lexer``.

A 10,000-fact problem loads in well under a second (general parser libraries take seconds): the
tokens come from one regular expression, and the hot ``:init`` loop reads atoms directly from the
token array.  Every identifier is lower-cased, as VAL (and therefore ROSPlan) does.  Errors raise
``PDDLError(source, line, message)`` pointing at the offending token.

``read_domain`` checks what a domain can check by itself (declared predicates, functions, constants
and variables, arities); ``read_problem`` does the same against the domain when one is given, and
also that every argument of an ``:init`` or goal atom is an object of the parameter's type.

The dialect is ROSPlan's (VAL's): comments and any case anywhere, ``?v -robot`` (the dash glued to
the type), ``(either a b)`` types, ``(= ?a ?b)`` between objects, a type, an object and a predicate
sharing one name, numbers written ``3``, ``3.``, ``.5``, ``-2.5`` or ``1e+06``, and ``:requirements``
it does not know, which are kept and reported in ``warnings`` instead of refused.  A contingent
action's ``:observe`` is read and reported in ``warnings`` too: the KB has no use for it.

``tolerant`` problem reading (the KB's problem file at start) loads what ROSPlan's KB loads and reports
each slip as a ``file:line: warning``: an object of another type than the predicate's parameter (kept
as written), an undeclared object (declared with the parameter's type, so that generated problems stay
readable), an empty ``()`` inside the goal (an empty conjunction), and contingent ``:init`` elements:
``(unknown p)`` (not a fact of the closed-world KB) and ``(oneof p q ...)`` (a one-of constraint).
Without ``tolerant`` each of these is an error.
"""

from __future__ import annotations

import difflib
import math
import os
import re
import time
from typing import cast

from plp_rosplan.pddl.input_limits import MAX_NESTING_DEPTH, ReadingTimedOut, size_error
from plp_rosplan.pddl.lexer import CLOCK_STRIDE, TokenStream
from plp_rosplan.pddl.model import (
    Action,
    And,
    Assign,
    Atom,
    BinaryOp,
    Comparison,
    Constant,
    Domain,
    Effect,
    Exists,
    Forall,
    ForallEffect,
    Formula,
    FunctionTerm,
    Imply,
    InitFact,
    InitFunction,
    Metric,
    Not,
    Number,
    NumericExpr,
    Or,
    PDDLError,
    PDDLLimitError,
    Probabilistic,
    Problem,
    Signature,
    Special,
    Term,
    Timed,
    TimedLiteral,
    TypedName,
    UnaryMinus,
    Variable,
    When,
    either_type,
    type_members,
)

_COMPARISONS = (">", "<", ">=", "<=", "=")
_ASSIGN_OPS = ("assign", "increase", "decrease", "scale-up", "scale-down")
_DOMAIN_SECTIONS = (":requirements", ":types", ":constants", ":predicates", ":functions")
_ACTION_SECTIONS = (":action", ":durative-action")
_UNSUPPORTED = {
    ":derived": "derived predicates",
    ":constraints": "constraints",
    ":process": "processes",
    ":event": "events",
}

# PDDL 1.2 to 3.1 and PDDL+; a requirement not listed here is kept with a warning.
KNOWN_REQUIREMENTS = frozenset(
    [
        ":strips",
        ":typing",
        ":negative-preconditions",
        ":disjunctive-preconditions",
        ":equality",
        ":existential-preconditions",
        ":universal-preconditions",
        ":quantified-preconditions",
        ":conditional-effects",
        ":fluents",
        ":numeric-fluents",
        ":object-fluents",
        ":adl",
        ":durative-actions",
        ":duration-inequalities",
        ":continuous-effects",
        ":derived-predicates",
        ":timed-initial-literals",
        ":preferences",
        ":constraints",
        ":action-costs",
        ":time",
        ":domain-axioms",
        ":subgoals-through-axioms",
        ":safety-constraints",
        ":expression-evaluation",
        ":open-world",
        ":true-negation",
        ":ucpop",
        ":probabilistic-effects",  # PPDDL
        ":rewards",
    ]
)
_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:e[+-]?\d+)?")

Scope = dict[str, str]  # variable (with "?") -> type


def read_domain(text: str, source: str = "", deadline: float | None = None) -> Domain:
    """``deadline`` (``time.monotonic()``): raise ``ReadingTimedOut`` once it has passed."""
    _check_size(text, source, "domain")
    return _Reader(text, source, deadline=deadline).domain()


def read_problem(
    text: str,
    source: str = "",
    domain: Domain | None = None,
    deadline: float | None = None,
    tolerant: bool = False,
) -> Problem:
    _check_size(text, source, "problem")
    return _Reader(text, source, domain, deadline, tolerant).problem()


def read_domain_file(path: str, deadline: float | None = None) -> Domain:
    return read_domain(read_pddl_file(path, "domain"), path, deadline)


def read_problem_file(
    path: str, domain: Domain | None = None, deadline: float | None = None, tolerant: bool = False
) -> Problem:
    return read_problem(read_pddl_file(path, "problem"), path, domain, deadline, tolerant)


def _check_size(text: str, source: str, kind: str) -> None:
    if size_error(kind, len(text)) is None:  # a character is at least a byte: within the bound
        return
    raise PDDLLimitError(source, 1, size_error(kind, len(text.encode("utf-8", "replace"))) or "")


def read_pddl_file(path: str, kind: str) -> str:
    """The text of a ``kind`` ("domain", "problem") file, refused before reading when too large."""
    try:
        reason = size_error(kind, os.stat(path).st_size)
        if reason is not None:
            raise PDDLLimitError(path, 1, reason)
        # utf-8-sig: a byte-order mark, as some editors write one, is not part of the text.
        with open(path, encoding="utf-8-sig") as handle:
            return handle.read()
    except OSError as exc:
        raise PDDLError(path, 0, f"cannot read the file: {exc.strerror}") from exc
    except UnicodeDecodeError as exc:
        raise PDDLError(path, 0, f"not UTF-8 text ({exc.reason} at byte {exc.start})") from exc


def _atom_text(atom: Atom) -> str:
    return "(" + " ".join([atom.predicate, *(arg.name for arg in atom.args)]) + ")"


def _is_number(token: str) -> bool:
    return _NUMBER.fullmatch(token) is not None


def _nesting_error(what: str) -> str:
    return (
        f"{what} nested more than {MAX_NESTING_DEPTH} levels deep "
        "(plp_rosplan.pddl.input_limits.MAX_NESTING_DEPTH)"
    )


LISTED_PREDICATES = 20


def undeclared_predicate(name: str, declared: dict[str, Signature]) -> str:
    """The error for a predicate the domain does not declare, with the nearest declared name or,
    failing one, the declared names, since a hand-written problem usually misspells or half-remembers
    a compiled domain's names (an observed value's predicate is kv_<name>)."""
    nearest = difflib.get_close_matches(name, declared, n=1)
    if nearest:
        return f"undeclared predicate '{name}': did you mean '{nearest[0]}'?"
    names = sorted(declared)
    listed = ", ".join(names[:LISTED_PREDICATES]) + (", ..." if len(names) > LISTED_PREDICATES else "")
    return (
        f"undeclared predicate '{name}': the domain declares {listed}"
        if names
        else f"undeclared predicate '{name}'"
    )


class _TypeTree:
    """Which object types an argument of a declared type accepts (subtypes, ``either`` members)."""

    def __init__(self, types: list[TypedName]):
        parent = {t.name: t.type for t in types}
        self.ancestors: dict[str, frozenset[str]] = {}
        for name in [*parent, "object"]:
            chain = {name, "object"}
            up = parent.get(name)
            while up is not None and up not in chain:
                chain.add(up)
                up = parent.get(up)
            self.ancestors[name] = frozenset(chain)
        self._accepted: dict[str, frozenset[str] | None] = {}

    def accepted(self, type_name: str) -> frozenset[str] | None:
        """The plain type names an argument of ``type_name`` accepts; None for any."""
        if type_name not in self._accepted:
            wanted = set(type_members(type_name))
            self._accepted[type_name] = (
                None
                if "object" in wanted
                else frozenset(t for t, chain in self.ancestors.items() if chain & wanted)
            )
        return self._accepted[type_name]

    def fits(self, object_type: str, type_name: str) -> bool:
        accepted = self.accepted(type_name)
        return accepted is None or any(m in accepted for m in type_members(object_type))


class _Reader(TokenStream):
    def __init__(
        self,
        text: str,
        source: str,
        domain: Domain | None = None,
        deadline: float | None = None,
        tolerant: bool = False,
    ):
        super().__init__(text, source, deadline)
        self.dom = domain
        self.tolerant = tolerant and domain is not None
        self.slip_objects: list[TypedName] = []  # undeclared objects a tolerant reading declares
        self.in_goal = False
        self.depth = 0  # conditions, effects and numeric expressions being read, innermost last
        self.predicates: dict[str, Signature] = {}
        self.functions: dict[str, Signature] = {}
        self.constants: dict[str, str] = {}  # name -> type; domain constants, plus problem objects
        self.durative = False
        self.need_tag = False  # inside a durative :condition/:effect, literals must be time-tagged
        self.tagged = 0  # depth of enclosing (at start/at end/over all)
        self.known_types: set[str] | None = None  # None: types are not checked
        self.warnings: list[str] = []
        self.type_tree: _TypeTree | None = None  # set when reading a problem against its domain
        if domain is not None:
            self.known_types = {t.name for t in domain.types} | {"object"}
            self.predicates = {p.name: p for p in domain.predicates}
            self.functions = {f.name: f for f in domain.functions}
            self.constants = {c.name: c.type for c in domain.constants}
            self.type_tree = _TypeTree(domain.types)

    # ------------------------------------------------------------ file structure

    def header(self, kind: str) -> str:
        self.expect("(", "at the start of the file")
        if self.peek() != "define":
            raise self.error(f"expected 'define', found '{self.peek()}'")
        self.pos += 1
        self.expect("(", f"before '{kind}'")
        if self.peek() != kind:
            raise self.error(f"expected '({kind} NAME)', found '({self.peek()}'")
        self.pos += 1
        name = self.name(f"the {kind} name")
        self.close(f"({kind} {name}")
        return name

    def sections(self, allowed: tuple[str, ...]) -> list[tuple[str, int]]:
        """Keyword and start position of each top-level section; leaves pos past the final ')'."""
        found: list[tuple[str, int]] = []
        seen: set[str] = set()
        while self.peek() == "(":
            start = self.pos
            keyword = self.peek(1)
            if keyword in _UNSUPPORTED:
                raise self.error(f"{_UNSUPPORTED[keyword]} ({keyword}) are not supported", start + 1)
            if keyword not in allowed:
                raise self.error(
                    f"unknown section '{keyword}' (expected one of {', '.join(allowed)})", start + 1
                )
            if keyword in seen and keyword not in _ACTION_SECTIONS:
                raise self.error(f"section '{keyword}' appears twice", start + 1)
            seen.add(keyword)
            found.append((keyword, start))
            self.skip_balanced()
        self.close("the define")
        if self.peek() != "":
            raise self.error(f"text after the end of the definition: '{self.peek()}'")
        return found

    def domain(self) -> Domain:
        name = self.header("domain")
        sections = self.sections(_DOMAIN_SECTIONS + _ACTION_SECTIONS)
        dom = Domain(name=name, source=self.source)
        self.known_types = {"object"}  # until (and unless) a :types section declares more
        # Declarations first, whatever their position, so actions can be checked against them.
        for keyword, start in sorted(
            (s for s in sections if s[0] in _DOMAIN_SECTIONS), key=lambda s: _DOMAIN_SECTIONS.index(s[0])
        ):
            self.pos = start + 2
            if keyword == ":requirements":
                dom.requirements = self.requirements()
                dom.warnings = self.warnings
            elif keyword == ":types":
                dom.types, dom.untyped_types = self.types()
                self.known_types = {t.name for t in dom.types} | {"object"}
            elif keyword == ":constants":
                dom.constants = self.typed_list(variables=False, what="constant")
                self.constants.update((c.name, c.type) for c in dom.constants)
            elif keyword == ":predicates":
                dom.predicates = self.signatures("predicate", self.predicates)
            else:
                dom.functions = self.signatures("function", self.functions)
            self.close(keyword)
        if ":rewards" in dom.requirements and "reward" not in self.functions:
            # PPDDL's :rewards declares the (reward) fluent that effects increase and metrics maximise.
            reward = Signature("reward")
            dom.functions.append(reward)
            self.functions["reward"] = reward
        action_names: set[str] = set()
        for keyword, start in sections:
            if keyword in _ACTION_SECTIONS:
                if self.deadline is not None and time.monotonic() > self.deadline:
                    raise ReadingTimedOut(self.source)
                self.pos = start + 2
                dom.actions.append(self.action(keyword == ":durative-action", action_names))
        dom.warnings = self.warnings
        return dom

    def problem(self) -> Problem:
        name = self.header("problem")
        order = (":domain", ":requirements", ":objects", ":init", ":goal", ":goal-reward", ":metric")
        sections = self.sections(order)
        prob = Problem(name=name, domain_name="", source=self.source)
        for keyword, start in sorted(sections, key=lambda s: order.index(s[0])):
            self.pos = start + 2
            if keyword == ":domain":
                prob.domain_name = self.name("the domain name")
                if self.dom is not None and prob.domain_name != self.dom.name:
                    raise self.error(
                        f"the problem is for domain '{prob.domain_name}' but the domain "
                        f"read is '{self.dom.name}'",
                        start + 2,
                    )
            elif keyword == ":requirements":
                self.requirements()
                prob.warnings = self.warnings
            elif keyword == ":objects":
                prob.objects = self.objects()
            elif keyword == ":init":
                self.init(prob)
            elif keyword == ":goal":
                self.in_goal = True
                prob.goal = self.top_formula({})
                self.in_goal = False
            elif keyword == ":goal-reward":
                # PPDDL: the reward for reaching the goal only matters to a planner that trades the goal
                # against other rewards; plp_rosplan's planners always reach the goal.
                self.numeric({})
                self.warn("the PPDDL goal reward is read and ignored: plans always reach the goal", start + 1)
            else:
                prob.metric = self.metric()
            self.close(keyword)
        if not prob.domain_name:
            raise self.error("the problem has no (:domain NAME) section", 0)
        prob.objects.extend(self.slip_objects)
        prob.warnings = self.warnings
        return prob

    # ------------------------------------------------------------ slips

    def warn(self, message: str, pos: int) -> None:
        self.warnings.append(f"{self.source or '<string>'}:{self.line(pos)}: warning: {message}")

    def slip(self, message: str, pos: int, consequence: str) -> None:
        """A problem-file slip ROSPlan's KB loads: a warning when tolerant, else the error."""
        if not self.tolerant:
            raise self.error(message, pos)
        self.warn(f"{message}; {consequence}", pos)

    def undeclared_object(self, name: str, sig: Signature | None, index: int, pos: int) -> None:
        """An argument naming no object or constant: refused, or (tolerant) declared with the type
        the argument takes, as a planner needs every name of the problem declared."""
        wanted = sig.params[index].type if sig is not None and index < len(sig.params) else "object"
        declared = type_members(wanted)[0]
        self.slip(
            f"'{name}' is not a declared object or constant",
            pos,
            f"ROSPlan loads it undeclared; it is declared here as an object of type {declared}",
        )
        self.constants[name] = declared
        self.slip_objects.append(TypedName(name, declared))

    # ------------------------------------------------------------ declarations

    def requirements(self) -> tuple[str, ...]:
        out = []
        while self.peek() not in (")", ""):
            tok = self.name("a requirement")
            if not tok.startswith(":"):
                raise self.error(f"requirement '{tok}' must start with ':'", self.pos - 1)
            if tok not in KNOWN_REQUIREMENTS:
                where = f"{self.source or '<string>'}:{self.line(self.pos - 1)}"
                self.warnings.append(f"{where}: warning: unknown requirement '{tok}', ignored")
            out.append(tok)
        return tuple(out)

    def objects(self) -> list[TypedName]:
        """``:objects``; a name declared twice, or again as a constant, must keep its type."""
        positions: list[int] = []
        objects = self.typed_list(variables=False, what="object", positions=positions)
        for obj, pos in zip(objects, positions):
            known = self.constants.get(obj.name)
            if known is not None and known != obj.type:
                what = "a domain constant" if self.dom and self.dom_constant(obj.name) else "declared"
                raise self.error(
                    f"object '{obj.name}' is {what} of type {known} and here of type {obj.type}", pos
                )
            self.constants[obj.name] = obj.type
        return objects

    def dom_constant(self, name: str) -> bool:
        return self.dom is not None and any(c.name == name for c in self.dom.constants)

    def types(self) -> tuple[list[TypedName], tuple[str, ...]]:
        self.known_types = None  # parents may be declared later in the same list
        declared = self.typed_list(variables=False, what="type", keep_bare=True, either=False)
        types = [TypedName(t.name, t.type or "object") for t in declared]
        bare = [t.name for t in declared if t.type == ""]
        names = {t.name for t in types}
        for parent in [t.type for t in types]:
            # A parent used but never declared is a type with no super type (as in VAL).
            if parent != "object" and parent not in names:
                types.append(TypedName(parent, "object"))
                bare.append(parent)
                names.add(parent)
        return types, tuple(bare)

    def typed_list(
        self,
        variables: bool,
        what: str,
        keep_bare: bool = False,
        either: bool = True,
        positions: list[int] | None = None,
    ) -> list[TypedName]:
        """``a b - t c`` up to the closing ')'.  Untyped names get "object" (or "" if keep_bare).

        ``-t`` (the dash glued to the type, which VAL reads as ``- t``) is accepted; ``either``
        allows ``- (either a b)``.  ``positions`` receives the token position of each name.
        """
        out: list[TypedName] = []
        pending: list[str] = []
        pending_pos: list[int] = []
        while True:
            tok = self.peek()
            if tok == ")":
                break
            if tok[:1] == "-":
                if not pending:
                    raise self.error(f"'{tok}' without a {what} name before it")
                self.pos += 1
                type_pos = self.pos if tok == "-" else self.pos - 1
                type_name = self.type_name(either) if tok == "-" else tok[1:]
                undeclared = [
                    m for m in type_members(type_name) if self.known_types and m not in self.known_types
                ]
                if undeclared:
                    raise self.error(f"undeclared type '{undeclared[0]}'", type_pos)
                out.extend(TypedName(n, type_name) for n in pending)
                if positions is not None:
                    positions.extend(pending_pos)
                pending, pending_pos = [], []
                continue
            name = self.name(f"a {what} name or ')'")
            if variables != name.startswith("?"):
                raise self.error(
                    f"expected a {what} {'variable (?name)' if variables else 'name'}, found '{name}'",
                    self.pos - 1,
                )
            pending.append(name)
            pending_pos.append(self.pos - 1)
        out.extend(TypedName(n, "" if keep_bare else "object") for n in pending)
        if positions is not None:
            positions.extend(pending_pos)
        return out

    def type_name(self, either: bool) -> str:
        if self.peek() != "(":
            return self.name("a type name")
        start = self.pos
        if not either:
            raise self.error("'(either ...)' is not allowed here, only a type name")
        self.pos += 1
        if self.peek() != "either":
            raise self.error(f"expected a type name or '(either ...)', found '({self.peek()}'", start)
        self.pos += 1
        members = []
        while self.peek() != ")":
            members.append(self.name("a type name in '(either ...)'"))
        self.pos += 1
        if not members:
            raise self.error("'(either)' names no type", start)
        return either_type(tuple(members))

    def signatures(self, what: str, table: dict[str, Signature]) -> list[Signature]:
        out: list[Signature] = []
        while self.peek() == "(":
            line = self.line()
            self.pos += 1
            name = self.name(f"a {what} name")
            params = tuple(self.typed_list(variables=True, what="parameter"))
            self.close(f"({what} {name}")
            if name in table:
                raise self.error(f"{what} '{name}' is declared twice", self.pos - 1)
            sig = Signature(name, params, line)
            table[name] = sig
            out.append(sig)
            if what == "function" and self.peek()[:1] == "-":
                glued = self.next()[1:]
                result = glued or self.type_name(either=False)
                if result != "number":
                    raise self.error(
                        f"function '{name}' returns '{result}'; only numeric functions are supported",
                        self.pos - 1,
                    )
        return out

    def action(self, durative: bool, declared: set[str]) -> Action:
        """One action; ``declared``: the names of the actions read before it (this one is added)."""
        line = self.line()
        name = self.name("the action name")
        if name in declared:
            raise self.error(f"action '{name}' is declared twice", self.pos - 1)
        declared.add(name)
        keys = (
            {":parameters", ":precondition", ":effect"}
            if not durative
            else {":parameters", ":duration", ":condition", ":effect"}
        )
        params: tuple[TypedName, ...] = ()
        parts: dict[str, object] = {}
        scope: Scope = {}
        self.durative = durative
        while self.peek() != ")":
            key = self.name("an action keyword")
            if key == ":observe" and not durative:
                observed_at = self.pos - 1
                self.top_formula(scope)
                self.warn(
                    f"':observe' of action '{name}' (contingent PDDL) is not used: operator details carry no "
                    "observations, and planners get the action without it",
                    observed_at,
                )
                continue
            if key not in keys:
                raise self.error(
                    f"unknown keyword '{key}' in action '{name}' (expected {', '.join(sorted(keys))})",
                    self.pos - 1,
                )
            if key in parts:
                raise self.error(f"'{key}' appears twice in action '{name}'", self.pos - 1)
            if key == ":parameters":
                self.expect("(", "to open the parameter list")
                params = tuple(self.typed_list(variables=True, what="parameter"))
                self.close("the parameter list")
                scope = {p.name: p.type for p in params}
                parts[key] = params
            elif key in (":precondition", ":condition"):
                self.need_tag = durative
                parts[key] = self.top_formula(scope)
            elif key == ":duration":
                self.need_tag = False
                parts[key] = self.top_formula(scope) or And(())
            else:
                self.need_tag = durative
                parts[key] = self.top_effect(scope)
        self.durative = self.need_tag = False
        return Action(
            name,
            params,
            cast("Formula | None", parts.get(":condition" if durative else ":precondition")),
            cast("Effect | None", parts.get(":effect")),
            cast("Formula | None", parts.get(":duration", And(()) if durative else None)),
            line,
        )

    # ------------------------------------------------------------ terms and expressions

    def term(self, scope: Scope) -> Term:
        pos = self.pos
        tok = self.name("an argument")
        if tok.startswith("?"):
            if tok not in scope:
                raise self.error(f"variable '{tok}' is not a parameter or quantified variable here", pos)
            return Variable(tok)
        if (self.dom is not None or self.predicates) and tok not in self.constants and not self.tolerant:
            raise self.error(f"'{tok}' is not a declared {'object or ' if self.dom else ''}constant", pos)
        return Constant(tok)  # tolerant: an undeclared name is declared by the caller, which knows its type

    def args(self, scope: Scope, sig: Signature | None, what: str, name: str, pos: int) -> tuple[Term, ...]:
        args: list[Term] = []
        while self.peek() != ")":
            if self.peek() == "(":
                raise self.error(f"argument of {what} '{name}' must be a name or variable, not '('")
            if self.tolerant and self.peek() not in self.constants and not self.peek().startswith("?"):
                self.undeclared_object(self.peek(), sig, len(args), self.pos)
            args.append(self.term(scope))
        self.pos += 1
        if sig is not None and len(sig.params) != len(args):
            raise self.error(f"{what} '{name}' takes {len(sig.params)} argument(s), {len(args)} given", pos)
        if sig is not None and self.type_tree is not None:
            for i, arg in enumerate(args):
                if isinstance(arg, Constant):
                    self.check_type(arg.name, sig, i, what, pos)
        return tuple(args)

    def check_type(self, obj: str, sig: Signature, index: int, what: str, pos: int) -> None:
        """In a problem: the object ``obj`` must be of the type of parameter ``index`` of ``sig``."""
        wanted = sig.params[index].type
        have = self.constants.get(obj, "object")
        if self.type_tree is not None and not self.type_tree.fits(have, wanted):
            self.slip(
                f"'{obj}' is of type {have}, but argument {index + 1} of {what} '{sig.name}' "
                f"({sig.params[index].name}) takes type {wanted}",
                pos,
                "loaded as written, as ROSPlan does; no plan can reach it"
                if self.in_goal
                else "loaded as written, as ROSPlan does; no action can use it, and generated problems "
                "leave it out",
            )

    def function_term(self, scope: Scope) -> FunctionTerm:
        """Reads ``(f a b)`` after the '('."""
        pos = self.pos
        name = self.name("a function name")
        sig = self.functions.get(name)
        if sig is None and (self.functions or self.predicates):
            raise self.error(f"undeclared function '{name}'", pos)
        return FunctionTerm(name, self.args(scope, sig, "function", name, pos))

    def nest(self, pos: int, what: str, levels: int = 1) -> None:
        """Enter ``levels`` more levels of nesting; refused past the bound, at the token ``pos``."""
        self.depth += levels
        if self.depth > MAX_NESTING_DEPTH:
            raise PDDLLimitError(self.source, self.line(pos), _nesting_error(what))

    def numeric(self, scope: Scope) -> NumericExpr:
        self.nest(self.pos, "a numeric expression")
        expr = self._numeric(scope)
        self.depth -= 1
        return expr

    def _numeric(self, scope: Scope) -> NumericExpr:
        pos = self.pos
        tok = self.next()
        if tok == "(":
            head = self.peek()
            if head in ("+", "-", "*", "/"):
                self.pos += 1
                operands = []
                while self.peek() != ")":
                    operands.append(self.numeric(scope))
                self.pos += 1
                if head == "-" and len(operands) == 1:
                    return UnaryMinus(operands[0])
                if len(operands) < 2 or (head in "-/" and len(operands) > 2):
                    raise self.error(
                        f"'{head}' takes {'2' if head in '-/' else '2 or more'} operands, "
                        f"{len(operands)} given",
                        pos,
                    )
                # n operands become n - 1 nested binary operations
                self.nest(pos, f"'({head} ...)' with {len(operands)} operands", len(operands) - 2)
                self.depth -= len(operands) - 2
                expr = operands[0]
                for operand in operands[1:]:
                    expr = BinaryOp(head, expr, operand)
                return expr
            if head == "total-time":
                self.pos += 1
                self.close("(total-time")
                return Special("total-time")
            return self.function_term(scope)
        if tok == ")":
            raise self.error("expected a numeric expression, found ')'", pos)
        if tok in ("?duration", "#t"):
            if not self.durative:
                raise self.error(f"'{tok}' is only allowed in durative actions", pos)
            return Special(tok)
        if tok == "total-time":
            return Special(tok)
        if _is_number(tok):
            return Number(self.finite(float(tok), pos))
        raise self.error(f"expected a number, a function term '(f ...)', ?duration or #t, found '{tok}'", pos)

    def finite(self, value: float, pos: int) -> float:
        """A number every later stage (the KB, the writer, the engines) can represent."""
        if not math.isfinite(value):
            message = f"the number '{self.toks[pos]}' is too large (beyond ±1.8e308)"
            raise PDDLLimitError(self.source, self.line(pos), message)
        return value

    def atom(self, scope: Scope) -> Atom:
        """Reads ``(p a b)`` after the '('."""
        pos = self.pos
        name = self.name("a predicate name")
        sig = self.predicates.get(name)
        if sig is None and (self.predicates or self.dom is not None):
            raise self.error(undeclared_predicate(name, self.predicates), pos)
        return Atom(name, self.args(scope, sig, "predicate", name, pos), self.line(pos))

    def quantified_scope(self, scope: Scope) -> tuple[tuple[TypedName, ...], Scope]:
        self.expect("(", "to open the quantified variables")
        variables = tuple(self.typed_list(variables=True, what="variable"))
        self.close("the quantified variables")
        return variables, {**scope, **{v.name: v.type for v in variables}}

    def timed_tag(self) -> str | None:
        """``start``/``end``/``all`` if the '(' just read opens ``(at start X)`` / ``(over all X)``."""
        head, nxt, third = self.peek(), self.peek(1), self.peek(2)
        if third != "(":
            return None
        if head == "at" and nxt in ("start", "end"):
            return nxt
        if head == "over" and nxt == "all":
            return "all"
        return None

    # ------------------------------------------------------------ conditions and effects

    def top_formula(self, scope: Scope) -> Formula | None:
        """A goal, precondition or duration: ``()`` there means none."""
        if self.peek() == "(" and self.peek(1) == ")":
            self.pos += 2
            return None
        return self.formula(scope)

    def top_effect(self, scope: Scope) -> Effect | None:
        if self.peek() == "(" and self.peek(1) == ")":
            self.pos += 2
            return None
        return self.effect(scope)

    def formula(self, scope: Scope) -> Formula:
        self.nest(self.pos, "a condition")
        formula = self._formula(scope)
        self.depth -= 1
        return formula

    def _formula(self, scope: Scope) -> Formula:
        start = self.pos
        self.expect("(", "to open a condition")
        head = self.peek()
        if head == ")":
            self.slip("empty '()' inside a condition", start, "read as an empty (and), as ROSPlan does")
            self.pos += 1
            return And(())
        tag = self.timed_tag()
        if tag is not None:
            if not self.durative:
                raise self.error(
                    f"'{'over all' if tag == 'all' else 'at ' + tag}' is only allowed in durative actions",
                    start,
                )
            self.pos += 2
            self.tagged += 1
            body = self.formula(scope)
            self.tagged -= 1
            self.close("the time-tagged condition")
            return Timed(tag, body)
        if head in ("and", "or"):
            self.pos += 1
            operands = []
            while self.peek() != ")":
                operands.append(self.formula(scope))
            self.pos += 1
            return And(tuple(operands)) if head == "and" else Or(tuple(operands))
        if head == "not":
            self.pos += 1
            operand = self.formula(scope)
            self.close("(not")
            return Not(operand)
        if head == "imply":
            self.pos += 1
            antecedent = self.formula(scope)
            consequent = self.formula(scope)
            self.close("(imply")
            return Imply(antecedent, consequent)
        if head in ("forall", "exists"):
            self.pos += 1
            variables, inner = self.quantified_scope(scope)
            body = self.formula(inner)
            self.close(f"({head}")
            return Forall(variables, body) if head == "forall" else Exists(variables, body)
        self.require_tag(start, "condition")
        if head in _COMPARISONS:
            self.pos += 1
            if head == "=" and self.is_object_equality():
                left, right = self.term(scope), self.term(scope)
                self.close("(=")
                return Atom("=", (left, right), self.line(start))
            lhs = self.numeric(scope)
            rhs = self.numeric(scope)
            self.close(f"the comparison '({head}'")
            return Comparison(head, lhs, rhs)
        return self.atom(scope)

    def require_tag(self, start: int, what: str) -> None:
        if self.need_tag and not self.tagged:
            raise self.error(
                f"a {what} of a durative action must be inside (at start ...), "
                f"{'(over all ...) or ' if what == 'condition' else ''}(at end ...)",
                start,
            )

    def is_object_equality(self) -> bool:
        """``(= ?a ?b)`` compares objects; ``(= ?duration 1)`` and ``(= (f) 2)`` compare numbers."""
        first, second = self.peek(), self.peek(1)
        numeric = ("(", "?duration", "#t", "total-time")
        return (
            first not in numeric
            and second not in numeric
            and not _is_number(first)
            and not _is_number(second)
        )

    def effect(self, scope: Scope) -> Effect:
        self.nest(self.pos, "an effect")
        effect = self._effect(scope)
        self.depth -= 1
        return effect

    def _effect(self, scope: Scope) -> Effect:
        start = self.pos
        self.expect("(", "to open an effect")
        head = self.peek()
        if head == ")":
            raise self.error("empty '()' inside an effect", start)
        tag = self.timed_tag()
        if tag is not None:
            if not self.durative:
                raise self.error(f"'at {tag}' is only allowed in durative actions", start)
            if tag == "all":
                raise self.error("effects can be 'at start' or 'at end', not 'over all'", start)
            self.pos += 2
            self.tagged += 1
            body = self.effect(scope)
            self.tagged -= 1
            self.close("the time-tagged effect")
            return Timed(tag, body)
        if head == "and":
            self.pos += 1
            parts = []
            while self.peek() != ")":
                parts.append(self.effect(scope))
            self.pos += 1
            return And(tuple(parts))
        if head in ("or", "imply", "exists") or head in _COMPARISONS:
            raise self.error(f"'{head}' is a condition, not an effect", start + 1)
        if head != "when" and head != "forall" and head not in _ASSIGN_OPS:
            self.require_tag(start, "effect")
        if head == "not":
            self.pos += 1
            self.expect("(", "after 'not' in an effect")
            operand = self.atom(scope)
            self.close("(not")
            return Not(operand)
        if head in _ASSIGN_OPS:
            self.pos += 1
            self.expect("(", f"to open the function term assigned by '{head}'")
            target = self.function_term(scope)
            value = self.numeric(scope)
            self.close(f"({head}")
            return Assign(head, target, value)
        if head == "when":
            self.pos += 1
            condition = self.formula(scope)
            body = self.effect(scope)
            self.close("(when")
            return When(condition, body)
        if head == "forall":
            self.pos += 1
            variables, inner = self.quantified_scope(scope)
            body = self.effect(inner)
            self.close("(forall")
            return ForallEffect(variables, body)
        if head == "probabilistic":
            return self.probabilistic(scope, start)
        return self.atom(scope)

    def probabilistic(self, scope: Scope, start: int) -> Probabilistic:
        """PPDDL's ``(probabilistic p1 e1 ...)``: each probability a number in [0, 1], together at most 1."""
        self.pos += 1
        probabilities: list[float] = []
        outcomes: list[Effect] = []
        while self.peek() != ")":
            token_pos = self.pos
            token = self.peek()
            if not _is_number(token):
                raise self.error(
                    f"expected a probability (a number such as 0.8) before each outcome of 'probabilistic', "
                    f"found '{token}'",
                    token_pos,
                )
            self.pos += 1
            value = self.finite(float(token), token_pos)
            if not 0.0 <= value <= 1.0:
                raise self.error(f"probability {token} is not between 0 and 1", token_pos)
            probabilities.append(value)
            outcomes.append(self.effect(scope))
        if not outcomes:
            raise self.error("'probabilistic' needs at least one 'probability effect' pair", start)
        if sum(probabilities) > 1.0 + 1e-9:
            raise self.error(
                f"the probabilities of this 'probabilistic' add up to {sum(probabilities):g}, more than 1",
                start,
            )
        self.pos += 1
        return Probabilistic(tuple(probabilities), tuple(outcomes))

    # ------------------------------------------------------------ problem sections

    def init(self, prob: Problem) -> None:
        toks = self.toks
        predicates = self.predicates
        checked = self.dom is not None
        objects = self.constants
        tree = self.type_tree
        interned: dict[str, Constant] = {}
        facts = prob.facts
        deadline = self.deadline
        read = 0
        while toks[self.pos] == "(":
            read += 1
            if deadline is not None and read % CLOCK_STRIDE == 0 and time.monotonic() > deadline:
                raise ReadingTimedOut(self.source)
            pos = self.pos
            head = toks[pos + 1]
            if head in ("(", ")", ""):
                raise self.error("expected a predicate name after '(' in :init", pos + 1)
            if head in ("unknown", "oneof") and head not in predicates:
                self.contingent_init(prob, head, pos)
                continue
            if head not in ("not", "=", "at", "forall", "when", "and"):
                # Hot path: a plain ground atom.
                sig = predicates.get(head)
                if checked and sig is None:
                    raise self.error(undeclared_predicate(head, predicates), pos + 1)
                end = pos + 2
                while toks[end] != ")":
                    tok = toks[end]
                    if tok in ("(", ""):
                        raise self.error(f"argument of predicate '{head}' must be an object name", end)
                    if checked and tok not in objects:
                        if not self.tolerant:
                            raise self.error(f"'{tok}' is not a declared object or constant", end)
                        self.undeclared_object(tok, sig, end - pos - 2, end)
                    end += 1
                names = toks[pos + 2 : end]
                if sig is not None and len(names) != len(sig.params):
                    raise self.error(
                        f"predicate '{head}' takes {len(sig.params)} argument(s), {len(names)} given", pos + 1
                    )
                if sig is not None and tree is not None:
                    for i, name in enumerate(names):
                        accepted = tree.accepted(sig.params[i].type)
                        if accepted is not None and objects[name] not in accepted:
                            self.check_type(name, sig, i, "predicate", pos + 1)
                args = []
                for name in names:
                    const = interned.get(name)
                    if const is None:
                        const = interned[name] = Constant(name)
                    args.append(const)
                facts.append(InitFact(Atom(head, tuple(args), self.lines[pos])))
                self.pos = end + 1
                continue
            if head == "at" and _is_number(toks[pos + 2]) and toks[pos + 3] == "(":
                self.pos = pos + 2
                at = self.finite(float(self.next()), pos + 2)
                item = self.init_element(pos)
                if isinstance(item, TimedLiteral):
                    raise self.error("nested timed literal", pos)
                self.close("the timed literal (at T ...)")
                prob.timed.append(TimedLiteral(at, item))
                continue
            item = self.init_element(pos)
            if isinstance(item, InitFact):
                facts.append(item)
            else:
                prob.functions.append(item)

    def contingent_init(self, prob: Problem, head: str, start: int) -> None:
        """``(unknown (p a))`` or ``(oneof (p a) (p b) ...)``: contingent planning's initial state."""
        if not self.tolerant:
            raise self.error(
                f"'({head} ...)' in :init is contingent PDDL; only the knowledge base's problem file may "
                "hold it (the knowledge base loads it with a warning)",
                start,
            )
        self.pos = start + 2
        atoms = []
        while self.peek() == "(":
            self.pos += 1
            atoms.append(self.atom({}))
        self.close(f"({head}")
        if head == "unknown":
            self.warn(
                "'(unknown ...)' is not a fact of the knowledge base, which is closed-world: "
                f"{' '.join(_atom_text(a) for a in atoms)} is false until it is added (e.g. by sensing)",
                start,
            )
        else:
            prob.oneof.append(tuple(atoms))
            self.warn(
                "'(oneof ...)' is kept as a one-of constraint (as update_constraints_oneof stores one) and "
                "its facts are false until added; planners are not given it",
                start,
            )

    def init_element(self, start: int) -> InitFact | InitFunction:
        head = self.peek(1)
        if head in ("forall", "when", "and", "or", "imply", "exists"):
            raise self.error(
                f"'{head}' is not allowed in :init (only ground literals and (= (f ...) value))", start
            )
        if head == "=":
            self.pos += 2
            self.expect("(", "to open the function term of '(= ...)' in :init")
            term = self.function_term({})
            value = self.numeric({})
            self.close("(=")
            number = self.constant_value(value, start)
            if not math.isfinite(number):
                message = "the value of this '(= ...)' is beyond ±1.8e308"
                raise PDDLLimitError(self.source, self.line(start), message)
            return InitFunction(term, number)
        if head == "not":
            self.pos += 2
            self.expect("(", "after 'not'")
            atom = self.atom({})
            self.close("(not")
            return InitFact(atom, negative=True)
        self.pos += 1
        return InitFact(self.atom({}))

    def constant_value(self, expr: NumericExpr, pos: int) -> float:
        """ROSPlan evaluates :init values, so ``(= (f) (* 2 3))`` is accepted as 6."""
        if isinstance(expr, Number):
            return expr.value
        if isinstance(expr, UnaryMinus):
            return -self.constant_value(expr.operand, pos)
        if isinstance(expr, BinaryOp):
            lhs, rhs = self.constant_value(expr.lhs, pos), self.constant_value(expr.rhs, pos)
            if expr.op == "+":
                return lhs + rhs
            if expr.op == "-":
                return lhs - rhs
            if expr.op == "*":
                return lhs * rhs
            if rhs == 0:
                raise self.error("division by zero in an :init value", pos)
            return lhs / rhs
        raise self.error("an :init value must be a number or an expression of numbers", pos)

    def metric(self) -> Metric:
        pos = self.pos
        direction = self.name("'minimize' or 'maximize'")
        if direction not in ("minimize", "maximize"):
            raise self.error(f"expected 'minimize' or 'maximize', found '{direction}'", pos)
        return Metric(direction, self.numeric({}))
