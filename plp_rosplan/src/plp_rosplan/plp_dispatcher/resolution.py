"""Where each execution parameter's value comes from when an action is dispatched.

In this order:
1. the dispatched PDDL argument, when the PLP parameter is an action parameter and the module wants
   text (or a number, a boolean) there: the object name itself;
2. the message store, when the module wants a message: under the object name (the user's
   "symbolic object -> concrete value" table, as mongodb_store was used) and under
   ``output_<parameter>`` / ``output_<parameter>(<index>)``, where an earlier module's output was
   kept (:func:`output_keys`); an indexed parameter tries its index first, since the object the
   planner passes for it is only a stand-in;
3. the glue, when its ``<trigger>`` writes a constant into the field.
Anything else is a parameter with no way to be set, and the dispatch fails naming it.  Input
parameters that no topic carries are looked up in the store too (the observed ``gateway_location``
an earlier module stored), and left unknown when absent.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from plp_rosplan.plp.plp_model import PLP, Parameter
from plp_rosplan.runs.message_types import BUILTIN_TYPES


class MessageStore(Protocol):
    def get(self, name: str, ros_type: str | None) -> Any | None:
        """The value stored under ``name`` (of ``ros_type`` when given), None if there is none."""

    def put(self, name: str, value: Any) -> None: ...


def output_keys(parameter: Parameter, index: Sequence[str]) -> list[str]:
    """The names an output value is stored under: ``output_<name>`` (``output_<name>(a,b)`` when
    indexed) and, for a value indexed by one object, that object's name."""
    if not parameter.fields:
        return [f"output_{parameter.name}"]
    keys = [f"output_{parameter.name}({','.join(str(i) for i in index)})"]
    if len(index) == 1:
        keys.append(str(index[0]))
    return keys


@dataclass(frozen=True)
class Resolution:
    values: Mapping[Parameter, Any]
    problems: tuple[str, ...] = ()
    sources: Mapping[str, str] | None = None  # parameter -> where its value came from (for logs)
    unresolved: tuple[Parameter, ...] = ()  # the parameters the problems name


def _wants_text(ros_type: str | None) -> bool:
    return ros_type is None or ros_type in BUILTIN_TYPES


def resolve(
    plp: PLP,
    pddl_keys: Mapping[str, str],
    dispatched: Mapping[str, str],
    store: MessageStore,
    expected_type: Callable[[Parameter], str | None],
    set_by_glue: Callable[[Parameter], bool],
    stored_inputs: Sequence[Parameter] = (),
) -> Resolution:
    """``pddl_keys`` maps PLP parameter names to PDDL action parameter names; ``dispatched`` the
    PDDL parameter names to objects; ``stored_inputs`` are input parameters to look up in the store."""
    values: dict[Parameter, Any] = {}
    sources: dict[str, str] = {}
    problems: list[str] = []
    unresolved: list[Parameter] = []
    # An index names objects: the dispatched ones, not what they resolved to in the store.
    objects = {name: dispatched[key] for name, key in pddl_keys.items() if key in dispatched}
    for parameter in plp.execution_parameters:
        wanted = expected_type(parameter)
        key = pddl_keys.get(parameter.name)
        obj = dispatched.get(key) if key is not None else None
        if obj is not None and _wants_text(wanted):
            values[parameter], sources[parameter.name] = obj, f"PDDL argument {key}"
            continue
        index = _index(parameter, objects)
        named = [obj] if obj is not None else []
        # An indexed value is stored per index; the planner's object for it is only a stand-in.
        candidates = (
            output_keys(parameter, index) + named
            if parameter.fields
            else named + output_keys(parameter, index)
        )
        found = _first_stored(store, candidates, wanted)
        if found is not None:
            values[parameter], sources[parameter.name] = found[1], f"message store '{found[0]}'"
        elif set_by_glue(parameter):
            sources[parameter.name] = "glue trigger constant"
        else:
            problems.append(_unset(parameter, key, obj, wanted, candidates))
            unresolved.append(parameter)
    for parameter in stored_inputs:
        found = _first_stored(store, output_keys(parameter, _index(parameter, objects)), None)
        if found is not None:
            values[parameter], sources[parameter.name] = found[1], f"message store '{found[0]}'"
    return Resolution(values, tuple(problems), sources, tuple(unresolved))


def _index(parameter: Parameter, objects: Mapping[str, str]) -> list[str]:
    return [objects.get(f, f) for f in parameter.fields]


def _first_stored(store: MessageStore, names: Sequence[str], ros_type: str | None) -> tuple[str, Any] | None:
    for name in names:
        value = store.get(name, ros_type)
        if value is not None:
            return name, value
    return None


def _unset(
    parameter: Parameter, key: str | None, obj: str | None, wanted: str | None, looked: Sequence[str]
) -> str:
    where = ", ".join(f"'{n}'" for n in looked)
    if obj is not None:
        return (
            f"execution parameter {parameter.ref} needs a {wanted} for object '{obj}', but the "
            f"message store has none under {where}"
        )
    origin = (
        f"action parameter {key} was not dispatched"
        if key is not None
        else "it is not a parameter of the compiled action"
    )
    return (
        f"execution parameter {parameter.ref} has no value: {origin}, the message store has "
        f"nothing under {where}, and the glue's trigger sets no constant for it"
    )
