"""The assumptions file of PO mode (``assumptions.json``): what the planner assumes about facts
nobody stated, so that the dispatchers can revise an assumption and ask for a new plan.

Format (JSON, keys sorted, two-space indent; written by :func:`write_assumptions`, read by
:func:`read_assumptions`)::

    {
      "format": "plp_rosplan-assumptions/1",
      "domain": "plp_domain",
      "problem": "plp_domain_problem",
      "predicates": [
        {"predicate": "door_open", "value": true, "strength": "WEAKNC",
         "changed_by": [], "sensed_by": ["observe_door"],
         "reason": "sensed; the actions need it true"}
      ],
      "assumptions": [
        {"predicate": "door_open", "args": ["d1"], "value": true, "strength": "WEAKNC"}
      ]
    }

``predicates`` is the policy, one entry per world predicate: the value an unstated fact of it is
assumed to have, why, and which actions change it or sense it.  ``assumptions`` lists every ground
fact that was assumed (the problem's objects and the domain's constants, by type), in the order of
the problem's ``:init``.  Strengths, as in the 2017 toolchain:

* ``STRONG``: the assumed value is also taken as *known* (``know_p`` or ``know_not_p`` in
  ``:init``): no module can sense it, so only an action failure can revise it;
* ``WEAK``: assumed, not known; a module senses it and some action changes it;
* ``WEAKNC``: assumed, not known; a module senses it and no action changes it ("no change").
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import Any

FORMAT = "plp_rosplan-assumptions/1"


class Strength(str, Enum):
    STRONG = "STRONG"
    WEAK = "WEAK"
    WEAKNC = "WEAKNC"


@dataclass(frozen=True)
class PredicatePolicy:
    predicate: str
    value: bool
    strength: Strength  # of an unstated fact that no sensing or changing action matches
    reason: str
    changed_by: tuple[str, ...] = ()
    sensed_by: tuple[str, ...] = ()


@dataclass(frozen=True)
class Assumption:
    predicate: str
    args: tuple[str, ...]
    value: bool
    strength: Strength

    def __str__(self) -> str:
        atom = f"({' '.join((self.predicate, *self.args))})"
        return f"{atom} {'T' if self.value else 'F'} {self.strength.value}"


@dataclass(frozen=True)
class AssumptionSet:
    domain: str
    problem: str
    predicates: tuple[PredicatePolicy, ...] = ()
    assumptions: tuple[Assumption, ...] = ()

    def assumption(self, predicate: str, args: tuple[str, ...]) -> Assumption | None:
        """The assumption about one ground fact, if it was assumed."""
        return next((a for a in self.assumptions if a.predicate == predicate and a.args == args), None)

    def policy(self, predicate: str) -> PredicatePolicy | None:
        return next((p for p in self.predicates if p.predicate == predicate), None)


class AssumptionFileError(ValueError):
    """An assumptions file that cannot be read; the message names the file and the entry."""


def write_assumptions(assumptions: AssumptionSet) -> str:
    document = {
        "format": FORMAT,
        "domain": assumptions.domain,
        "problem": assumptions.problem,
        "predicates": [
            {
                "predicate": p.predicate,
                "value": p.value,
                "strength": p.strength.value,
                "reason": p.reason,
                "changed_by": list(p.changed_by),
                "sensed_by": list(p.sensed_by),
            }
            for p in assumptions.predicates
        ],
        "assumptions": [
            {"predicate": a.predicate, "args": list(a.args), "value": a.value, "strength": a.strength.value}
            for a in assumptions.assumptions
        ],
    }
    return json.dumps(document, indent=2, sort_keys=True) + "\n"


def _field(entry: Any, key: str, kind: type, where: str) -> Any:
    if not isinstance(entry, dict) or key not in entry:
        raise AssumptionFileError(f"{where}: missing '{key}'")
    value = entry[key]
    if kind is tuple:
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise AssumptionFileError(f"{where}: '{key}' must be a list of names")
        return tuple(value)
    if not isinstance(value, kind):
        raise AssumptionFileError(f"{where}: '{key}' must be a {kind.__name__}")
    return value


def _strength(entry: Any, where: str) -> Strength:
    text = _field(entry, "strength", str, where)
    try:
        return Strength(text)
    except ValueError:
        raise AssumptionFileError(
            f"{where}: strength '{text}' is not one of {', '.join(s.value for s in Strength)}"
        ) from None


def parse_assumptions(text: str, source: str = "<assumptions>") -> AssumptionSet:
    try:
        document = json.loads(text)
    except json.JSONDecodeError as error:
        raise AssumptionFileError(f"{source}:{error.lineno}: not JSON: {error.msg}") from None
    if not isinstance(document, dict) or document.get("format") != FORMAT:
        raise AssumptionFileError(f'{source}: not an assumptions file (expected "format": "{FORMAT}")')
    predicates = []
    for index, entry in enumerate(_field(document, "predicates", list, source)):
        where = f"{source}: predicates[{index}]"
        predicates.append(
            PredicatePolicy(
                _field(entry, "predicate", str, where),
                _field(entry, "value", bool, where),
                _strength(entry, where),
                _field(entry, "reason", str, where),
                _field(entry, "changed_by", tuple, where),
                _field(entry, "sensed_by", tuple, where),
            )
        )
    assumptions = []
    for index, entry in enumerate(_field(document, "assumptions", list, source)):
        where = f"{source}: assumptions[{index}]"
        assumptions.append(
            Assumption(
                _field(entry, "predicate", str, where),
                _field(entry, "args", tuple, where),
                _field(entry, "value", bool, where),
                _strength(entry, where),
            )
        )
    return AssumptionSet(
        _field(document, "domain", str, source),
        _field(document, "problem", str, source),
        tuple(predicates),
        tuple(assumptions),
    )


def read_assumptions(path: str | Path) -> AssumptionSet:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as error:
        raise AssumptionFileError(f"{path}: cannot read it: {error.strerror}") from None
    return parse_assumptions(text, str(path))
