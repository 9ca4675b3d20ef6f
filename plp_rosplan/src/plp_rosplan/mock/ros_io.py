"""The rospy side shared by the simulated module nodes: parameters, odometry, message conversions."""

from __future__ import annotations

import math
import threading
from typing import Any

import rospy
from geometry_msgs.msg import Point as PointMsg
from geometry_msgs.msg import Pose, PoseStamped, Quaternion
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool

from plp_rosplan.mock.building import Building, BuildingError, load_building
from plp_rosplan.mock.chance import module_random
from plp_rosplan.mock.geometry import Point, Pose2D


def building_parameter() -> Building:
    """The map in the ROS parameter /building (sim_world.launch loads plps/building.yaml there)."""
    data = rospy.get_param("/building", None)
    if data is None:
        raise BuildingError(
            "the ROS parameter /building is not set: load plps/building.yaml into it (sim_world.launch does)"
        )
    return load_building(data, source="ROS parameter /building")


class ModuleParams:
    """A simulated module's private parameters, named after its node: ``~name`` when the module
    runs as its own node, ``<namespace>/<its node name>/name`` when it shares a process with the
    others (sim_modules), so launch files and tests set the same names either way."""

    def __init__(self, node: str | None = None) -> None:
        """``node``: the module's node name (relative to the namespace); default this node's."""
        self.node = rospy.get_name() if node is None else str(rospy.resolve_name(node))

    def get(self, name: str, default: Any) -> Any:
        return rospy.get_param(f"{self.node}/{name}", default)

    def random(self, module: str):
        """The module's random stream, seeded by its ``seed`` or, failing that, the run's
        ``/sim_seed``."""
        return module_random(self.get("seed", rospy.get_param("/sim_seed", 0)), module)

    def probability(self, name: str, default: float) -> float:
        """A probability, read when needed so that it can be changed while the module runs; a
        value that is not a probability is logged and the default used."""
        value = self.get(name, default)
        try:
            probability = float(value)
        except (TypeError, ValueError):
            probability = -1.0
        if not 0.0 <= probability <= 1.0:
            rospy.logerr(
                "%s/%s must be a probability in [0, 1], got %r; using %g", self.node, name, value, default
            )
            return default
        return probability


def yaw_quaternion(yaw: float) -> Quaternion:
    return Quaternion(0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def quaternion_yaw(q: Quaternion) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def to_point(message: PointMsg) -> Point:
    return Point(message.x, message.y, message.z)


def to_point_msg(point: Point) -> PointMsg:
    return PointMsg(point.x, point.y, point.z)


def pose_msg(point: Point, yaw: float = 0.0) -> Pose:
    return Pose(position=to_point_msg(point), orientation=yaw_quaternion(yaw))


def stamped(pose: Pose, frame: str) -> PoseStamped:
    message = PoseStamped(pose=pose)
    message.header.stamp = rospy.Time.now()
    message.header.frame_id = frame
    return message


def to_pose2d(pose: Pose) -> Pose2D:
    return Pose2D(pose.position.x, pose.position.y, quaternion_yaw(pose.orientation))


class Odom:
    """The latest odometry (exact in the simulation, in the map frame) with the base acceleration."""

    def __init__(self, topic: str = "odom"):
        self._lock = threading.Lock()
        self._pose: Pose2D | None = None
        self._speed = 0.0
        self._stamp = 0.0
        self.acceleration = 0.0
        rospy.Subscriber(topic, Odometry, self._on_odometry, queue_size=1)

    def _on_odometry(self, message: Odometry) -> None:
        stamp = message.header.stamp.to_sec()
        speed = message.twist.twist.linear.x
        with self._lock:
            if self._pose is not None and stamp > self._stamp:
                self.acceleration = (speed - self._speed) / (stamp - self._stamp)
            self._pose, self._speed, self._stamp = to_pose2d(message.pose.pose), speed, stamp

    @property
    def pose(self) -> Pose2D | None:
        with self._lock:
            return self._pose

    def wait_for_pose(self, timeout: float = 5.0) -> Pose2D | None:
        deadline = rospy.get_time() + timeout
        while self.pose is None and rospy.get_time() < deadline and not rospy.is_shutdown():
            rospy.sleep(0.05)
        return self.pose

    def pose_since(self, first: Pose2D) -> Pose2D:
        """The latest pose once :meth:`wait_for_pose` has given ``first``: a received pose is only
        ever replaced by a newer one, so from then on there always is one."""
        latest = self.pose
        return first if latest is None else latest


class GripperSensor:
    """Whether the gripper holds an object, from /gripper/object_detected."""

    def __init__(self, topic: str = "gripper/object_detected"):
        self.holding: bool | None = None
        rospy.Subscriber(topic, Bool, self._on_state, queue_size=1)

    def _on_state(self, message: Bool) -> None:
        self.holding = message.data
