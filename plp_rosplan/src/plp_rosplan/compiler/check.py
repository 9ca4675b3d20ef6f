"""``plp compile --check``: re-read what was written with independent readers.

Our own reader checks declarations and arities; unified-planning's PDDL reader (the embedded
planner's) must accept the domain with every problem written; for a classical domain the ``pddl``
package must accept it too.  A rejection is a compiler bug: the compiler must only write PDDL
that these readers take.  unified-planning takes about 10 ms per durative action to read, so this
is not on the default path.
"""

from __future__ import annotations

import warnings
from pathlib import Path

from plp_rosplan.pddl.model import PDDLError
from plp_rosplan.pddl.reader import read_domain_file, read_problem_file


def _own_reader(domain: Path, problems: list[Path]) -> list[str]:
    try:
        model = read_domain_file(str(domain))
        for problem in problems:
            read_problem_file(str(problem), model)
    except PDDLError as error:
        return [f"plp_rosplan PDDL reader: {error}"]
    return []


def _unified_planning(domain: Path, problems: list[Path]) -> list[str]:
    # Imported here: unified-planning takes seconds to load, and only --check needs it.
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import get_environment

    get_environment().credits_stream = None
    found = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for problem in problems:
            try:
                PDDLReader().parse_problem(str(domain), str(problem))
            except Exception as error:  # the reader raises many types; each is a rejection
                found.append(f"unified-planning PDDL reader: {problem.name}: {type(error).__name__}: {error}")
    return found


def _pddl_package(domain: Path, problems: list[Path]) -> list[str]:
    import pddl

    found = []
    for path, parse in ((domain, pddl.parse_domain), *((p, pddl.parse_problem) for p in problems)):
        try:
            parse(str(path))
        except Exception as error:  # lark and pddl raise many types; each is a rejection
            first_line = str(error).strip().splitlines()[0] if str(error).strip() else ""
            found.append(f"pddl package: {path.name}: {type(error).__name__}: {first_line}")
    return found


def check_written(domain: Path, problems: list[Path], classical: bool) -> list[str]:
    """Every rejection of the written files, one line each (empty when all readers accept)."""
    found = _own_reader(domain, problems)
    found += _unified_planning(domain, problems)
    if classical:
        found += _pddl_package(domain, problems)
    return found
