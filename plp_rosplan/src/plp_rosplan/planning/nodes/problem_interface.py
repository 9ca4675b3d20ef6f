"""``rosplan_problem_interface``: writes the PDDL problem of the live KB (ROSPlan's ``problemInterface``)."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from functools import partial
from typing import TypeVar

import rospy
from rosplan_dispatch_msgs.srv import ProblemService, ProblemServiceResponse
from std_msgs.msg import String
from std_srvs.srv import Empty, EmptyResponse

from plp_rosplan.kb.kb_client import KnowledgeBaseClient
from plp_rosplan.kb.kb_services import ROSPLAN_CPP_KNOWLEDGE_BASE_DEFAULT, KnowledgeBaseError
from plp_rosplan.planning.problem import FunctionState, PredicateState, ProblemSnapshot, problem_text
from plp_rosplan.ros_node_support import fail_service, param, private_name

DEFAULT_PROBLEM_PATH = "common/problem.pddl"  # ROSPlan's value when ~problem_path is unset
_PDDL_EXTENSIONS = (".pddl", ".ppddl")
T = TypeVar("T")


class ProblemInterface:
    def __init__(self):
        language = str(param("planning_language", "")).lower()
        if language not in ("", "pddl", "ppddl"):
            rospy.logfatal(
                f"~planning_language is '{language}': this problem interface writes PDDL only "
                "(set it to PDDL or leave it empty)"
            )
            sys.exit(1)
        self.kb = KnowledgeBaseClient(param("knowledge_base", ROSPLAN_CPP_KNOWLEDGE_BASE_DEFAULT))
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
        kb = self.kb
        snapshot = ProblemSnapshot(kb.domain_name(), now=rospy.Time.now().to_nsec())
        snapshot.supertypes = self._section("domain/types", kb.domain_supertypes) or {}
        # Beyond ROSPlan: instances of the root type too (every object of an untyped domain).
        for type_name in dict.fromkeys([*snapshot.supertypes, "object"]):
            instances = self._section(f"state/instances {type_name}", partial(kb.instances, type_name))
            snapshot.objects.append((type_name, instances or []))
        for predicate in self._section("domain/predicates", kb.domain_predicates) or []:
            name = predicate.name
            snapshot.predicates.append(
                PredicateState(
                    name,
                    self._section(f"state/propositions {name}", partial(kb.propositions, name)) or [],
                    self._section(f"state/timed_knowledge {name}", partial(kb.timed_knowledge, name)) or [],
                    tuple(type_name for _, type_name in predicate.typed_parameters),
                )
            )
        for function in self._section("domain/functions", kb.domain_functions) or []:
            name = function.name
            snapshot.functions.append(
                FunctionState(
                    name,
                    self._section(f"state/functions {name}", partial(kb.function_values, name)) or [],
                    tuple(type_name for _, type_name in function.typed_parameters),
                )
            )
        snapshot.goals = self._section("state/goals", kb.goals) or []
        snapshot.metric = self._section("state/metric", kb.metric)
        return snapshot

    @staticmethod
    def _section(what: str, fetch: Callable[[], T]) -> T | None:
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
