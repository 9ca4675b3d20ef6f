"""Three plain module nodes for the dispatcher integration test: they know nothing about planning.

- ``sim_toy_locate``: on a ``std_msgs/String`` naming a cup (``/toy/locate/command``) it publishes
  the cup's pose (``/toy/locate/pose``, ``geometry_msgs/PoseStamped``, frame = the cup's name)
  after ``~delay`` seconds; it ignores its first ``~ignore_first`` commands (a module that never
  answers).  Poses come from ``~cups`` ({name: [x, y]}).
- ``sim_toy_move_base``: a ``move_base_msgs/MoveBase`` action server (``/toy/move_base``) that
  "drives" for ``~delay`` seconds and succeeds, or aborts a goal whose pose is all zeros (no target).
- ``sim_toy_grasp``: a ``diagnostic_msgs/AddDiagnostics`` service (``/toy/grasp``): the request
  names the cup, the response says whether it is held; the first ``~fail_first`` calls slip.
"""

from __future__ import annotations

import threading

import actionlib
import rospy
from diagnostic_msgs.srv import AddDiagnostics, AddDiagnosticsResponse
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseResult
from std_msgs.msg import String


class ToyLocate:
    def __init__(self) -> None:
        self.cups: dict[str, list[float]] = rospy.get_param("~cups", {"cup1": [1.5, 2.5]})
        self.delay = float(rospy.get_param("~delay", 0.3))
        self.ignore = int(rospy.get_param("~ignore_first", 0))
        self.publisher = rospy.Publisher("/toy/locate/pose", PoseStamped, queue_size=10)
        rospy.Subscriber("/toy/locate/command", String, self._command, queue_size=10)

    def _command(self, message: String) -> None:
        if self.ignore > 0:
            self.ignore -= 1
            rospy.loginfo(f"toy locate: ignoring the command for {message.data}")
            return
        position = self.cups.get(message.data)
        if position is None:
            rospy.logwarn(f"toy locate: no cup named {message.data}")
            return
        threading.Timer(self.delay, self._answer, (message.data, position)).start()

    def _answer(self, cup: str, position: list[float]) -> None:
        pose = PoseStamped()
        pose.header.frame_id = cup
        pose.header.stamp = rospy.Time.now()
        pose.pose.position.x, pose.pose.position.y = position
        pose.pose.orientation.w = 1.0
        self.publisher.publish(pose)


class ToyMoveBase:
    def __init__(self) -> None:
        self.delay = float(rospy.get_param("~delay", 0.3))
        self.server = actionlib.SimpleActionServer(
            "/toy/move_base", MoveBaseAction, self._execute, auto_start=False
        )
        self.server.start()

    def _execute(self, goal) -> None:
        position = goal.target_pose.pose.position
        if position.x == 0.0 and position.y == 0.0:
            self.server.set_aborted(MoveBaseResult(), "no target pose")
            return
        end = rospy.Time.now() + rospy.Duration(self.delay)
        while rospy.Time.now() < end:
            if self.server.is_preempt_requested():
                self.server.set_preempted()
                return
            rospy.sleep(0.05)
        self.server.set_succeeded(
            MoveBaseResult(),
            f"reached ({position.x:g}, {position.y:g}) in {goal.target_pose.header.frame_id}",
        )


class ToyGrasp:
    def __init__(self) -> None:
        self.failures = int(rospy.get_param("~fail_first", 0))
        rospy.Service("/toy/grasp", AddDiagnostics, self._grasp)

    def _grasp(self, request) -> AddDiagnosticsResponse:
        rospy.sleep(0.2)
        if self.failures > 0:
            self.failures -= 1
            return AddDiagnosticsResponse(False, f"{request.load_namespace} slipped")
        return AddDiagnosticsResponse(True, f"holding {request.load_namespace}")


MODULES = {"locate": ToyLocate, "move_base": ToyMoveBase, "grasp": ToyGrasp}


def main(kind: str) -> None:
    rospy.init_node(f"toy_{kind}")
    MODULES[kind]()
    rospy.spin()
