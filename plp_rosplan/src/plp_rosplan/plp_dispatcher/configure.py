"""From a generated dispatcher's few settings to everything its runtime needs (no rospy).

The generated file names the PLP library, the PLP, its compiled action and the compile options;
this module loads the library, takes the PLP's glue, derives the wiring, imports the message classes
of every channel and asks the compiler how the action stands for the PLP
(:func:`plp_rosplan.compiler.mapping.action_mapping`, with the options the domain was compiled
with, so the dispatcher writes exactly the facts the planner expects).  A channel whose type cannot
be imported (its package is not built here) is not fatal: it is listed in ``unavailable`` with the
glue file and line, the running dispatcher logs it, and an action that needs that channel fails with
that reason instead of hanging.
"""

from __future__ import annotations

import functools
import re
import runpy
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from plp_rosplan.compiler.assumption_file import AssumptionFileError, read_assumptions
from plp_rosplan.compiler.compilation import compile_library
from plp_rosplan.compiler.mapping import ActionMapping, action_mapping, mappings
from plp_rosplan.compiler.options import CompileOptions, Mode
from plp_rosplan.plp.diagnostics import PLPError
from plp_rosplan.plp.glue import Channel, Glue
from plp_rosplan.plp.library_loader import Library, load_library
from plp_rosplan.plp.plp_model import PLP
from plp_rosplan.plp_dispatcher.assumption_revision import AssumptionBook
from plp_rosplan.plp_dispatcher.fleet_dispatch import RobotSettingError, robot_glue
from plp_rosplan.plp_dispatcher.runtime import ActionBinding, Options
from plp_rosplan.runs.message_types import ChannelTypes, MessageTypeError
from plp_rosplan.runs.timeouts import TimeoutPolicy
from plp_rosplan.runs.transports import channel_types
from plp_rosplan.runs.wiring import Wiring, wire

K = TypeVar("K")
V = TypeVar("V")


class ConfigurationError(ValueError):
    """Settings that do not fit the PLP library (the message says what to regenerate or fix)."""


@dataclass(frozen=True)
class DispatcherSettings:
    """What a generated dispatcher file says."""

    plp_dir: str
    plp_name: str
    action: str  # the compiled action's name, as the generator saw it
    compile_options: CompileOptions = CompileOptions()
    assumptions_file: str = ""  # PO mode: the compiler's assumptions.json
    timeouts: TimeoutPolicy = TimeoutPolicy()
    robot: str = ""  # a per-robot PLP: the robot this dispatcher drives (fleet_dispatch)


# The name a generated file gives what it says, so that a process hosting several dispatchers can
# read it without running the file as a node.
DISPATCHER_VARIABLE = "DISPATCHER"


@dataclass(frozen=True)
class DispatcherFile:
    """What ``plp generate`` writes into a dispatcher file: the PLP library (relative to the file,
    or ``$(find pkg)/...``), the PLP and its compiled action, the compile options and the timeout
    defaults."""

    generated_file: str
    plp_dir: str
    plp: str
    action: str
    mode: str = Mode.NFO.value
    temporal: bool = True
    numeric: bool = True
    domain_name: str = CompileOptions().domain_name
    assumptions: str = ""
    timeout_quantile: float = TimeoutPolicy().quantile
    timeout_floor: float = TimeoutPolicy().floor
    default_timeout: float = TimeoutPolicy().default
    timeout_margin: float = TimeoutPolicy().margin

    @property
    def node_name(self) -> str:
        """The node's name when the file runs alone (and its name in a host's logs)."""
        return f"plp_{self.plp}_dispatcher"

    def settings(self, override: Callable[[str, Any], Any], robot: str = "") -> DispatcherSettings:
        """The settings, each timeout default replaced by ``override(name, default)`` (the node's
        parameters)."""
        return DispatcherSettings(
            beside(self.generated_file, self.plp_dir),
            self.plp,
            self.action,
            CompileOptions(Mode(self.mode), self.temporal, self.numeric, self.domain_name),
            beside(self.generated_file, self.assumptions),
            TimeoutPolicy(
                float(override("timeout_quantile", self.timeout_quantile)),
                float(override("timeout_floor", self.timeout_floor)),
                float(override("default_timeout", self.default_timeout)),
                float(override("timeout_margin", self.timeout_margin)),
            ),
            robot=robot,
        )


def read_dispatcher_file(path: str) -> DispatcherFile:
    """The settings of a generated dispatcher file, read without starting it."""
    try:
        variables = runpy.run_path(path, run_name="plp_dispatcher_file")
    except (OSError, SyntaxError) as error:
        raise ConfigurationError(f"{path}: cannot read this dispatcher file: {error}") from None
    found = variables.get(DISPATCHER_VARIABLE)
    if not isinstance(found, DispatcherFile):
        raise ConfigurationError(
            f"{path}: not a dispatcher file of this plp_rosplan (no {DISPATCHER_VARIABLE} = "
            "DispatcherFile(...)): run plp generate again"
        )
    return found


@dataclass(frozen=True)
class Configuration:
    plp: PLP
    glue: Glue | None
    wiring: Wiring
    binding: ActionBinding
    options: Options
    assumptions: AssumptionBook | None = None
    types: Mapping[Channel, ChannelTypes] = field(default_factory=dict)
    unavailable: Mapping[Channel, str] = field(default_factory=dict)
    robot: str = ""


def channel_problem(glue: Glue, channel: Channel, reason: str) -> str:
    where = f"{glue.source}:{channel.line}" if glue.source is not None else f"line {channel.line}"
    return f"{where}: {channel.kind.value} {channel.name}: {reason}"


def import_types(glue: Glue | None) -> tuple[dict[Channel, ChannelTypes], dict[Channel, str]]:
    """The classes of every channel of ``glue``, and why each missing one is missing."""
    types: dict[Channel, ChannelTypes] = {}
    unavailable: dict[Channel, str] = {}
    if glue is None:
        return types, unavailable
    for channel in glue.channels():
        try:
            types[channel] = channel_types(glue, channel)
        except MessageTypeError as error:
            unavailable[channel] = str(error)
    return types, unavailable


def configure(
    settings: DispatcherSettings, library: Library | None = None, mapping: ActionMapping | None = None
) -> Configuration:
    """Raises :class:`~plp_rosplan.plp.diagnostics.PLPError` for PLP or glue files with errors,
    :class:`ConfigurationError` when the settings no longer match them.  ``mapping``: the PLP's
    action as the library compiles with the settings' options, when the caller has it."""
    library = library or load_library(settings.plp_dir)
    plp = library.plps.get(settings.plp_name)
    if plp is None:
        raise ConfigurationError(
            f"{settings.plp_dir} has no PLP named '{settings.plp_name}' "
            "(was it renamed? run plp generate again)"
        )
    mapping = mapping or action_mapping(plp, library, settings.compile_options)
    if mapping.action_name != settings.action:
        raise ConfigurationError(
            f"{plp.name} now compiles to action '{mapping.action_name}', not "
            f"'{settings.action}': run plp generate again"
        )
    try:
        glue = robot_glue(plp, library.glue_for(plp.name), settings.robot)
    except RobotSettingError as error:
        raise ConfigurationError(str(error)) from None
    types, missing = import_types(glue)
    unavailable = (
        {channel: channel_problem(glue, channel, reason) for channel, reason in missing.items()}
        if glue is not None
        else {}
    )
    assumptions = None
    if settings.compile_options.po and settings.assumptions_file:
        assumptions = AssumptionBook(read_assumptions(settings.assumptions_file).assumptions)
    return Configuration(
        plp,
        glue,
        wire(plp, glue),
        ActionBinding.of(mapping),
        Options(settings.timeouts, settings.compile_options.po),
        assumptions,
        types,
        unavailable,
        settings.robot,
    )


# What stops one dispatcher from starting; the others of the same process go on.
CONFIGURATION_ERRORS = (PLPError, ConfigurationError, AssumptionFileError, ValueError, OSError)


def _once(made: dict[K, V | Exception], key: K, make: Callable[[], V]) -> V:
    """``make()`` once per ``key``; the error it raised is raised again for every later caller."""
    if key not in made:
        try:
            made[key] = make()
        except CONFIGURATION_ERRORS as error:
            made[key] = error
    found = made[key]
    if isinstance(found, Exception):
        raise found
    return found


def _mappings(library: Library, options: CompileOptions) -> dict[str, ActionMapping]:
    return mappings(compile_library(library, options))


def configure_all(settings: Sequence[DispatcherSettings]) -> list[Configuration | Exception]:
    """The configuration of each dispatcher, or the error that stops it, in order.  Each PLP
    library is loaded, and compiled per set of options, once for all the dispatchers that use it."""
    libraries: dict[str, Library | Exception] = {}
    compiled: dict[tuple[str, CompileOptions], dict[str, ActionMapping] | Exception] = {}
    results: list[Configuration | Exception] = []
    for one in settings:
        try:
            library = _once(libraries, one.plp_dir, functools.partial(load_library, one.plp_dir))
            compile_once = functools.partial(_mappings, library, one.compile_options)
            found = _once(compiled, (one.plp_dir, one.compile_options), compile_once)
            results.append(configure(one, library, found.get(one.plp_name)))
        except CONFIGURATION_ERRORS as error:
            results.append(error)
    return results


_FIND = re.compile(r"^\$\(find ([^)\s]+)\)(/.*)?$")


@functools.cache
def find_package(name: str) -> str:
    """The folder of catkin package ``name`` (rospkg reads ROS_PACKAGE_PATH; no master needed).
    Kept per process: each lookup walks the package path, and a process hosting several
    dispatchers asks for the same package once per dispatcher."""
    import rospkg  # only when a path names a package

    try:
        return str(rospkg.RosPack().get_path(name))
    except rospkg.ResourceNotFound:
        raise ConfigurationError(f"package '{name}' is not found: is its workspace sourced?") from None


def beside(generated_file: str, path: str) -> str:
    """``path`` as a generated file writes it: ``$(find pkg)/sub`` inside a package, else relative
    to that file."""
    if not path:
        return path
    found = _FIND.match(path)
    if found is not None:
        return str(Path(find_package(found.group(1)) + (found.group(2) or "")).resolve())
    candidate = Path(path)
    return str(
        candidate
        if candidate.is_absolute()
        else (Path(generated_file).resolve().parent / candidate).resolve()
    )
