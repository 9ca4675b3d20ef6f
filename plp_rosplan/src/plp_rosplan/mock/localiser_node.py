"""sim_localiser: an amcl-like localiser that keeps publishing its pose estimate.

Publishes /amcl_pose (geometry_msgs/PoseWithCovarianceStamped, position variance 0.0004 m^2) every
~period seconds (default 0.5) while localised.  At start it is not localised and publishes nothing.
Service /global_localization (std_srvs/Empty) starts a global localisation: the estimate is lost
until it converges, in 0.5-1.0 s or, with ~failure_probability (default 0.05), only after 6 s.
"""

from __future__ import annotations

import rospy
from geometry_msgs.msg import PoseWithCovarianceStamped
from std_srvs.srv import Empty, EmptyResponse

from plp_rosplan.mock.ros_io import ModuleParams, Odom, pose_msg
from plp_rosplan.mock.sensing import Localiser


class LocaliserNode:
    def __init__(self, params: ModuleParams) -> None:
        self.params = params
        self.localiser = Localiser(params.random("localiser"), noise=params.random("localiser/noise"))
        self.odom = Odom()
        self.estimate = rospy.Publisher("amcl_pose", PoseWithCovarianceStamped, queue_size=10)
        rospy.Service("global_localization", Empty, self.on_global_localization)
        rospy.Timer(rospy.Duration(float(params.get("period", 0.5))), self.on_tick)

    def on_global_localization(self, _request) -> EmptyResponse:
        self.localiser.failure_probability = self.params.probability("failure_probability", 0.05)
        self.localiser.relocalise(rospy.get_time())
        rospy.loginfo("sim_localiser: global localisation started")
        return EmptyResponse()

    def on_tick(self, _event) -> None:
        truth = self.odom.pose
        if truth is None:
            return
        estimate = self.localiser.estimate(truth, rospy.get_time())
        if estimate is None:
            return
        pose, variance = estimate
        message = PoseWithCovarianceStamped()
        message.header.stamp, message.header.frame_id = rospy.Time.now(), "map"
        message.pose.pose = pose_msg(pose.point, pose.yaw)
        covariance = [0.0] * 36
        covariance[0] = covariance[7] = covariance[35] = variance
        message.pose.covariance = covariance
        self.estimate.publish(message)
