"""How PLP names become PDDL names, and the names the compiler makes up.

PDDL readers in the ROSPlan world (VAL, and therefore ROSPlan's KB) lower-case every identifier, so
the compiler writes lower-case names: PLP ``areaA`` is the action parameter ``?areaa``.  A name that
still is not a PDDL identifier (it must start with a letter and hold only letters, digits, ``_``
and ``-``) gets its other characters replaced by ``_`` and, if needed, a leading ``n``; the caller
reports such changes.

Made-up predicates and functions, each a fixed prefix before a PDDL name:

* ``kv_<value>`` - the value of a PLP parameter (or the result of a sensing module) is known;
* ``free_<resource>`` - an exclusive resource is not in use;
* ``idle_<plp>`` - the module is not running (a module runs one action at a time);
* ``know_<p>`` / ``know_not_<p>`` - in PO mode, predicate ``p`` is known true / known false;
* ``total-cost`` - the function the action costs increase.

PLP predicates may not start with these prefixes, and PLP names may not be PDDL keywords.
"""

from __future__ import annotations

import re
from functools import lru_cache

KNOWN_VALUE_PREFIX = "kv_"
FREE_RESOURCE_PREFIX = "free_"
IDLE_MODULE_PREFIX = "idle_"
KNOW_TRUE_PREFIX = "know_"
KNOW_FALSE_PREFIX = "know_not_"
TOTAL_COST = "total-cost"
DURATION_VARIABLE = "?duration"

RESERVED_PREFIXES = (KNOWN_VALUE_PREFIX, FREE_RESOURCE_PREFIX, IDLE_MODULE_PREFIX, KNOW_TRUE_PREFIX)

# Words a PDDL reader takes for syntax when they stand where a predicate or function name goes.
PDDL_KEYWORDS = frozenset(
    {
        "and",
        "or",
        "not",
        "imply",
        "forall",
        "exists",
        "when",
        "either",
        "assign",
        "increase",
        "decrease",
        "scale-up",
        "scale-down",
        "define",
        "domain",
        "problem",
        "object",
        "number",
        "total-time",
        TOTAL_COST,
    }
)

_IDENTIFIER = re.compile(r"[a-z][a-z0-9_-]*")
_NOT_IDENTIFIER_CHARACTER = re.compile(r"[^a-z0-9_-]")


@lru_cache(maxsize=16_384)
def pddl_name(name: str) -> str:
    """``name`` lower-cased and made a PDDL identifier (kept per text: a library's actions ask for
    the same few names thousands of times)."""
    lowered = name.strip().lower()
    if _IDENTIFIER.fullmatch(lowered):
        return lowered
    cleaned = _NOT_IDENTIFIER_CHARACTER.sub("_", lowered)
    return cleaned if cleaned[:1].isalpha() else "n" + cleaned


def changed_beyond_case(name: str) -> bool:
    """Whether :func:`pddl_name` had to do more than lower-case ``name``."""
    return pddl_name(name) != name.strip().lower()


def variable(name: str) -> str:
    """The PDDL variable for a PLP parameter or quantified variable: ``areaA`` -> ``?areaa``."""
    return "?" + pddl_name(name)


def known_value(value_name: str) -> str:
    return KNOWN_VALUE_PREFIX + pddl_name(value_name)


def free_resource(resource_name: str) -> str:
    return FREE_RESOURCE_PREFIX + pddl_name(resource_name)


def idle_module(plp_name: str) -> str:
    return IDLE_MODULE_PREFIX + pddl_name(plp_name)


def know_true(predicate: str) -> str:
    return KNOW_TRUE_PREFIX + predicate


def know_false(predicate: str) -> str:
    return KNOW_FALSE_PREFIX + predicate


def reserved_prefix(name: str) -> str | None:
    """The made-up-name prefix ``name`` starts with, if any."""
    return next((p for p in RESERVED_PREFIXES if name.startswith(p)), None)
