"""Every problem text the tests generate goes through ``read_by_planners``: it must be a problem of
its domain for our reader and for unified-planning's (the reader of the embedded planners)."""

import warnings

from unified_planning.environment import get_environment
from unified_planning.io import PDDLReader

from plp_rosplan.pddl.model import Problem
from plp_rosplan.pddl.reader import read_domain, read_problem


def unified_planning_reads(domain_text: str, problem_text: str) -> bool:
    # The global environment: with one of its own, its reader fails on (:metric ... (total-time)).
    environment = get_environment()
    strict_names = environment.error_used_name
    environment.error_used_name = False  # PDDL lets a type, an object and a predicate share a name
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            PDDLReader(environment).parse_problem_string(domain_text, problem_text)
    except Exception:  # any refusal of its reader is the answer here
        return False
    finally:
        environment.error_used_name = strict_names
    return True


def read_by_planners(domain_text: str, problem_text: str, beyond_unified_planning: str = "") -> Problem:
    """Our reading of a generated problem, after checking that unified-planning reads it too.

    ``beyond_unified_planning`` names a construct of ROSPlan's problems that unified-planning's
    reader does not know (so it refuses the text whoever writes it); the check then asserts that
    refusal, so that the exception is noticed when unified-planning learns the construct.
    """
    problem = read_problem(problem_text, "generated.pddl", read_domain(domain_text, "domain.pddl"))
    reads = unified_planning_reads(domain_text, problem_text)
    assert reads != bool(beyond_unified_planning), beyond_unified_planning or problem_text
    return problem
