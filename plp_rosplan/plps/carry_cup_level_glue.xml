<?xml version="1.0" encoding="utf-8"?>
<!-- sim_cup_stabiliser: SetBool true starts levelling, false stops it; the tilt is a Float64 topic.
     There is one gripper, so the module needs no cup name. -->
<plps:code_generator_glue xmlns:plps="PLP-schemas">
  <parameter_location>
    <param name="cup_tilt" />
    <ROS_topic name="/cup_stabiliser/tilt" message_type="std_msgs/Float64">
      <field_in_message field_name="data" field_type="float64" />
    </ROS_topic>
  </parameter_location>

  <parameter_location>
    <param name="object_detected" />
    <ROS_topic name="/gripper/object_detected" message_type="std_msgs/Bool">
      <field_in_message field_name="data" field_type="bool" />
    </ROS_topic>
  </parameter_location>

  <!-- level: within 0.1 rad of vertical -->
  <variable_binding variable="cup_is_level">
    <expression value="|cup_tilt| &lt; 0.1" />
  </variable_binding>

  <trigger>
    <ROS_service name="/cup_stabiliser/enable" service_type="std_srvs/SetBool">
      <field_value field_name="data" value="TRUE" />
    </ROS_service>
  </trigger>

  <stop>
    <ROS_service name="/cup_stabiliser/enable" service_type="std_srvs/SetBool">
      <field_value field_name="data" value="FALSE" />
    </ROS_service>
  </stop>

  <!-- planning arguments only: the module does not take them -->
  <planning_only>
    <param name="cup" />
  </planning_only>
</plps:code_generator_glue>
