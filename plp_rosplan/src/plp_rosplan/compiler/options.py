"""What kind of PDDL the compiler writes, and the command-line options that choose it.

``plp compile`` takes them to write a domain, ``plp generate`` to know the domain its dispatchers
will run against; declaring them here once keeps the two commands' flags and help the same."""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from enum import Enum


class Mode(str, Enum):
    """NFO: the world state is known, only observed *values* must be made known (``kv_``).
    PO: facts may be unknown; a knowledge translation with assumptions (``know_``/``know_not_``)."""

    NFO = "nfo"
    PO = "po"


@dataclass(frozen=True)
class CompileOptions:
    mode: Mode = Mode.NFO
    temporal: bool = True  # durative actions; False: classical :action (``--classical``)
    numeric: bool = True  # numeric fluents; False: comparisons and assignments are reported
    domain_name: str = "plp_domain"

    @property
    def po(self) -> bool:
        return self.mode is Mode.PO


def add_compile_arguments(parser: argparse.ArgumentParser, description: str) -> None:
    """``--mode``, ``--classical``, ``--no-numeric`` and ``--domain-name``, in a group of their own
    that ``description`` introduces (what the options mean to this command)."""
    group = parser.add_argument_group("compile options", description)
    group.add_argument(
        "--mode",
        choices=[m.value for m in Mode],
        default=Mode.NFO.value,
        help="nfo: the world state is known (default); po: knowledge translation with assumptions",
    )
    group.add_argument(
        "--classical", action="store_true", help="plain :action instead of :durative-action (same costs)"
    )
    group.add_argument(
        "--no-numeric",
        action="store_true",
        help="report numeric conditions and assignments instead of emitting "
        "numeric fluents (for planners without them)",
    )
    group.add_argument(
        "--domain-name",
        default=CompileOptions.domain_name,
        metavar="NAME",
        help="the domain's name (default: %(default)s)",
    )


def compile_options(arguments: argparse.Namespace) -> CompileOptions:
    """The options ``add_compile_arguments`` parsed."""
    return CompileOptions(
        Mode(arguments.mode), not arguments.classical, not arguments.no_numeric, arguments.domain_name
    )
