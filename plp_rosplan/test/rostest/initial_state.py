"""The rostest clients' way back to the problem a launch loaded, so that each test starts from it."""

import rospy

from plp_rosplan.kb.items import ADD_GOAL, ADD_KNOWLEDGE, ADD_METRIC, KnowledgeItem
from plp_rosplan.kb.kb_client import KnowledgeBaseClient
from plp_rosplan.kb.problem_loader import problem_items
from plp_rosplan.pddl.reader import read_domain_file, read_problem_file


class InitialState:
    """The domain and problem the KB node was started with (its ``domain_path`` and ``problem_path``)."""

    def __init__(self, knowledge_base: str = "rosplan_knowledge_base"):
        domain = read_domain_file(rospy.get_param(f"/{knowledge_base}/domain_path"))
        self.items = problem_items(
            domain, read_problem_file(rospy.get_param(f"/{knowledge_base}/problem_path"), domain), 0
        )
        self.kb = KnowledgeBaseClient(knowledge_base)

    @property
    def goals(self) -> list[KnowledgeItem]:
        return self.items.goals

    def restore(self) -> None:
        """Empties the KB, then gives it the problem's objects, initial state, goals and metric."""
        self.kb.clear()
        items = self.items
        self.kb.update_array(
            [(ADD_KNOWLEDGE, item) for item in [*items.instances, *items.knowledge]]
            + [(ADD_GOAL, goal) for goal in items.goals]
            + ([(ADD_METRIC, items.metric)] if items.metric else [])
        )

    def make_the_goals_hold(self) -> None:
        self.kb.update_array([(ADD_KNOWLEDGE, goal) for goal in self.goals])
