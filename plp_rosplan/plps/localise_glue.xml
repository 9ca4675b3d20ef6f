<?xml version="1.0" encoding="utf-8"?>
<!-- sim_localiser: /global_localization (std_srvs/Empty) starts it; /amcl_pose carries the estimate. -->
<plps:code_generator_glue xmlns:plps="PLP-schemas">
  <parameter_location>
    <param name="odometry" />
    <ROS_topic name="/odom" message_type="nav_msgs/Odometry" />
  </parameter_location>

  <parameter_location>
    <param name="robot_pose" />
    <ROS_topic name="/amcl_pose" message_type="geometry_msgs/PoseWithCovarianceStamped" />
  </parameter_location>

  <variable_binding variable="position_variance">
    <expression value="robot_pose.pose.covariance[0]" />
  </variable_binding>

  <trigger>
    <ROS_service name="/global_localization" service_type="std_srvs/Empty" />
  </trigger>
</plps:code_generator_glue>
