"""The values a running PLP's conditions see: parameters, constants and the variables bound from them.

Parameters get their values from the dispatched action and the message store (execution and stored
inputs) or from messages the module and its sensors publish (readings).  An indexed parameter such as
``gateway_location(gateway)`` holds one value per index: the index is the current value of the
parameters named by its fields (``gateway`` = ``door1``), as :class:`Environment` expects.  Variables
are computed from the glue's ``variable_binding`` expressions each time an environment is built; a
binding that cannot be evaluated yet (a topic has not published) leaves its variable unbound.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from plp_rosplan.plp.evaluation import Environment, EvaluationError, UnboundName, evaluate, read_path
from plp_rosplan.plp.glue import VariableBinding
from plp_rosplan.plp.plp_model import PLP, Parameter
from plp_rosplan.runs.wiring import Route


class ParameterValues:
    """Current values by parameter name, and which parameters were set since the module started."""

    def __init__(self, plp: PLP, bindings: Iterable[VariableBinding] = ()):
        self.plp = plp
        self.bindings = tuple(bindings)
        self._values: dict[str, Any] = {}
        self._fresh: set[str] = set()
        self._constants = self._evaluate_constants()

    def _evaluate_constants(self) -> dict[str, Any]:
        values: dict[str, Any] = {}
        for constant in self.plp.constants:
            if constant.value is None:
                continue
            try:
                values[constant.name] = evaluate(constant.value, Environment(values))
            except EvaluationError:
                continue  # left unbound: a constant naming an object stays that object's name
        return values

    def copy(self) -> ParameterValues:
        """Values to read a message into without touching these (indexed tables are copied when
        written, so sharing them is safe)."""
        twin = ParameterValues.__new__(ParameterValues)
        twin.plp, twin.bindings, twin._constants = self.plp, self.bindings, self._constants
        twin._values, twin._fresh = dict(self._values), set(self._fresh)
        return twin

    # ------------------------------------------------------------ writing

    def start_run(self, execution: Mapping[Parameter, Any]) -> None:
        """A new run: execution and stored values replace the old ones, outputs are forgotten
        (a stale result of the previous run must not end this one), sensor inputs are kept."""
        outputs = {p.name for p in self.plp.output_parameters}
        for name in list(self._values):
            if name in outputs or self.plp.parameter(name) in self.plp.execution_parameters:
                del self._values[name]
        self._fresh.clear()
        for parameter in sorted(execution, key=lambda p: bool(p.fields)):
            self.set(parameter, execution[parameter])

    def index_of(self, parameter: Parameter) -> Any:
        """The index under which ``parameter``'s value is kept now (None: unindexed); raises
        :class:`EvaluationError` when a field parameter has no value yet."""
        if not parameter.fields:
            return None
        known = {**self._constants, **self._values}
        index = []
        for name in parameter.fields:
            if name in known:
                index.append(_as_key(known[name]))
            elif self.plp.parameter(name) is not None:
                raise UnboundName(name, f"'{parameter.ref}' is indexed by '{name}', which has no value yet")
            else:
                index.append(name)  # an object named in the PLP itself
        return index[0] if len(index) == 1 else tuple(index)

    def set(self, parameter: Parameter, value: Any) -> None:
        if parameter.fields:
            table = self._values.get(parameter.name)
            table = dict(table) if isinstance(table, Mapping) else {}
            table[self.index_of(parameter)] = value
            value = table
        self._values[parameter.name] = value
        self._fresh.add(parameter.name)

    def read(self, routes: Iterable[Route], message: Any) -> list[str]:
        """Takes every routed parameter out of ``message``; returns what could not be read, why."""
        problems = []
        for route in routes:
            try:
                value = (
                    message if route.location.field is None else read_path(message, route.location.field.path)
                )
                self.set(route.parameter, value)
            except UnboundName:
                continue  # indexed by a parameter that has no value outside a run: nothing to keep
            except EvaluationError as error:
                problems.append(f"{route.parameter.ref} from {route.channel.name}: {error}")
        return problems

    # ------------------------------------------------------------ reading

    def value(self, parameter: Parameter) -> Any:
        """The parameter's value at its current index; :class:`EvaluationError` if it has none."""
        env = Environment(self._values)
        if not parameter.fields:
            return env.lookup(parameter.name)
        index = self.index_of(parameter)
        return env.lookup_indexed(parameter.name, index if isinstance(index, tuple) else (index,))

    def has_fresh(self, parameter: Parameter) -> bool:
        """Whether the parameter got a value (at its current index) since the run started."""
        if parameter.name not in self._fresh:
            return False
        try:
            self.value(parameter)
        except EvaluationError:
            return False
        return True

    def environment(self, at_start: Environment | None = None) -> Environment:
        """Constants, parameters and the variables their bindings give now."""
        values: dict[str, Any] = {**self._constants, **self._values}
        pending = list(self.bindings)
        # Bindings may use each other; each pass binds what it can until nothing changes.
        while pending:
            progress = []
            for binding in pending:
                try:
                    values[binding.variable] = evaluate(binding.expression, Environment(values, at_start))
                    progress.append(binding)
                except EvaluationError:
                    continue
            if not progress:
                break
            pending = [b for b in pending if b not in progress]
        return Environment(values, at_start)


def _as_key(value: Any) -> Any:
    """Indices are object names; a value that is not hashable cannot index anything."""
    try:
        hash(value)
    except TypeError:
        raise EvaluationError(f"{value!r} cannot index a parameter") from None
    return value
