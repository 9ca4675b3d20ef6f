"""The parameter labels of the domain's predicates and functions (the KB's keys, e.g. the ``place``
of ``(robot_at ?place - waypoint)``, which a goal written by hand uses).

They come from one place the user controls:

1. ``predicates.pddl`` beside the PLPs (the folder of any PLP of the library): ``(:predicates ...)``
   and ``(:functions ...)`` sections as in a domain, with a ``(:types ...)`` section for the types
   they name.  A predicate declared there with the arity the PLPs use gets its labels.
2. Otherwise the argument's type: ``(robot_at ?waypoint - waypoint)``, numbered where the type
   repeats (``(connected ?waypoint1 ?waypoint2 - waypoint)``).  A position without a type
   (``object``) keeps the parameter name of the first PLP that uses the predicate.

The declared types are not imposed: they are what the PLPs' parameters say; a declaration whose
types differ gets a warning, as does one of the wrong arity (its labels are then not used).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from plp_rosplan.pddl.model import PDDLError, Signature
from plp_rosplan.pddl.reader import read_domain
from plp_rosplan.plp.plp_model import PLP

PREDICATES_FILE = "predicates.pddl"
OBJECT = "object"


@dataclass(frozen=True)
class DeclaredSignatures:
    """The library's own declarations by name, with the file that made them."""

    signatures: Mapping[str, Signature] = field(default_factory=dict)
    files: Mapping[str, Path] = field(default_factory=dict)


@dataclass(frozen=True)
class DeclarationProblem:
    file: Path
    line: int
    message: str
    is_error: bool = True


def read_declarations(plps: Mapping[str, PLP]) -> tuple[DeclaredSignatures, list[DeclarationProblem]]:
    """The ``predicates.pddl`` files of the PLPs' folders, read; a file that does not read is one
    error at its line."""
    folders = sorted({p.source.parent for p in plps.values() if p.source is not None})
    signatures: dict[str, Signature] = {}
    files: dict[str, Path] = {}
    problems = []
    for path in (folder / PREDICATES_FILE for folder in folders):
        if not path.is_file():
            continue
        try:
            text = path.read_text(encoding="utf-8")
            wrapped = text if text.lstrip().startswith("(define") else f"(define (domain declared) {text}\n)"
            domain = read_domain(wrapped, str(path))
        except (OSError, UnicodeDecodeError) as error:
            problems.append(DeclarationProblem(path, 0, f"cannot read the declarations: {error}"))
            continue
        except PDDLError as error:
            problems.append(DeclarationProblem(path, error.line, error.message))
            continue
        for signature in (*domain.predicates, *domain.functions):
            known = files.get(signature.name)
            if known is not None and signatures[signature.name] != signature:
                problems.append(
                    DeclarationProblem(
                        path, signature.line, f"'{signature.name}' is declared differently in {known}"
                    )
                )
                continue
            signatures.setdefault(signature.name, signature)
            files.setdefault(signature.name, path)
    return DeclaredSignatures(signatures, files), problems


def labels(types: Sequence[str], first_use_names: Sequence[str]) -> list[str]:
    """The neutral labels: the type where there is one (numbered when it repeats), else the name
    the first use gave; a label taken twice becomes ``argN``."""
    repeats = Counter(t for t in types if t != OBJECT)
    counted: Counter[str] = Counter()
    found, seen = [], set()
    for position, (type_name, written) in enumerate(zip(types, first_use_names)):
        if type_name == OBJECT:
            label = written
        elif repeats[type_name] > 1:
            counted[type_name] += 1
            label = f"?{type_name}{counted[type_name]}"
        else:
            label = f"?{type_name}"
        if label in seen:
            label = f"?arg{position + 1}"
        seen.add(label)
        found.append(label)
    return found


def declared_labels(
    declared: DeclaredSignatures, name: str, types: Sequence[str]
) -> tuple[list[str] | None, DeclarationProblem | None]:
    """The labels ``predicates.pddl`` gives ``name`` as compiled with ``types``, or None; and a
    warning when the declaration does not fit."""
    signature = declared.signatures.get(name)
    if signature is None:
        return None, None
    path = declared.files[name]
    if len(signature.params) != len(types):
        return None, DeclarationProblem(
            path,
            signature.line,
            f"'{name}' is declared with {len(signature.params)} argument(s) but the PLPs use "
            f"{len(types)}; its labels are not used",
            is_error=False,
        )
    written = [p.type or OBJECT for p in signature.params]
    problem = None
    if written != list(types):
        problem = DeclarationProblem(
            path,
            signature.line,
            f"'{name}' is declared with the types ({' '.join(written)}) but the PLPs give "
            f"({' '.join(types)}); the domain keeps the PLPs' types",
            is_error=False,
        )
    return [p.name for p in signature.params], problem
