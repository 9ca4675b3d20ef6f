"""sim_cup_detector, sim_button_detector and sim_door_detector: the robot's camera and laser.

Cup detector: service /cup_detector/detect (std_srvs/Trigger) looks for cups in the robot's room
(ground truth from /sim_world/objects, pose from /odom), takes 0.6-1.0 s, and publishes the observed
cup pose on /cup_detector/cup_pose (geometry_msgs/PoseStamped) before answering success; a
visible cup is missed with ~miss_probability (default 0.1), answered "no cup in view".

Button detector: the same for the map's buttons, /button_detector/detect and
/button_detector/button_pose (~miss_probability default 0.05).

Door detector: topic /door_detector/watch (std_msgs/String: a door's name, "" to stop watching);
while watching, publishes /door_detector/door_open (std_msgs/Bool) at 5 Hz when the door is in view
(robot in a room it joins), each reading of an open door coming out False with
~false_negative (default 0.02).
"""

from __future__ import annotations

import threading

import rospy
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, String
from std_srvs.srv import Trigger, TriggerResponse

from plp_rosplan.mock.fleet_faults import Stall
from plp_rosplan.mock.ros_io import (
    ModuleParams,
    Odom,
    building_parameter,
    pose_msg,
    stamped,
    to_point,
)
from plp_rosplan.mock.sensing import Candidate, DoorDetector, ObjectDetector
from plp_rosplan.msg import ObjectStates

DOOR_READING_RATE = 5.0  # Hz


class ObjectDetectorNode:
    """A Trigger service that looks once and publishes the pose of what it saw."""

    def __init__(self, params: ModuleParams, kind: str, default_miss: float, candidates) -> None:
        self.params = params
        self.kind = kind
        self.building = building_parameter()
        self.candidates = candidates
        self.default_miss = default_miss
        self.detector = ObjectDetector(params.random(f"{kind}_detector"), default_miss)
        self.odom = Odom()
        self.lock = threading.Lock()
        self.result = rospy.Publisher(f"{kind}_detector/{kind}_pose", PoseStamped, queue_size=1)
        rospy.Service(f"{kind}_detector/detect", Trigger, self.on_detect)
        self.stall = Stall(params)

    def on_detect(self, _request) -> TriggerResponse:
        if self.stall.hold():
            return TriggerResponse(False, f"{self.kind} detector stalled")
        with self.lock:
            self.detector.miss_probability = self.params.probability("miss_probability", self.default_miss)
            rospy.sleep(self.detector.duration())
            robot = self.odom.wait_for_pose()
            if robot is None:
                return TriggerResponse(False, "no odometry on /odom")
            seen = self.detector.look(self.building, robot, self.candidates())
        if seen is None:
            rospy.loginfo("sim_%s_detector: nothing seen", self.kind)
            return TriggerResponse(False, f"no {self.kind} in view")
        self.result.publish(stamped(pose_msg(seen.position), self.building.frame))
        rospy.loginfo(
            "sim_%s_detector: %s at (%.3f, %.3f, %.3f)",
            self.kind,
            seen.name,
            seen.position.x,
            seen.position.y,
            seen.position.z,
        )
        return TriggerResponse(True, f"found {seen.name}")


class ObjectStatesCache:
    """The latest ground truth of the world's objects, as detector candidates."""

    def __init__(self) -> None:
        self.latest: list[Candidate] = []
        rospy.Subscriber("sim_world/objects", ObjectStates, self.on_objects, queue_size=1)

    def on_objects(self, message: ObjectStates) -> None:
        self.latest = [
            Candidate(name, to_point(pose.position), support)
            for name, pose, support in zip(message.name, message.pose, message.support)
        ]

    def __call__(self) -> list[Candidate]:
        return self.latest


class DoorDetectorNode:
    def __init__(self, params: ModuleParams) -> None:
        self.building = building_parameter()
        self.detector = DoorDetector(
            params.random("door_detector"), params.probability("false_negative", 0.02)
        )
        self.odom = Odom()
        self.watched = ""
        self.door_angles: dict[str, float] = {}
        self.reading = rospy.Publisher("door_detector/door_open", Bool, queue_size=10)
        rospy.Subscriber("door_states", JointState, self.on_doors, queue_size=1)
        rospy.Subscriber("door_detector/watch", String, self.on_watch, queue_size=10)
        rospy.Timer(rospy.Duration(1.0 / DOOR_READING_RATE), self.on_tick)

    def on_doors(self, message: JointState) -> None:
        self.door_angles = dict(zip(message.name, message.position))

    def on_watch(self, message: String) -> None:
        if message.data and message.data not in self.building.openings:
            rospy.logwarn("sim_door_detector: unknown door %r, not watching", message.data)
            return
        self.watched = message.data

    def on_tick(self, _event) -> None:
        robot = self.odom.pose
        if not self.watched or robot is None or self.watched not in self.door_angles:
            return
        value = self.detector.reading(self.building, robot, self.watched, self.door_angles[self.watched])
        if value is not None:
            self.reading.publish(Bool(value))


def start_cup_detector(params: ModuleParams) -> None:
    ObjectDetectorNode(params, "cup", 0.1, ObjectStatesCache())


def start_button_detector(params: ModuleParams) -> None:
    buttons = [Candidate(b.name, b.position) for b in building_parameter().buttons.values()]
    ObjectDetectorNode(params, "button", 0.05, lambda: buttons)
