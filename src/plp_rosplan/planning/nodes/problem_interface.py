"""``rosplan_problem_interface``: writes the PDDL problem of the live KB (ROSPlan's ``problemInterface``)."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable

import rospy
from rosplan_dispatch_msgs.srv import ProblemService, ProblemServiceResponse
from rosplan_knowledge_msgs.srv import (
    GetAttributeService,
    GetDomainAttributeService,
    GetDomainNameService,
    GetDomainTypeService,
    GetInstanceService,
    GetMetricService,
)
from std_msgs.msg import String
from std_srvs.srv import Empty, EmptyResponse

from plp_rosplan.kb.convert import item_from_msg
from plp_rosplan.planning.nodes.common import (
    DEFAULT_KNOWLEDGE_BASE,
    KnowledgeBaseClient,
    KnowledgeBaseError,
    fail_service,
    param,
    private_name,
)
from plp_rosplan.planning.problem import FunctionState, PredicateState, ProblemSnapshot, problem_text

DEFAULT_PROBLEM_PATH = "common/problem.pddl"  # ROSPlan's value when ~problem_path is unset
_PDDL_EXTENSIONS = (".pddl", ".ppddl")


class ProblemInterface:
    def __init__(self):
        language = str(param("planning_language", "")).lower()
        if language not in ("", "pddl", "ppddl"):
            rospy.logfatal(
                f"~planning_language is '{language}': this problem interface writes PDDL only "
                "(set it to PDDL or leave it empty)"
            )
            sys.exit(1)
        self.kb = KnowledgeBaseClient(param("knowledge_base", DEFAULT_KNOWLEDGE_BASE))
        self.publisher = rospy.Publisher(
            private_name(param("problem_topic", "problem_instance")), String, queue_size=1, latch=True
        )
        rospy.Service(private_name("problem_generation_server"), Empty, self.generate_from_param)
        rospy.Service(private_name("problem_generation_server_params"), ProblemService, self.generate_to_path)

    def generate_from_param(self, _request) -> EmptyResponse:
        self.generate(param("problem_path", "") or DEFAULT_PROBLEM_PATH)
        return EmptyResponse()

    def generate_to_path(self, request) -> ProblemServiceResponse:
        text = self.generate(request.problem_path)
        return ProblemServiceResponse(
            problem_generated=True, problem_string=text if request.problem_string_response else ""
        )

    def generate(self, path: str) -> str:
        if not path.endswith(_PDDL_EXTENSIONS):
            fail_service(f"problem path '{path}' does not end in .pddl: this interface writes PDDL problems")
        try:
            text = problem_text(self.snapshot())
        except KnowledgeBaseError as error:
            fail_service(f"cannot generate a problem: {error}")
        try:
            os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
            with open(path, "w") as problem_file:
                problem_file.write(text)
        except OSError as error:
            fail_service(f"cannot write the problem to '{path}': {error}")
        self.publisher.publish(String(text))
        rospy.loginfo(f"problem written to {path}")
        return text

    def snapshot(self) -> ProblemSnapshot:
        """The KB content, asked in ROSPlan's order; a failing section is logged and left out."""
        snapshot = ProblemSnapshot(
            self.kb.call("domain/name", GetDomainNameService).domain_name, now=rospy.Time.now().to_nsec()
        )
        types = self._section(
            "domain/types", lambda: self.kb.call("domain/types", GetDomainTypeService).types
        )
        # Beyond ROSPlan: instances of the root type too (every object of an untyped domain).
        for type_name in dict.fromkeys([*(types or ()), "object"]):
            instances = self._section(
                f"state/instances {type_name}",
                lambda type_name=type_name: (
                    self.kb.call("state/instances", GetInstanceService, type_name, False, False).instances
                ),
            )
            snapshot.objects.append((type_name, list(instances or ())))
        for name in self._names("domain/predicates"):
            snapshot.predicates.append(
                PredicateState(
                    name, self._items("state/propositions", name), self._items("state/timed_knowledge", name)
                )
            )
        for name in self._names("domain/functions"):
            snapshot.functions.append(FunctionState(name, self._items("state/functions", name)))
        snapshot.goals = self._items("state/goals", "")
        metric = self._section("state/metric", lambda: self.kb.call("state/metric", GetMetricService).metric)
        snapshot.metric = item_from_msg(metric) if metric is not None else None
        return snapshot

    def _names(self, service: str) -> list[str]:
        items = self._section(service, lambda: self.kb.call(service, GetDomainAttributeService).items)
        return [item.name for item in items or ()]

    def _items(self, service: str, name: str) -> list:
        attributes = self._section(
            f"{service} {name}".strip(), lambda: self.kb.call(service, GetAttributeService, name).attributes
        )
        return [item_from_msg(item) for item in attributes or ()]

    @staticmethod
    def _section(what: str, fetch: Callable):
        try:
            return fetch()
        except KnowledgeBaseError as error:
            rospy.logwarn(f"{what}: {error}; that part of the problem is left out")
            return None


def main() -> None:
    rospy.init_node("rosplan_problem_interface")
    ProblemInterface()
    rospy.loginfo("problem interface ready")
    rospy.spin()
