"""The domain operator behind each action of the Python action interface's ``~actions``.

ROSPlan's manager looks an operator up only when its action is dispatched, so a YAML file copied from
another project, with entries for actions this domain does not have, starts and runs.  Here the
operators are asked of the KB once at start (a dispatch must not wait for the KB); an entry naming no
operator of the domain is kept with a warning, and each dispatch of it fails with the reason.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from plp_rosplan.kb.kb_services import KnowledgeBaseError
from plp_rosplan.pddl.details import OperatorDetails
from plp_rosplan.yaml_interfaces.action_config import ActionConfig, ConfigError


class ConfiguredOperators:
    """``lookup(name)`` gives an operator's details; a refused lookup means the domain has no such
    operator, any other KB failure is raised.  ``origin`` names where ``~actions`` came from."""

    def __init__(
        self,
        configs: Sequence[ActionConfig],
        lookup: Callable[[str], OperatorDetails],
        origin: str,
        warn: Callable[[str], None],
    ):
        self.details: dict[str, OperatorDetails] = {}
        self._missing: dict[str, str] = {}
        for index, config in enumerate(configs):
            try:
                self.details[config.name] = lookup(config.name)
            except KnowledgeBaseError as error:
                if not error.refused:
                    raise
                entry = f"{origin}[{index}] ({config.name})"
                self._missing[config.name] = (
                    f"the domain has no operator '{config.name}', configured by {entry}"
                )
                warn(
                    f"{entry}: the domain has no operator '{config.name}'; the interface runs without it "
                    "and each dispatch of it fails: remove the entry or correct its name"
                )

    def operator(self, name: str) -> OperatorDetails:
        """The details of a configured action's operator; ConfigError when the domain has none."""
        details = self.details.get(name)
        if details is None:
            raise ConfigError(self._missing.get(name, f"'{name}' is not a configured action"))
        return details
