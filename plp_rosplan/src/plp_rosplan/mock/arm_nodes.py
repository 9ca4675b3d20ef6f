"""sim_grasp, sim_place, sim_press_button and sim_cup_stabiliser: the 6-DOF arm's behaviours.

Grasp: service /arm/grasp_cup (plp_rosplan/GraspCup: cup_pose -> success, message), 1.5-2 s; the
cup slips while lifting with ~slip_probability (default 0.13) and falls to the floor.
Place: service /arm/place_cup (plp_rosplan/PlaceCup: surface -> success, message), 1.2-1.6 s;
the arm's motion planner fails with ~failure_probability (default 0.03), the cup stays in hand.
Press: service /arm/press_button (plp_rosplan/PressButton: button_pose -> success, message),
0.8-1.1 s; the push lands beside the button with ~miss_probability (default 0.1), and the answer
is still success (only /door_states tells whether the door opens).
Each reads /odom and /gripper/object_detected and acts through sim_world's gripper services.
The probabilities are read at each request, so a test can change them while the node runs.

Cup stabiliser: service /cup_stabiliser/enable (std_srvs/SetBool) starts (true) or stops (false)
levelling the carried cup; its wrist sensor publishes /cup_stabiliser/tilt (std_msgs/Float64,
radians from vertical) at 10 Hz, on or off: 0.25 rad off (the arm's rest posture); on, from 0.25 rad
down to level while the arm settles (0.2-0.4 s), then a few hundredths from the base's
accelerations, except for one disturbance of 0.45 rad with ~disturbance_probability (default 0.03)
per carry.
"""

from __future__ import annotations

import threading

import rospy
from std_msgs.msg import Float64
from std_srvs.srv import SetBool, SetBoolResponse

from plp_rosplan.mock.arm import Arm, ArmResult, CupLeveller
from plp_rosplan.mock.geometry import Point
from plp_rosplan.mock.ros_io import (
    GripperSensor,
    ModuleParams,
    Odom,
    building_parameter,
    to_point,
    to_point_msg,
)
from plp_rosplan.srv import (
    CloseGripper,
    GraspCup,
    GraspCupResponse,
    OpenGripper,
    PlaceCup,
    PlaceCupResponse,
    PressButton,
    PressButtonResponse,
    PushAt,
)

TILT_RATE = 10.0  # Hz


class WorldArm:
    """The arm hardware as sim_world simulates it."""

    def __init__(self) -> None:
        for name in ("sim_world/close_gripper", "sim_world/open_gripper", "sim_world/push_at"):
            rospy.wait_for_service(name)
        self._close = rospy.ServiceProxy("sim_world/close_gripper", CloseGripper)
        self._open = rospy.ServiceProxy("sim_world/open_gripper", OpenGripper)
        self._push = rospy.ServiceProxy("sim_world/push_at", PushAt)

    def wait(self, seconds: float) -> None:
        rospy.sleep(seconds)

    def close_gripper(self, at: Point) -> str:
        return self._close(to_point_msg(at)).object

    def open_gripper(self, at: Point) -> tuple[str, str]:
        answer = self._open(to_point_msg(at))
        return answer.object, answer.resting_on

    def push(self, at: Point) -> str:
        return self._push(to_point_msg(at)).pressed


class ArmBehaviourNode:
    """One arm service; requests are served one at a time, as the arm can do one thing at once."""

    def __init__(self, params: ModuleParams, module: str) -> None:
        self.module = module
        self.arm = Arm(WorldArm(), params.random(module))
        self.odom = Odom()
        self.gripper = GripperSensor()
        self.lock = threading.Lock()

    def perform(self, action) -> ArmResult:
        with self.lock:
            base = self.odom.wait_for_pose()
            if base is None:
                return ArmResult(False, "no odometry on /odom")
            try:
                result = action(base, bool(self.gripper.holding))
            except rospy.ServiceException as error:
                result = ArmResult(False, f"arm hardware failed: {error}")
        log = rospy.loginfo if result.success else rospy.logwarn
        log("sim_%s: %s", self.module, result.message)
        return result


def start_grasp(params: ModuleParams) -> None:
    node = ArmBehaviourNode(params, "grasp")

    def on_grasp(request) -> GraspCupResponse:
        target = to_point(request.cup_pose.pose.position)
        slip = params.probability("slip_probability", 0.13)
        result = node.perform(lambda base, holding: node.arm.grasp(base, holding, target, slip))
        return GraspCupResponse(result.success, result.message)

    rospy.Service("arm/grasp_cup", GraspCup, on_grasp)


def start_place(params: ModuleParams) -> None:
    node = ArmBehaviourNode(params, "place")
    building = building_parameter()

    def on_place(request) -> PlaceCupResponse:
        failure = params.probability("failure_probability", 0.03)
        result = node.perform(
            lambda base, holding: node.arm.place(base, holding, building, request.surface, failure)
        )
        return PlaceCupResponse(result.success, result.message)

    rospy.Service("arm/place_cup", PlaceCup, on_place)


def start_press_button(params: ModuleParams) -> None:
    node = ArmBehaviourNode(params, "press_button")

    def on_press(request) -> PressButtonResponse:
        target = to_point(request.button_pose.pose.position)
        miss = params.probability("miss_probability", 0.1)
        result = node.perform(lambda base, _holding: node.arm.press(base, target, miss))
        return PressButtonResponse(result.success, result.message)

    rospy.Service("arm/press_button", PressButton, on_press)


def start_cup_stabiliser(params: ModuleParams) -> None:
    leveller = CupLeveller(params.random("cup_stabiliser"), noise=params.random("cup_stabiliser/noise"))
    odom = Odom()
    tilt = rospy.Publisher("cup_stabiliser/tilt", Float64, queue_size=10)

    def on_enable(request) -> SetBoolResponse:
        if request.data:
            leveller.disturbance_probability = params.probability("disturbance_probability", 0.03)
            leveller.start(rospy.get_time())
            return SetBoolResponse(True, "levelling the cup")
        leveller.stop()
        return SetBoolResponse(True, "stopped")

    def on_tick(_event) -> None:
        tilt.publish(Float64(leveller.tilt(rospy.get_time(), odom.acceleration)))

    rospy.Service("cup_stabiliser/enable", SetBool, on_enable)
    rospy.Timer(rospy.Duration(1.0 / TILT_RATE), on_tick)
