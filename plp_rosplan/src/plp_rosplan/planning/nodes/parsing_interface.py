"""``rosplan_parsing_interface``: planner output → CompletePlan (simple) or EsterelPlan (ROSPlan's parsers).

Differences from ROSPlan: a plan line naming an unknown operator or lacking arguments is refused with
its line number (``parse_plan_from_file`` answers ``plan_parsed: false``) instead of producing an
action without parameters.  ``parse_plan`` called before the planner's output has arrived (clients call
it right after ``planning_server`` returns, and the output is a topic message that may still be on its
way) waits up to ``~planner_output_wait`` seconds (2) for it instead of parsing nothing.
"""

from __future__ import annotations

import rospy
from rosplan_dispatch_msgs.msg import CompletePlan, EsterelPlan
from rosplan_dispatch_msgs.srv import ParsingService, ParsingServiceResponse
from std_msgs.msg import String
from std_srvs.srv import Empty, EmptyResponse

from plp_rosplan.kb.items import KnowledgeItem
from plp_rosplan.kb.kb_client import KnowledgeBaseClient
from plp_rosplan.kb.kb_services import ROSPLAN_CPP_KNOWLEDGE_BASE_DEFAULT, KnowledgeBaseError
from plp_rosplan.pddl.details import OperatorDetails
from plp_rosplan.planning.inbox import Inbox
from plp_rosplan.planning.nodes.message_conversion import complete_plan_msg, esterel_msg
from plp_rosplan.plans.esterel import build_esterel_plan
from plp_rosplan.plans.plan_lines import PlanTextError, bind_plan, read_plan_lines
from plp_rosplan.ros_node_support import param, private_name

SIMPLE, ESTEREL = "simple", "esterel"
DEFAULT_NODE_NAMES = {SIMPLE: "rosplan_plan_parser", ESTEREL: "rosplan_parsing_interface"}


class ParsingInterface:
    def __init__(self, kind: str):
        self.kind = kind
        self.kb = KnowledgeBaseClient(param("knowledge_base", ROSPLAN_CPP_KNOWLEDGE_BASE_DEFAULT))
        self.epsilon = float(param("epsilon_time", 0.1))
        self._output_wait = float(param("planner_output_wait", 2.0))
        self._planner_output: Inbox[str] = Inbox()
        rospy.Subscriber(
            private_name(param("planner_topic", "planner_output")),
            String,
            lambda message: self._planner_output.put(message.data),
            queue_size=1,
        )
        self.publisher = rospy.Publisher(
            private_name(param("plan_topic", "complete_plan")),
            EsterelPlan if kind == ESTEREL else CompletePlan,
            queue_size=1,
            latch=True,
        )
        rospy.Service(private_name("parse_plan"), Empty, self._parse_received)
        rospy.Service(private_name("parse_plan_from_file"), ParsingService, self._parse_file)

    def _parse_received(self, _request) -> EmptyResponse:
        text, new = self._planner_output.take(self._output_wait)
        if not new or text is None:
            rospy.loginfo("parse_plan: no planner output received since the last parse; nothing to parse")
            return EmptyResponse()
        self.parse(text, "planner output")
        return EmptyResponse()

    def _parse_file(self, request) -> ParsingServiceResponse:
        try:
            with open(request.plan_path) as plan_file:
                text = plan_file.read()
        except OSError as error:
            rospy.logwarn(
                f"parse_plan_from_file: cannot read '{request.plan_path}' ({error.strerror}); "
                "publishing an empty plan, as ROSPlan does"
            )
            text = ""
        return ParsingServiceResponse(plan_parsed=self.parse(text, request.plan_path))

    def parse(self, text: str, source: str) -> bool:
        details: dict[str, OperatorDetails | None] = {}

        def operator(name: str) -> OperatorDetails | None:
            if name not in details:
                try:
                    details[name] = self.kb.operator(name)
                except KnowledgeBaseError as error:
                    rospy.logwarn(f"operator '{name}': {error}")
                    details[name] = None
            return details[name]

        def parameter_keys(name: str):
            found = operator(name)
            return None if found is None else [key for key, _ in found.formula.typed_parameters]

        try:
            actions = bind_plan(read_plan_lines(text), parameter_keys)
        except PlanTextError as error:
            rospy.logerr(f"{source}: {error}; nothing published")
            return False
        if self.kind == SIMPLE:
            self.publisher.publish(complete_plan_msg(actions))
        else:
            now = rospy.Time.now().to_nsec()
            # bind_plan refused every action whose operator the KB does not know
            known = {name: found for name, found in details.items() if found is not None}
            plan = build_esterel_plan(actions, known.__getitem__, self._timed_knowledge(), now, self.epsilon)
            self.publisher.publish(esterel_msg(plan))
        rospy.loginfo(f"{source}: parsed {len(actions)} action(s)")
        return True

    def _timed_knowledge(self) -> list[KnowledgeItem]:
        try:
            return [
                item
                for predicate in self.kb.domain_predicates()
                for item in self.kb.timed_knowledge(predicate.name)
            ]
        except KnowledgeBaseError as error:
            rospy.logwarn(f"timed knowledge not read, the plan graph has no timed-literal edges: {error}")
            return []


def main(kind: str = ESTEREL) -> None:
    rospy.init_node(DEFAULT_NODE_NAMES[kind])
    kind = str(param("parser", kind))
    if kind not in (SIMPLE, ESTEREL):
        rospy.logfatal(f"~parser is '{kind}': use 'simple' or 'esterel'")
        return
    ParsingInterface(kind)
    rospy.loginfo(f"{kind} plan parser ready")
    rospy.spin()
