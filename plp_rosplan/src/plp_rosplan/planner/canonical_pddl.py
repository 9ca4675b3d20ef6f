"""The user's PDDL rewritten in the plain dialect every engine reads, when that loses nothing.

Our reader accepts what ROSPlan's accepts (a dash glued to a type, ``:requirements`` it does not know,
...), the engines' own readers do not: Fast Downward reads ``?r -rover`` as a variable named ``-rover``
and then proves a solvable problem unsolvable.  So the engines are given the files as our writer writes
the parsed model, with the unknown requirements left out.  The rewrite is used only when reading it
back gives the same model; otherwise the engines get the user's files as they are.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from plp_rosplan.pddl.model import Domain, PDDLError, Problem
from plp_rosplan.pddl.reader import KNOWN_REQUIREMENTS, read_domain, read_problem
from plp_rosplan.pddl.writer import write_domain, write_problem


def canonical_files(
    domain: Domain, problem: Problem, folder: Path, deadline: float | None = None
) -> tuple[str, str] | None:
    """Paths of ``domain.pddl`` and ``problem.pddl`` written into ``folder``; None when the rewrite
    would not read back as the same domain and problem.  Reading back stops at ``deadline``
    (``input_limits.ReadingTimedOut``)."""
    plain = replace(domain, requirements=tuple(r for r in domain.requirements if r in KNOWN_REQUIREMENTS))
    domain_text, problem_text = write_domain(plain), write_problem(problem)
    try:
        same = _comparable(read_domain(domain_text, "domain.pddl", deadline)) == _comparable(
            plain
        ) and _comparable(read_problem(problem_text, "problem.pddl", plain, deadline)) == _comparable(problem)
    except PDDLError:
        return None
    if not same:
        return None
    domain_path, problem_path = folder / "domain.pddl", folder / "problem.pddl"
    domain_path.write_text(domain_text, encoding="utf-8")
    problem_path.write_text(problem_text, encoding="utf-8")
    return str(domain_path), str(problem_path)


def _comparable(model: Domain | Problem) -> Domain | Problem:
    """The model without what says where it was read from."""
    if isinstance(model, Domain):
        return replace(model, source="", warnings=[], untyped_types=())
    return replace(model, source="", warnings=[])
