"""Typed client of the knowledge base's ROS services: core items in, core items out.

Every call goes to ``/<kb>/<service>`` over one persistent connection per service (a call per
dispatched action must stay cheap), made on first use; calls on one connection are serialised, as
rospy's persistent proxies are not safe to share between threads.  The busy calls (``update_array``,
the ``state/*`` listings) write and read their bytes with the KB's wire codec, without a genpy
message per item.  A call that fails is tried again or not as :data:`ROS_RETRY` decides from the
exception's type; what reaches the caller is always a
:class:`~plp_rosplan.kb.kb_services.KnowledgeBaseError` naming the service and the reason.
"""

from __future__ import annotations

import threading
from collections.abc import Sequence
from typing import Any, NamedTuple

import genpy
import rosgraph
import rospy
from rosplan_knowledge_msgs import srv as ks
from rospy.exceptions import TransportException
from std_srvs.srv import Empty

from plp_rosplan.kb.convert import (
    deserialize_message,
    formula_from_msg,
    item_from_msg,
    item_to_msg,
    operator_details_from_msg,
    serialize_message,
)
from plp_rosplan.kb.items import KnowledgeItem
from plp_rosplan.kb.kb_services import (
    KNOWLEDGE_BASE_NODE,
    KnowledgeBaseError,
    RetryPolicy,
    kb_path,
)
from plp_rosplan.kb.wire import ITEMS_CLIENT_SERVICE, ItemsUpdate
from plp_rosplan.pddl.details import OperatorDetails
from plp_rosplan.pddl.rosplan_formulas import FormulaRef

# rospy reports every failed call as a ServiceException; one that did not reach the KB's handler
# was raised while handling a transport error (connection refused or lost, TransportException), a
# master lookup that found no such service (MasterError) or an unreachable master (OSError).
ROS_RETRY = RetryPolicy(
    transient=(TransportException, rosgraph.MasterError, OSError),
    final=(rospy.ROSInterruptException,),
)
_CALL_ERRORS = (rospy.ServiceException, rospy.ROSException, TransportException)


def _store_services() -> Any:
    """The message store's service types, imported on first use: this package's services bring the
    demo modules' types and geometry_msgs (about 10 ms of a node's start), which most clients of the
    KB never need."""
    from plp_rosplan import srv

    return srv


class PredicateDetails(NamedTuple):
    formula: FormulaRef
    is_sensed: bool


class _Connection:
    def __init__(self, proxy: rospy.ServiceProxy):
        self.proxy = proxy
        self.lock = threading.Lock()


class KnowledgeBaseClient:
    def __init__(self, knowledge_base: str = KNOWLEDGE_BASE_NODE, policy: RetryPolicy = ROS_RETRY):
        self.name = knowledge_base.strip("/")
        self.policy = policy
        self._connections: dict[str, _Connection] = {}
        self._lock = threading.Lock()

    def path(self, name: str) -> str:
        """The absolute name of one of the KB's services or topics."""
        return kb_path(self.name, name)

    def call(self, service: str, service_type: type, *args: Any) -> Any:
        """The raw response of ``/<kb>/<service>``; the typed calls below are built on it."""
        name = self.path(service)

        def attempt() -> Any:
            connection = self._connection(service, service_type)
            with connection.lock:
                return connection.proxy(*args)

        return self.policy.run(name, attempt, catch=_CALL_ERRORS, after_failure=lambda: self._forget(service))

    def _connection(self, service: str, service_type: type) -> _Connection:
        with self._lock:
            connection = self._connections.get(service)
            if connection is None:
                proxy = rospy.ServiceProxy(self.path(service), service_type, persistent=True)
                connection = self._connections[service] = _Connection(proxy)
            return connection

    def _forget(self, service: str) -> None:
        with self._lock:
            connection = self._connections.pop(service, None)
        if connection is not None:
            connection.proxy.close()

    def _refused(self, service: str, reason: str) -> KnowledgeBaseError:
        return KnowledgeBaseError(self.path(service), reason, refused=True)

    # ------------------------------------------------------------ domain

    def domain_name(self) -> str:
        return str(self.call("domain/name", ks.GetDomainNameService).domain_name)

    def domain_types(self) -> list[str]:
        return list(self.call("domain/types", ks.GetDomainTypeService).types)

    def domain_supertypes(self) -> dict[str, str]:
        """Each type, in domain/types order, and its super type ("" when the KB names none)."""
        reply = self.call("domain/types", ks.GetDomainTypeService)
        return dict(zip(reply.types, reply.super_types))

    def domain_predicates(self) -> list[FormulaRef]:
        return [
            formula_from_msg(f) for f in self.call("domain/predicates", ks.GetDomainAttributeService).items
        ]

    def domain_functions(self) -> list[FormulaRef]:
        return [
            formula_from_msg(f) for f in self.call("domain/functions", ks.GetDomainAttributeService).items
        ]

    def domain_operators(self) -> list[FormulaRef]:
        return [
            formula_from_msg(f) for f in self.call("domain/operators", ks.GetDomainOperatorService).operators
        ]

    def operator(self, name: str) -> OperatorDetails:
        """The operator's details with its constants known; refused when the domain has none so named."""
        reply = self.call("domain/operator_details", ks.GetDomainOperatorDetailsService, name)
        return operator_details_from_msg(reply.op)

    def predicate(self, name: str) -> PredicateDetails:
        """The predicate's formula and whether it is sensed; refused when the domain has none so named."""
        reply = self.call("domain/predicate_details", ks.GetDomainPredicateDetailsService, name)
        return PredicateDetails(formula_from_msg(reply.predicate), bool(reply.is_sensed))

    # ------------------------------------------------------------ state

    def instances(
        self, type_name: str = "", *, include_constants: bool = False, include_subtypes: bool = False
    ) -> list[str]:
        """Instance names of a type ("" for all), with the request's defaults ROSPlan's."""
        reply = self.call(
            "state/instances", ks.GetInstanceService, type_name, include_constants, include_subtypes
        )
        return list(reply.instances)

    def propositions(self, predicate: str = "") -> list[KnowledgeItem]:
        return self._items("state/propositions", predicate)

    def function_values(self, function: str = "") -> list[KnowledgeItem]:
        return self._items("state/functions", function)

    def timed_knowledge(self, predicate: str = "") -> list[KnowledgeItem]:
        return self._items("state/timed_knowledge", predicate)

    def goals(self) -> list[KnowledgeItem]:
        return self._items("state/goals", "")

    def metric(self) -> KnowledgeItem:
        return item_from_msg(self.call("state/metric", ks.GetMetricService).metric)

    def _items(self, service: str, name: str) -> list[KnowledgeItem]:
        return list(self.call(service, ITEMS_CLIENT_SERVICE, name).items)

    def query(self, items: Sequence[KnowledgeItem]) -> list[bool]:
        """``query_state``: whether each item holds."""
        reply = self.call("query_state", ks.KnowledgeQueryService, [item_to_msg(i) for i in items])
        return [bool(r) for r in reply.results]

    def holds(self, item: KnowledgeItem) -> bool:
        return self.query([item])[0]

    # ------------------------------------------------------------ updates

    def update(self, update_type: int, item: KnowledgeItem) -> None:
        """One ``update``; refused (the KB logs why) when the KB does not accept it."""
        if not self.call("update", ks.KnowledgeUpdateService, update_type, item_to_msg(item)).success:
            raise self._refused("update", f"{item.describe()} refused (the knowledge base logs why)")

    def update_array(self, updates: Sequence[tuple[int, KnowledgeItem]]) -> None:
        """All of ``(update_type, item)`` or, when the KB refuses one (it logs why), none."""
        reply = self.call("update_array", ks.KnowledgeUpdateServiceArray, ItemsUpdate(updates))
        if not reply.success:
            raise self._refused(
                "update_array",
                f"{len(updates)} update(s) refused, nothing changed (the knowledge base logs why)",
            )

    def clear(self) -> None:
        self.call("clear", Empty)

    # ------------------------------------------------------------ message store

    def put_message(self, name: str, message: genpy.Message) -> None:
        type_name, md5sum, data = serialize_message(message)
        reply = self.call(
            "message_store/put", _store_services().MessageStorePut, name, type_name, md5sum, data
        )
        if not reply.success:
            raise self._refused("message_store/put", reply.message)

    def get_message(self, name: str, type_name: str = "") -> genpy.Message | None:
        """The message stored under ``name`` (of ``type_name`` unless empty); None when there is
        none; ValueError when it cannot be rebuilt here (unknown type, changed definition)."""
        reply = self.call("message_store/get", _store_services().MessageStoreGet, name, type_name)
        if not reply.found:
            return None
        return deserialize_message(reply.type, reply.md5sum, reply.data)

    def list_messages(self, type_name: str = "") -> list[tuple[str, str]]:
        """``(name, type)`` of the stored messages (of ``type_name`` unless empty), oldest put first."""
        reply = self.call("message_store/list", _store_services().MessageStoreList, type_name)
        return list(zip(reply.names, reply.types))

    def delete_message(self, name: str) -> bool:
        """Whether something was stored under ``name``."""
        return bool(self.call("message_store/delete", _store_services().MessageStoreDelete, name).success)
