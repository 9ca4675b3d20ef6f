"""sim_door_pass: drives the base through a door to the room on its other side.

Command topic /pass_door/cmd (std_msgs/String: the door's name; "stop" stops the base).  Result
topic /pass_door/result (std_msgs/String), one per command: "succeeded", or the failure:
"door closed" (read from /door_states before moving), "not at the door", "unknown door ...",
"collision with the door frame" (chance ~collision_probability, default 0.03: the base stops in
front of the door), "robot stuck: ..." (e.g. the door closed while passing), "stopped", "busy".
"""

from __future__ import annotations

import threading

import rospy
from geometry_msgs.msg import Twist
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from plp_rosplan.mock.driving import Outcome, door_pass_run
from plp_rosplan.mock.ros_io import ModuleParams, Odom, building_parameter
from plp_rosplan.mock.world import PASSABLE_ANGLE, RobotLimits

CONTROL_RATE = 20.0  # Hz
STOP = "stop"


class DoorPassNode:
    def __init__(self, params: ModuleParams) -> None:
        self.building = building_parameter()
        self.limits = RobotLimits()
        self.params = params
        self.rng = params.random("door_pass")
        self.odom = Odom()
        self.door_angles: dict[str, float] = {}
        self.busy = threading.Lock()
        self.stop_requested = threading.Event()
        self.cmd_vel = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.result = rospy.Publisher("pass_door/result", String, queue_size=10)
        rospy.Subscriber("door_states", JointState, self.on_doors, queue_size=1)
        rospy.Subscriber("pass_door/cmd", String, self.on_command, queue_size=10)

    def on_doors(self, message: JointState) -> None:
        self.door_angles = dict(zip(message.name, message.position))

    def on_command(self, message: String) -> None:
        if message.data == STOP:
            self.stop_requested.set()
            return
        if not self.busy.acquire(blocking=False):
            self.result.publish(String("busy"))
            return
        self.stop_requested.clear()
        threading.Thread(target=self.pass_door, args=(message.data,), daemon=True).start()

    def pass_door(self, door: str) -> None:
        try:
            outcome = self.drive_through(door)
            rospy.loginfo("sim_door_pass: %s: %s", door, outcome)
            self.result.publish(String(outcome))
        finally:
            self.busy.release()

    def drive_through(self, door: str) -> str:
        start = self.odom.wait_for_pose()
        if start is None:
            return "no odometry on /odom"
        rospy.sleep(0.3)  # the laser looks at the door before the base moves
        passable = self.door_angles.get(door, 0.0) >= PASSABLE_ANGLE
        run = door_pass_run(
            self.building,
            start,
            door,
            passable,
            self.limits,
            self.rng,
            self.params.probability("collision_probability", 0.03),
        )
        if isinstance(run, str):
            return run
        rate = rospy.Rate(CONTROL_RATE)
        while not rospy.is_shutdown():
            if self.stop_requested.is_set():
                self.cmd_vel.publish(Twist())
                return "stopped"
            step = run.step(self.odom.pose_since(start), rospy.get_time())
            command = Twist()
            command.linear.x, command.angular.z = step.linear, step.angular
            self.cmd_vel.publish(command)
            if step.outcome is Outcome.SUCCEEDED:
                return "succeeded"
            if step.outcome is Outcome.FAILED:
                return step.reason
            rate.sleep()
        return "shutting down"
