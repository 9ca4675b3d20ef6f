<?xml version="1.0" encoding="utf-8"?>
<!-- sim_place: a service taking the surface's name; gripper sensor and stabiliser tilt as topics. -->
<plps:code_generator_glue xmlns:plps="PLP-schemas">
  <parameter_location>
    <param name="surface" />
    <ROS_service name="/arm/place_cup" service_type="plp_rosplan/PlaceCup">
      <field_in_message field_name="surface" field_type="string" part="request" />
    </ROS_service>
  </parameter_location>

  <parameter_location>
    <param name="object_detected" />
    <ROS_topic name="/gripper/object_detected" message_type="std_msgs/Bool">
      <field_in_message field_name="data" field_type="bool" />
    </ROS_topic>
  </parameter_location>

  <parameter_location>
    <param name="cup_tilt" />
    <ROS_topic name="/cup_stabiliser/tilt" message_type="std_msgs/Float64">
      <field_in_message field_name="data" field_type="float64" />
    </ROS_topic>
  </parameter_location>

  <parameter_location>
    <param name="place_succeeded" />
    <ROS_service name="/arm/place_cup" service_type="plp_rosplan/PlaceCup">
      <field_in_message field_name="success" part="response" />
    </ROS_service>
  </parameter_location>

  <parameter_location>
    <param name="place_message" />
    <ROS_service name="/arm/place_cup" service_type="plp_rosplan/PlaceCup">
      <field_in_message field_name="message" part="response" />
    </ROS_service>
  </parameter_location>

  <variable_binding variable="cup_is_level">
    <expression value="|cup_tilt| &lt; 0.1" />
  </variable_binding>

  <!-- planning arguments only: the module does not take them -->
  <planning_only>
    <param name="cup" />
    <param name="room" />
  </planning_only>
</plps:code_generator_glue>
