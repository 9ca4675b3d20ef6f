<?xml version="1.0" encoding="utf-8"?>
<!-- sim_press_button: a service taking the button's pose; the door's hinge is on /door_states. -->
<plps:code_generator_glue xmlns:plps="PLP-schemas">
  <parameter_location>
    <param name="button_pose">
      <field value="button" />
    </param>
    <ROS_service name="/arm/press_button" service_type="plp_rosplan/PressButton">
      <field_in_message field_name="button_pose" part="request" />
    </ROS_service>
  </parameter_location>

  <parameter_location>
    <param name="door_states" />
    <ROS_topic name="/door_states" message_type="sensor_msgs/JointState" />
  </parameter_location>

  <parameter_location>
    <param name="push_made" />
    <ROS_service name="/arm/press_button" service_type="plp_rosplan/PressButton">
      <field_in_message field_name="success" part="response" />
    </ROS_service>
  </parameter_location>

  <parameter_location>
    <param name="push_message" />
    <ROS_service name="/arm/press_button" service_type="plp_rosplan/PressButton">
      <field_in_message field_name="message" part="response" />
    </ROS_service>
  </parameter_location>

  <!-- the building has one door, the first joint of /door_states -->
  <variable_binding variable="door_angle">
    <expression value="door_states.position[0]" />
  </variable_binding>

  <!-- planning arguments only: the module does not take them -->
  <planning_only>
    <param name="button" />
    <param name="door" />
    <param name="room" />
  </planning_only>
</plps:code_generator_glue>
