"""What kind of PDDL the compiler writes."""

from __future__ import annotations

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
