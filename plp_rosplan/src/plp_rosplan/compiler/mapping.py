"""What was compiled for each PLP, for the dispatcher generator and the dispatcher runtime.

A dispatcher must put what its module observed into the KB with exactly the facts the planner
expects, without re-deriving the compiler's naming rules.  :func:`action_mapping` gives, per PLP:

* ``action_name`` and ``parameters`` (dispatch name without ``?``, PLP parameter, PDDL type), in
  the action's parameter order; ``dispatcher_filled``: the execution parameters that are not action
  parameters (observed values and indexed ones), which the dispatcher takes from the message store;
* ``produces``: the ``kv_`` fact the action makes true (observe PLPs), ``requires``: the ``kv_``
  facts it needs, as :class:`FactPattern`;
* ``sensed``: for observe-condition and detect PLPs, the literals of the sensed condition
  (predicate, arguments, sign) whose truth the dispatcher writes into the KB;
* ``resources`` (``free_`` facts held while running) and ``lock`` (the ``idle_`` fact), empty in a
  classical domain; ``duration``, ``cost`` and ``success_probability`` as compiled.

A :class:`FactPattern` grounds with the ``action_dispatch`` parameters
(:meth:`FactPattern.ground`) or with the PLP's own index values (:meth:`FactPattern.ground_fields`),
and carries ``keys``, the predicate's declared parameter names, which ROSPlan's KB uses as the
keys of a fact's values.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from plp_rosplan.compiler.actions import ActionSchema, KnownValue
from plp_rosplan.compiler.compilation import Compilation, compile_library
from plp_rosplan.compiler.options import CompileOptions
from plp_rosplan.pddl.model import And, Atom, Domain, Not, as_literal, literal_atom
from plp_rosplan.plp.library_loader import Library
from plp_rosplan.plp.plp_model import PLP, PLPKind


@dataclass(frozen=True)
class MappedParameter:
    name: str  # as action_dispatch names it: the PDDL variable without "?"
    plp_name: str
    type: str


@dataclass(frozen=True)
class FactPattern:
    """A fact with action variables (``?gateway``) or constants (``kitchen``) as arguments."""

    predicate: str
    args: tuple[str, ...]
    keys: tuple[str, ...]
    positive: bool = True
    value: str | None = None  # the PLP value a kv_ fact is about
    fields: tuple[str, ...] = ()  # the PLP index fields, one per argument of a kv_ fact

    def ground(self, arguments: Mapping[str, str]) -> tuple[str, tuple[str, ...]]:
        """(predicate, objects) with ``arguments`` the dispatch parameters (names without ``?``)."""
        objects = []
        for arg in self.args:
            if not arg.startswith("?"):
                objects.append(arg)
                continue
            try:
                objects.append(arguments[arg[1:]])
            except KeyError:
                raise ValueError(
                    f"fact ({self.predicate} {' '.join(self.args)}) needs the action "
                    f"parameter '{arg[1:]}', which the dispatch does not give"
                ) from None
        return self.predicate, tuple(objects)

    def ground_fields(self, values: Mapping[str, str]) -> tuple[str, tuple[str, ...]]:
        """(predicate, objects) of a ``kv_`` fact from the PLP index values, e.g. an observed
        ``gateway_location(gateway)`` with ``{"gateway": "door1"}``."""
        objects = []
        for arg, plp_field in zip(self.args, self.fields):
            if not arg.startswith("?"):
                objects.append(arg)
            elif plp_field in values:
                objects.append(values[plp_field])
            else:
                raise ValueError(f"'{self.value}' is indexed by '{plp_field}', which has no value")
        return self.predicate, tuple(objects)


@dataclass(frozen=True)
class ActionMapping:
    plp_name: str
    kind: PLPKind
    action_name: str
    durative: bool
    parameters: tuple[MappedParameter, ...]
    dispatcher_filled: tuple[str, ...]
    produces: FactPattern | None
    requires: tuple[FactPattern, ...]
    sensed: tuple[FactPattern, ...]
    resources: tuple[str, ...]
    lock: str | None
    duration: int
    cost: int
    success_probability: float

    def parameter(self, plp_name: str) -> MappedParameter | None:
        return next((p for p in self.parameters if p.plp_name == plp_name), None)


def _pattern(
    atom: Atom, domain: Domain, positive: bool = True, known: KnownValue | None = None
) -> FactPattern:
    declaration = domain.predicate(atom.predicate)
    keys = tuple(p.name.lstrip("?") for p in declaration.params) if declaration else ()
    args = tuple(a.name for a in atom.args)
    if known is None:
        return FactPattern(atom.predicate, args, keys, positive)
    return FactPattern(atom.predicate, args, keys, positive, known.value, known.fields)


def _sensed_literals(schema: ActionSchema, domain: Domain) -> tuple[FactPattern, ...]:
    sensed = schema.sensed
    literals = list(sensed.operands) if isinstance(sensed, And) else [sensed] if sensed else []
    patterns = []
    for part in literals:
        literal = as_literal(part)
        if literal is None:
            return ()
        patterns.append(_pattern(literal_atom(literal), domain, not isinstance(literal, Not)))
    return tuple(patterns)


def mapping_of(schema: ActionSchema, domain: Domain) -> ActionMapping:
    """The mapping of one compiled schema within its domain."""
    return ActionMapping(
        plp_name=schema.plp.name,
        kind=schema.plp.kind,
        action_name=schema.name,
        durative=any(a.durative for a in domain.actions if a.name == schema.name),
        parameters=tuple(MappedParameter(p.name, p.plp_name, p.variable.type) for p in schema.parameters),
        dispatcher_filled=tuple(
            p.name
            for p in schema.plp.execution_parameters
            if all(m.plp_name != p.name for m in schema.parameters)
        ),
        produces=(_pattern(schema.produces.atom, domain, known=schema.produces) if schema.produces else None),
        requires=tuple(_pattern(k.atom, domain, known=k) for k in schema.requires),
        sensed=_sensed_literals(schema, domain),
        resources=tuple(schema.resources),
        lock=schema.lock or None,
        duration=schema.duration,
        cost=schema.cost,
        success_probability=schema.probability,
    )


def mappings(compilation: Compilation) -> dict[str, ActionMapping]:
    """The mapping of every PLP of a compilation, by PLP name."""
    return {schema.plp.name: mapping_of(schema, compilation.domain) for schema in compilation.schemas}


def action_mapping(
    plp: PLP | str, library: Library | Mapping[str, PLP], options: CompileOptions = CompileOptions()
) -> ActionMapping:
    """The mapping of ``plp`` (a PLP or its name) compiled within ``library`` with ``options``."""
    name = plp if isinstance(plp, str) else plp.name
    compilation = compile_library(library, options)
    schema = next((s for s in compilation.schemas if s.plp.name == name), None)
    if schema is None:
        raise ValueError(f"no PLP named '{name}' in the library")
    return mapping_of(schema, compilation.domain)
