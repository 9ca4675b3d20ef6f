<?xml version="1.0" encoding="utf-8"?>
<!-- sim_door_detector: a door's name on /door_detector/watch starts it, "" stops it. -->
<plps:code_generator_glue xmlns:plps="PLP-schemas">
  <parameter_location>
    <param name="door" />
    <ROS_topic name="/door_detector/watch" message_type="std_msgs/String">
      <field_in_message field_name="data" field_type="string" />
    </ROS_topic>
  </parameter_location>

  <parameter_location>
    <param name="door_seen_open" />
    <ROS_topic name="/door_detector/door_open" message_type="std_msgs/Bool">
      <field_in_message field_name="data" field_type="bool" />
    </ROS_topic>
  </parameter_location>

  <stop>
    <ROS_topic name="/door_detector/watch" message_type="std_msgs/String">
      <field_value field_name="data" value="''" />
    </ROS_topic>
  </stop>

  <!-- planning arguments only: the module does not take them -->
  <planning_only>
    <param name="beyond" />
    <param name="room" />
  </planning_only>
</plps:code_generator_glue>
