"""rospy node ``rosplan_knowledge_base``: ROSPlan's knowledgeBase services over ``base.KnowledgeBase``.

Only message conversion, parameters and logging live here.  Every handler holds one lock around the
core (rospy runs each service connection in its own thread).  Refused updates answer
``success=false`` and log the reason; an unexpected error in a handler is logged and answered as a
failed call, the node goes on.  A domain that cannot be read, or a problem that does not fit it,
ends the node with exit status 1 after logging ``file:line: reason``.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable
from typing import Any

import rospy
from rosplan_knowledge_msgs import srv as ks
from rosplan_knowledge_msgs.msg import StatusUpdate
from std_srvs.srv import Empty, EmptyResponse

from plp_rosplan import srv as ps
from plp_rosplan.kb.base import KnowledgeBase
from plp_rosplan.kb.convert import details_to_msg, formula_to_msg, item_to_msg
from plp_rosplan.kb.kb_services import KNOWLEDGE_BASE_NODE
from plp_rosplan.kb.store import StoreError
from plp_rosplan.kb.timed_firing import TimedFiring
from plp_rosplan.kb.wire import (
    UPDATE_ARRAY_RESPONSES,
    UPDATE_RESPONSES,
    ItemsRequest,
    ItemsResponse,
    QueryRequest,
    QueryResponse,
    UpdateRequest,
    fast_service,
)
from plp_rosplan.pddl.model import PDDLError
from plp_rosplan.pddl.reader import read_domain, read_pddl_file, read_problem_file
from plp_rosplan.ros_node_support import param

# The busy services decode requests and encode item lists with the wire codec (same types and md5s).
_UPDATE = fast_service(ks.KnowledgeUpdateService, UpdateRequest)
_UPDATE_ARRAY = fast_service(ks.KnowledgeUpdateServiceArray, ItemsRequest)
_QUERY = fast_service(ks.KnowledgeQueryService, QueryRequest)
# Seconds timed knowledge waits at most before it looks at the clock again (a wall clock set forward).
_LONGEST_WAIT = 1.0


class KnowledgeBaseNode:
    def __init__(self, kb: KnowledgeBase, kb_rate: float) -> None:
        self.kb = kb
        self.lock = threading.Condition()
        # ROS time in ns; on the wall clock (no /use_sim_time) without building rospy.Time objects.
        wallclock = rospy.rostime.is_wallclock()
        self._now = time.time_ns if wallclock else (lambda: rospy.get_rostime().to_nsec())
        # Timed knowledge fires when due, with no timer ticking while none is pending; with simulated
        # time, whose clock a wall-clock wait does not follow, it is looked at kb_rate times a second.
        period = 1.0 / kb_rate
        self.firing = TimedFiring(
            self.lock,
            lambda: self.kb.state.next_due,
            self._fire_due,
            self._now,
            longest_wait=_LONGEST_WAIT if wallclock else period,
            retry=period,
        )
        self.status = rospy.Publisher("~status/update", StatusUpdate, queue_size=100)
        self.services = [
            rospy.Service("~" + name, srv_type, self._guard(name, handler))
            for name, srv_type, handler in self._table()
        ]
        self.firing.start()
        rospy.on_shutdown(self.firing.stop)

    def _table(self) -> list[tuple[str, Any, Callable[[Any], Any]]]:
        return [
            ("domain/name", ks.GetDomainNameService, self.domain_name),
            ("domain/types", ks.GetDomainTypeService, self.domain_types),
            (
                "domain/predicates",
                ks.GetDomainAttributeService,
                lambda _: ks.GetDomainAttributeServiceResponse(
                    [formula_to_msg(p) for p in self.kb.predicates()]
                ),
            ),
            (
                "domain/functions",
                ks.GetDomainAttributeService,
                lambda _: ks.GetDomainAttributeServiceResponse(
                    [formula_to_msg(f) for f in self.kb.functions()]
                ),
            ),
            (
                "domain/operators",
                ks.GetDomainOperatorService,
                lambda _: ks.GetDomainOperatorServiceResponse(
                    [formula_to_msg(o) for o in self.kb.operators()]
                ),
            ),
            ("domain/operator_details", ks.GetDomainOperatorDetailsService, self.operator_details),
            ("domain/predicate_details", ks.GetDomainPredicateDetailsService, self.predicate_details),
            ("query_state", _QUERY, self.query_state),
            ("update", _UPDATE, self.update),
            ("update_array", _UPDATE_ARRAY, self.update_array),
            ("update_constraints_oneof", _UPDATE_ARRAY, self.update_oneof),
            ("clear", Empty, self.clear),
            ("state/instances", ks.GetInstanceService, self.instances),
            (
                "state/propositions",
                ks.GetAttributeService,
                lambda req: ItemsResponse(self.kb.state.propositions(req.predicate_name)),
            ),
            (
                "state/functions",
                ks.GetAttributeService,
                lambda req: ItemsResponse(self.kb.state.function_items(req.predicate_name)),
            ),
            (
                "state/timed_knowledge",
                ks.GetAttributeService,
                lambda req: ItemsResponse(self.kb.state.timed_knowledge(req.predicate_name)),
            ),
            ("state/goals", ks.GetAttributeService, lambda _: ItemsResponse(self.kb.state.goal_items())),
            (
                "state/metric",
                ks.GetMetricService,
                lambda _: ks.GetMetricServiceResponse(item_to_msg(self.kb.state.metric)),
            ),
            ("update_sensed_predicates", ks.SetNamedBool, self.set_sensed),
            ("message_store/put", ps.MessageStorePut, self.store_put),
            ("message_store/get", ps.MessageStoreGet, self.store_get),
            ("message_store/list", ps.MessageStoreList, self.store_list),
            ("message_store/delete", ps.MessageStoreDelete, self.store_delete),
        ]

    def _guard(self, name: str, handler: Callable[[Any], Any]) -> Callable[[Any], Any]:
        """Serialise on the lock; an unexpected exception becomes a logged, failed call."""
        lock, kb, firing = self.lock, self.kb, self.firing

        def guarded(request: Any) -> Any:
            try:
                with lock:
                    pending = kb.state.next_due
                    try:
                        return handler(request)
                    finally:
                        if kb.state.next_due != pending:
                            firing.changed()
            except Exception as exc:  # the KB must outlive any single bad call
                rospy.logerr("knowledge base: %s failed: %s: %s", name, type(exc).__name__, exc)
                return None

        return guarded

    # ------------------------------------------------------------ domain

    def domain_name(self, _req: ks.GetDomainNameServiceRequest) -> ks.GetDomainNameServiceResponse:
        return ks.GetDomainNameServiceResponse(self.kb.domain_name())

    def domain_types(self, _req: ks.GetDomainTypeServiceRequest) -> ks.GetDomainTypeServiceResponse:
        types, supers = self.kb.domain_types()
        return ks.GetDomainTypeServiceResponse(types, supers)

    def operator_details(
        self, req: ks.GetDomainOperatorDetailsServiceRequest
    ) -> ks.GetDomainOperatorDetailsServiceResponse | None:
        details = self.kb.operator_details(req.name)
        if details is None:
            rospy.logwarn("knowledge base: domain/operator_details: no operator named '%s'", req.name)
            return None
        return ks.GetDomainOperatorDetailsServiceResponse(details_to_msg(details))

    def predicate_details(
        self, req: ks.GetDomainPredicateDetailsServiceRequest
    ) -> ks.GetDomainPredicateDetailsServiceResponse | None:
        found = self.kb.predicate_details(req.name)
        if found is None:
            rospy.logwarn("knowledge base: domain/predicate_details: no predicate named '%s'", req.name)
            return None
        return ks.GetDomainPredicateDetailsServiceResponse(formula_to_msg(found[0]), found[1])

    # ------------------------------------------------------------ updates and queries

    def update(self, req: UpdateRequest) -> object:
        reason = self.kb.update(req.update_type, req.item, self._now())
        if reason is not None:
            rospy.logwarn("knowledge base: update refused, nothing changed: %s", reason)
        return UPDATE_RESPONSES[reason is None]

    def update_array(self, req: ItemsRequest) -> object:
        # uint8[] arrives as bytes; indexing gives the ints.
        reason = self.kb.update_array(req.update_type, req.items, self._now())
        if reason is not None:
            rospy.logwarn("knowledge base: update_array refused, nothing changed: %s", reason)
            return UPDATE_ARRAY_RESPONSES[False]
        caller = getattr(req, "_connection_header", {}).get("callerid", "")
        self.status.publish(StatusUpdate(caller, rospy.get_rostime()))
        return UPDATE_ARRAY_RESPONSES[True]

    def update_oneof(self, req: ItemsRequest) -> object:
        reason, holding = self.kb.update_oneof(req.items)
        if reason is not None:
            rospy.logwarn("knowledge base: update_constraints_oneof refused: %s", reason)
        elif holding > 1:
            rospy.logerr(
                "knowledge base: one-of constraint stored while %d of its %d items are true",
                holding,
                len(req.items),
            )
        return UPDATE_ARRAY_RESPONSES[reason is None]

    def query_state(self, req: QueryRequest) -> QueryResponse:
        return QueryResponse(req, self.kb.query(req.items))

    def clear(self, _req: object) -> EmptyResponse | None:
        error = self.kb.clear()
        if error is not None:
            rospy.logerr("knowledge base: clear: %s", error)
            return None
        return EmptyResponse()

    def set_sensed(self, req: ks.SetNamedBoolRequest) -> ks.SetNamedBoolResponse:
        error = self.kb.set_sensed(req.name, req.value)
        if error is not None:
            rospy.logerr("knowledge base: update_sensed_predicates: %s", error)
        return ks.SetNamedBoolResponse(error is None)

    def instances(self, req: ks.GetInstanceServiceRequest) -> ks.GetInstanceServiceResponse:
        return ks.GetInstanceServiceResponse(
            self.kb.state.instance_names(req.type_name, req.include_constants, req.include_subtypes)
        )

    def _fire_due(self, now: int) -> str | None:
        """Called by ``self.firing`` with the lock held."""
        _, error = self.kb.fire_due(now)
        if error is not None:
            rospy.logerr_throttle(10, f"knowledge base: timed knowledge: {error}")
        return error

    # ------------------------------------------------------------ message store

    def store_put(self, req: ps.MessageStorePutRequest) -> ps.MessageStorePutResponse:
        if not req.name or not req.type:
            return ps.MessageStorePutResponse(False, "name and type must not be empty")
        try:
            self.kb.messages.put(req.name, req.type, req.md5sum, req.data)
        except StoreError as exc:
            rospy.logerr("knowledge base: message_store/put: %s", exc)
            return ps.MessageStorePutResponse(False, str(exc))
        return ps.MessageStorePutResponse(True, "")

    def store_get(self, req: ps.MessageStoreGetRequest) -> ps.MessageStoreGetResponse:
        stored = self.kb.messages.get(req.name)
        if stored is None:
            return ps.MessageStoreGetResponse(False, "", "", b"", f"nothing stored under '{req.name}'")
        if req.type and req.type != stored.type:
            return ps.MessageStoreGetResponse(
                False, stored.type, stored.md5sum, b"", f"'{req.name}' is a {stored.type}, not a {req.type}"
            )
        return ps.MessageStoreGetResponse(True, stored.type, stored.md5sum, stored.data, "")

    def store_list(self, req: ps.MessageStoreListRequest) -> ps.MessageStoreListResponse:
        stored = self.kb.messages.list(req.type)
        return ps.MessageStoreListResponse([m.name for m in stored], [m.type for m in stored])

    def store_delete(self, req: ps.MessageStoreDeleteRequest) -> ps.MessageStoreDeleteResponse:
        return ps.MessageStoreDeleteResponse(self.kb.messages.delete(req.name))


def open_knowledge_base() -> tuple[KnowledgeBase, float]:
    """Read the parameters, the domain and (unless resuming a persisted state) the problem."""
    fallback = rospy.get_param("/rosplan/domain_path", "common/domain.pddl")
    domain_path = param("domain_path", fallback)
    problem_path = param("problem_path", "")
    persist_path = param("persist_path", "")
    persist_fsync = bool(param("persist_fsync", False))
    param("use_unknowns", False)  # accepted for ROSPlan compatibility; no effect there either
    kb_rate = float(param("kb_rate", 100.0))
    if kb_rate <= 0:
        raise ValueError(f"~kb_rate must be positive, got {kb_rate}")
    if not domain_path.endswith((".pddl", ".ppddl")):
        raise PDDLError(
            domain_path,
            0,
            "only PDDL (.pddl) and PPDDL (.ppddl) domains are supported "
            "(ROSPlan's RDDL and HDDL knowledge bases are not)",
        )
    text = read_pddl_file(domain_path, "domain")
    domain = read_domain(text, domain_path)
    kb = KnowledgeBase(domain, persist_path, durable=persist_fsync, domain_text=text)
    if kb.resumed:
        rospy.loginfo("knowledge base: resumed from %s: %s", persist_path, kb.state.counts())
        if kb.domain_changed:
            rospy.logwarn(
                "knowledge base: %s was saved with a different domain file than %s", persist_path, domain_path
            )
        return kb, kb_rate
    # The slips ROSPlan's KB loads (an object of another type, an undeclared object, an empty '()' in
    # the goal, contingent :init elements) are loaded with a warning each; any other mismatch with the
    # domain is refused whole (PDDLError ends the node), never loaded half-way as ROSPlan does.
    problem = read_problem_file(problem_path, domain, tolerant=True) if problem_path else None
    for warning in [*domain.warnings, *(problem.warnings if problem else ())]:
        rospy.logwarn("knowledge base: %s", warning)
    for warning in kb.load_problem(problem, rospy.get_rostime().to_nsec()):
        rospy.logwarn("knowledge base: %s: %s", problem_path, warning)
    return kb, kb_rate


def main() -> None:
    rospy.init_node(KNOWLEDGE_BASE_NODE)
    started = time.monotonic()
    try:
        kb, kb_rate = open_knowledge_base()
    except (PDDLError, StoreError, ValueError) as exc:
        rospy.logfatal("knowledge base: %s", exc)
        sys.exit(1)
    KnowledgeBaseNode(kb, kb_rate)
    rospy.loginfo(
        "knowledge base: domain '%s' ready in %.2f s: %s",
        kb.domain.name,
        time.monotonic() - started,
        kb.state.counts(),
    )
    rospy.spin()
