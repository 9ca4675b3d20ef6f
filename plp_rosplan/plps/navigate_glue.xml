<?xml version="1.0" encoding="utf-8"?>
<!-- sim_navigation: a move_base action server; each room's waypoint is a frame named after it. -->
<plps:code_generator_glue xmlns:plps="PLP-schemas">
  <parameter_location>
    <param name="destination" />
    <ROS_action name="/move_base" action_type="move_base_msgs/MoveBaseAction">
      <field_in_message field_name="target_pose.header.frame_id" part="goal" />
    </ROS_action>
  </parameter_location>

  <parameter_location>
    <param name="robot_pose" />
    <ROS_topic name="/amcl_pose" message_type="geometry_msgs/PoseWithCovarianceStamped" />
  </parameter_location>

  <parameter_location>
    <param name="odometry" />
    <ROS_topic name="/odom" message_type="nav_msgs/Odometry" />
  </parameter_location>

  <parameter_location>
    <param name="goal_status" />
    <ROS_topic name="/move_base/result" message_type="move_base_msgs/MoveBaseActionResult">
      <field_in_message field_name="status.status" />
    </ROS_topic>
  </parameter_location>

  <parameter_location>
    <param name="goal_status_text" />
    <ROS_topic name="/move_base/result" message_type="move_base_msgs/MoveBaseActionResult">
      <field_in_message field_name="status.text" />
    </ROS_topic>
  </parameter_location>

  <variable_binding variable="base_x">
    <expression value="odometry.pose.pose.position.x" />
  </variable_binding>
  <variable_binding variable="base_y">
    <expression value="odometry.pose.pose.position.y" />
  </variable_binding>

  <trigger>
    <ROS_action name="/move_base" action_type="move_base_msgs/MoveBaseAction">
      <!-- the waypoint itself: the origin of the destination's frame, an identity orientation -->
      <field_value field_name="target_pose.pose.orientation.w" value="1" />
    </ROS_action>
  </trigger>

  <stop>
    <ROS_action name="/move_base" action_type="move_base_msgs/MoveBaseAction" />
  </stop>

  <!-- planning arguments only: the module does not take them -->
  <planning_only>
    <param name="origin" />
  </planning_only>
</plps:code_generator_glue>
