"""ROSPlan's sensing interface (``rosplan_sensing_interface/scripts/sensing_interface.py``), Python 3.

Turns ROS topics and services into knowledge-base facts and functions, as configured in ``~topics`` and
``~services`` (see :mod:`plp_rosplan.yaml_interfaces.sensing_config`).  ``~knowledge_base`` (default
``/rosplan_knowledge_base``), ``~main_rate`` (Hz, default 10) and ``~functions`` (a list whose first
element is the path of a Python file, ``$(find pkg)`` expanded; its functions named after predicates
compute values from ``(msg, params)`` (``params[i]``: the objects parameter i stands for),
``req_<predicate>()`` builds service requests; it sees ``rospy`` and
``get_kb_attribute(name)``).  Every configured predicate is declared sensed; changed values go to the
KB in one ``update_array`` per period, all ADD_KNOWLEDGE (a false fact as a negative one); when
another client changes the KB, every sensed value is sent again.
"""

from __future__ import annotations

import importlib
import importlib.util
import re
import sys
import threading
from collections.abc import Callable
from types import ModuleType
from typing import Any

import rospkg
import rospy
from diagnostic_msgs.msg import KeyValue
from rosplan_knowledge_msgs.msg import KnowledgeItem, StatusUpdate
from rosplan_knowledge_msgs.srv import (
    GetAttributeService,
    GetDomainAttributeService,
    GetDomainPredicateDetailsService,
    GetInstanceService,
    KnowledgeUpdateServiceArray,
    SetNamedBool,
)

from plp_rosplan.kb.kb_client import KnowledgeBaseClient
from plp_rosplan.kb.kb_services import KNOWLEDGE_BASE_NODE, KnowledgeBaseError
from plp_rosplan.ros_node_support import param
from plp_rosplan.runs.message_types import MessageTypeError, import_class
from plp_rosplan.yaml_interfaces.action_config import fill_message
from plp_rosplan.yaml_interfaces.sensing_config import (
    Arguments,
    SensedCache,
    SensingConfigError,
    Source,
    compute,
    groundings,
    read_sources,
    sensed_values,
)

_FIND = re.compile(r"\$\(find ([^)\s]+)\)")
ADD_KNOWLEDGE = 0


def _load_script(path: str, kb_attribute: Callable[[str], list]) -> ModuleType:
    path = _FIND.sub(lambda m: rospkg.RosPack().get_path(m.group(1)), path)
    spec = importlib.util.spec_from_file_location("sensing_functions", path)
    if spec is None or spec.loader is None:
        raise SensingConfigError(f"~functions: cannot load the script '{path}'")
    module = importlib.util.module_from_spec(spec)
    module.__dict__.update(rospy=rospy, get_kb_attribute=kb_attribute)
    try:
        spec.loader.exec_module(module)
    except (OSError, SyntaxError) as error:
        raise SensingConfigError(f"~functions: cannot load the script '{path}': {error}") from None
    return module


def _import(ros_type: str, kind: str) -> Any:
    package, _, name = ros_type.partition("/")
    try:
        return import_class(f"{package}.{kind}", name)
    except MessageTypeError as error:
        raise SensingConfigError(f"cannot import the type {ros_type}: {error}") from None


class SensingInterface:
    def __init__(self) -> None:
        self.kb = KnowledgeBaseClient(str(param("knowledge_base", "/" + KNOWLEDGE_BASE_NODE)))
        sources = read_sources(param("topics", None), param("services", None))
        functions = param("functions", None)
        self.script = _load_script(str(functions[0]), self._kb_attribute) if functions else None
        self.cache = SensedCache()
        self._lock = threading.Lock()
        self.labels: dict[str, list[str]] = {}
        self.is_function: set[str] = set()
        self.grounded: dict[int, list[Arguments]] = {}
        declared = self._functions()
        for index, source in enumerate(sources):
            self.grounded[index] = self._ground(source, declared)
        for name in {s.predicate for s in sources} - self.is_function:
            self.kb.call("update_sensed_predicates", SetNamedBool, name, True)
        for index, source in enumerate(sources):
            self._connect(index, source)
        rospy.Subscriber(self.kb.path("status/update"), StatusUpdate, self._kb_changed)
        rate = float(param("main_rate", 10.0))
        rospy.Timer(rospy.Duration(1.0 / max(rate, 0.1)), self._flush)

    def _functions(self) -> dict[str, list[tuple[str, str]]]:
        reply = self.kb.call("domain/functions", GetDomainAttributeService)
        return {f.name: [(kv.key, kv.value) for kv in f.typed_parameters] for f in reply.items}

    def _ground(self, source: Source, functions: dict[str, list[tuple[str, str]]]) -> list[Arguments]:
        if source.predicate in functions:
            typed = functions[source.predicate]
            self.is_function.add(source.predicate)
        else:
            try:
                reply = self.kb.call(
                    "domain/predicate_details", GetDomainPredicateDetailsService, source.predicate
                )
            except KnowledgeBaseError:
                raise SensingConfigError(
                    f"'{source.predicate}' is neither a predicate nor a function of the domain"
                ) from None
            typed = [(kv.key, kv.value) for kv in reply.predicate.typed_parameters]
        self.labels[source.predicate] = [key for key, _ in typed]
        return groundings(source, [type_name for _, type_name in typed], self._instances)

    def _instances(self, type_name: str) -> list[str]:
        return list(self.kb.call("state/instances", GetInstanceService, type_name, True, True).instances)

    def _kb_attribute(self, name: str) -> list:
        items = self.kb.call("state/propositions", GetAttributeService, name).attributes
        return list(items) or list(self.kb.call("state/functions", GetAttributeService, name).attributes)

    def _connect(self, index: int, source: Source) -> None:
        if source.kind == "topic":
            message_class = _import(source.ros_type, "msg")
            for topic in source.channels:
                rospy.Subscriber(topic, message_class, self._received, (index, source, topic))
        else:
            threading.Thread(target=self._poll, args=(index, source), daemon=True).start()

    def _received(self, message: Any, context: tuple[int, Source, str]) -> None:
        index, source, topic = context
        self._sense(index, source, message, (topic,) if len(source.channels) > 1 else ())

    def _poll(self, index: int, source: Source) -> None:
        service_type = _import(source.ros_type, "srv")
        request_type = _import(source.ros_type + "Request", "srv")
        try:
            rospy.wait_for_service(source.channels[0], 20.0)
        except rospy.ROSException:
            rospy.logerr(f"sensing {source.predicate}: service {source.channels[0]} did not appear in 20 s")
            return
        call = rospy.ServiceProxy(source.channels[0], service_type)
        builder = getattr(self.script, f"req_{source.predicate}", None)
        while not rospy.is_shutdown():
            try:
                if builder is not None:
                    request = builder()
                else:
                    request = request_type()
                    fill_message(request, source.request or {})
                self._sense(index, source, call(request), ())
            except (rospy.ServiceException, rospy.ROSException, ValueError) as error:
                rospy.logwarn(f"sensing {source.predicate}: {error}")
            rospy.sleep(max(source.period, 0.05))

    def _sense(self, index: int, source: Source, message: Any, extra: tuple) -> None:
        grounded = self.grounded[index]
        # per predicate parameter, the objects it stands for (one, or every instance for a wildcard)
        params = [
            list(dict.fromkeys(g[i] for g in grounded)) for i in range(len(grounded[0]) if grounded else 0)
        ]
        try:
            if source.operation is not None:
                result = compute(source, message, params)
            else:
                function = getattr(self.script, source.predicate, None)
                if function is None:
                    raise SensingConfigError(
                        f"{source.predicate}: no operation, and no function of that name in ~functions"
                    )
                result = function(message, params, *extra)
            values = sensed_values(source, result, self.grounded[index])
        except SensingConfigError as error:
            rospy.logwarn_throttle(5.0, str(error))
            return
        with self._lock:
            self.cache.update(source.predicate, values)

    def _kb_changed(self, status: StatusUpdate) -> None:
        if status.last_update_client != rospy.get_name():
            with self._lock:
                self.cache.resend_all()

    def _flush(self, _event: Any) -> None:
        with self._lock:
            unsent = self.cache.take_unsent()
        if not unsent:
            return
        items = [self._item(name, arguments, value) for name, arguments, value in unsent]
        try:
            self.kb.call("update_array", KnowledgeUpdateServiceArray, [ADD_KNOWLEDGE] * len(items), items)
        except KnowledgeBaseError as error:
            rospy.logerr_throttle(5.0, f"sensing: the knowledge base did not take the sensed values: {error}")
            with self._lock:
                self.cache.resend_all()

    def _item(self, name: str, arguments: Arguments, value: bool | float) -> KnowledgeItem:
        keys = self.labels.get(name, [])
        values = [KeyValue(keys[i] if i < len(keys) else f"p{i}", a) for i, a in enumerate(arguments)]
        if name in self.is_function:
            return KnowledgeItem(
                knowledge_type=KnowledgeItem.FUNCTION,
                attribute_name=name,
                values=values,
                function_value=float(value),
                assign_op=KnowledgeItem.AP_ASSIGN,
            )
        return KnowledgeItem(
            knowledge_type=KnowledgeItem.FACT, attribute_name=name, values=values, is_negative=not bool(value)
        )


def main() -> None:
    rospy.init_node("rosplan_sensing_interface")
    try:
        SensingInterface()
    except (SensingConfigError, KnowledgeBaseError) as error:
        rospy.logfatal(f"sensing interface: {error}")
        sys.exit(1)
    rospy.loginfo("sensing interface ready")
    rospy.spin()
