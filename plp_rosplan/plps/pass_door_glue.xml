<?xml version="1.0" encoding="utf-8"?>
<!-- sim_door_pass: the door's name on /pass_door/cmd starts it, "stop" stops it; it answers on
     /pass_door/result. The rooms are only the planner's: the module finds the other side itself. -->
<plps:code_generator_glue xmlns:plps="PLP-schemas">
  <parameter_location>
    <param name="door" />
    <ROS_topic name="/pass_door/cmd" message_type="std_msgs/String">
      <field_in_message field_name="data" field_type="string" />
    </ROS_topic>
  </parameter_location>

  <parameter_location>
    <param name="odometry" />
    <ROS_topic name="/odom" message_type="nav_msgs/Odometry" />
  </parameter_location>

  <parameter_location>
    <param name="pass_result" />
    <ROS_topic name="/pass_door/result" message_type="std_msgs/String">
      <field_in_message field_name="data" field_type="string" />
    </ROS_topic>
  </parameter_location>

  <variable_binding variable="base_x">
    <expression value="odometry.pose.pose.position.x" />
  </variable_binding>
  <variable_binding variable="base_y">
    <expression value="odometry.pose.pose.position.y" />
  </variable_binding>

  <stop>
    <ROS_topic name="/pass_door/cmd" message_type="std_msgs/String">
      <field_value field_name="data" value="'stop'" />
    </ROS_topic>
  </stop>

  <!-- planning arguments only: the module does not take them -->
  <planning_only>
    <param name="destination" />
    <param name="origin" />
  </planning_only>
</plps:code_generator_glue>
