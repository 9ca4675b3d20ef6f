"""sim_world: the simulated building, robot base, doors, objects and gripper.

Publishes /odom (nav_msgs/Odometry, exact, map frame), /door_states (sensor_msgs/JointState: one
hinge per door, radians, pi/2 = open), /gripper/object_detected (std_msgs/Bool) and
/sim_world/objects (plp_rosplan/ObjectStates); obeys /cmd_vel (geometry_msgs/Twist); offers the
physics services /sim_world/close_gripper, /sim_world/open_gripper and /sim_world/push_at.
Parameters: /building (the map), ~start_room (default lab), ~rate (Hz, default 20), ~state_file
(default empty: none): a JSON file the world saves its state to as it changes and takes up again
when it starts, so that a world killed and respawned goes on with the robot, doors and cups where
they were, which is what the knowledge base still says.
"""

from __future__ import annotations

import json
import threading
from pathlib import Path

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool

from plp_rosplan.mock.ros_io import building_parameter, pose_msg, to_point
from plp_rosplan.mock.world import World
from plp_rosplan.msg import ObjectStates
from plp_rosplan.private_files import replace_whole
from plp_rosplan.srv import (
    CloseGripper,
    CloseGripperResponse,
    OpenGripper,
    OpenGripperResponse,
    PushAt,
    PushAtResponse,
)

SAVE_PERIOD = 0.2  # seconds between two saves of a moving world's state


class WorldNode:
    def __init__(
        self,
        fleet_world: World | None = None,
        namespace: str = "",
        lock: threading.Lock | None = None,
        state_file: str | None = None,
    ) -> None:
        """One robot of ``fleet_world`` under ``namespace`` (mock.fleet_world_node), else the one robot;
        ``state_file``: where its state is saved and taken up again (None: ``~state_file``)."""
        building = building_parameter()
        start_room = fleet_world.robot_room if fleet_world else rospy.get_param("~start_room", "lab")
        if start_room not in building.rooms:
            raise ValueError(
                f"~start_room {start_room!r} is not a room of the map (rooms: {', '.join(building.rooms)})"
            )
        self.world = fleet_world or World(building, start_room=start_room)
        self.lock = lock or threading.Lock()
        given = str(rospy.get_param("~state_file", "")) if state_file is None else state_file
        self.state_file = Path(given) if given else None
        self.saved: dict | None = None
        self.last_save = -float("inf")
        if self.state_file is not None:
            self.take_up_saved_state(self.state_file)
        ns = namespace.rstrip("/") + "/" if namespace else "/"
        self.odom = rospy.Publisher(ns + "odom", Odometry, queue_size=10)
        self.doors = rospy.Publisher(ns + "door_states", JointState, queue_size=10)
        self.gripper = rospy.Publisher(ns + "gripper/object_detected", Bool, queue_size=10)
        self.objects = rospy.Publisher(ns + "sim_world/objects", ObjectStates, queue_size=10)
        rospy.Subscriber(ns + "cmd_vel", Twist, self.on_cmd_vel, queue_size=1)
        rospy.Service(ns + "sim_world/close_gripper", CloseGripper, self.on_close_gripper)
        rospy.Service(ns + "sim_world/open_gripper", OpenGripper, self.on_open_gripper)
        rospy.Service(ns + "sim_world/push_at", PushAt, self.on_push)
        self.period = 1.0 / float(rospy.get_param("~rate", 20.0))
        self.last_step = rospy.get_time()
        rospy.Timer(rospy.Duration(self.period), self.on_tick)
        rospy.loginfo(
            "sim_world: robot in %s, doors %s",
            self.world.robot_room,
            {name: ("open" if d.passable else "closed") for name, d in self.world.doors.items()},
        )

    def on_cmd_vel(self, message: Twist) -> None:
        with self.lock:
            obeyed = self.world.command_velocity(message.linear.x, message.angular.z)
        if not obeyed:
            rospy.logwarn(
                "sim_world: /cmd_vel (%s, %s) is not finite: stopping the base",
                message.linear.x,
                message.angular.z,
            )

    def on_close_gripper(self, request) -> CloseGripperResponse:
        with self.lock:
            held = self.world.close_gripper(to_point(request.position))
            self.save()
        rospy.loginfo("sim_world: gripper closed %s", f"on {held}" if held else "empty")
        return CloseGripperResponse(held)

    def on_open_gripper(self, request) -> OpenGripperResponse:
        with self.lock:
            released, resting_on = self.world.open_gripper(to_point(request.position))
            self.save()
        if released:
            rospy.loginfo("sim_world: %s released onto %s", released, resting_on)
        return OpenGripperResponse(released, resting_on)

    def on_push(self, request) -> PushAtResponse:
        with self.lock:
            pressed = self.world.push(to_point(request.position))
            self.save()
        rospy.loginfo("sim_world: push %s", f"pressed {pressed}" if pressed else "hit no button")
        return PushAtResponse(pressed)

    def on_tick(self, _event) -> None:
        now = rospy.get_time()
        # A late timer must not make the robot jump: the step is capped at a few periods.
        dt = min(max(now - self.last_step, 0.0), 4 * self.period)
        self.last_step = now
        with self.lock:
            self.world.step(dt)
            self.publish(rospy.Time.from_sec(now))
            if now - self.last_save >= SAVE_PERIOD:
                self.save()
                self.last_save = now

    def take_up_saved_state(self, path: Path) -> None:
        try:
            text = path.read_text(encoding="utf-8")
        except FileNotFoundError:
            return
        except OSError as error:
            rospy.logerr(
                f"sim_world: cannot read the saved state {path} ({error.strerror}): starting from the map"
            )
            return
        try:
            self.world.restore(json.loads(text))
        except ValueError as error:
            rospy.logerr(f"sim_world: {path}: {error}: starting from the map")
            return
        self.saved = self.world.snapshot()
        rospy.logwarn(f"sim_world: took up the state saved in {path}: the world goes on where it was")

    def save(self) -> None:
        """Writes the state when it changed, whole or not at all (a temporary file renamed)."""
        if self.state_file is None:
            return
        state = self.world.snapshot()
        state.pop("time")  # the clock alone changing is no reason to write
        if state == self.saved:
            return
        state["time"] = self.world.time
        try:
            # rewritten at the world's rate while the robot moves: a power cut may lose the last one
            replace_whole(self.state_file, json.dumps(state), durable=False)
        except OSError as error:
            rospy.logerr_throttle(10, f"sim_world: cannot save the state to {self.state_file}: {error}")
            return
        state.pop("time")
        self.saved = state

    def publish(self, stamp: rospy.Time) -> None:
        world = self.world
        odometry = Odometry()
        odometry.header.stamp, odometry.header.frame_id, odometry.child_frame_id = stamp, "map", "base_link"
        odometry.pose.pose = pose_msg(world.pose.point, world.pose.yaw)
        odometry.twist.twist.linear.x = world.linear_speed
        odometry.twist.twist.angular.z = world.angular_speed
        self.odom.publish(odometry)
        doors = JointState(name=list(world.doors), position=[d.angle for d in world.doors.values()])
        doors.header.stamp = stamp
        self.doors.publish(doors)
        self.gripper.publish(Bool(world.held is not None))
        states = world.object_states()
        self.objects.publish(
            ObjectStates(
                name=[s.name for s in states],
                pose=[pose_msg(s.position) for s in states],
                support=[s.support for s in states],
            )
        )


def main() -> None:
    rospy.init_node("sim_world")
    WorldNode()
    rospy.spin()
