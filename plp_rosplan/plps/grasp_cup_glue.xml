<?xml version="1.0" encoding="utf-8"?>
<!-- sim_grasp: a service taking the cup's pose; the gripper's object sensor is a Bool topic. -->
<plps:code_generator_glue xmlns:plps="PLP-schemas">
  <parameter_location>
    <param name="cup_pose">
      <field value="cup" />
    </param>
    <ROS_service name="/arm/grasp_cup" service_type="plp_rosplan/GraspCup">
      <field_in_message field_name="cup_pose" part="request" />
    </ROS_service>
  </parameter_location>

  <parameter_location>
    <param name="object_detected" />
    <ROS_topic name="/gripper/object_detected" message_type="std_msgs/Bool">
      <field_in_message field_name="data" field_type="bool" />
    </ROS_topic>
  </parameter_location>

  <parameter_location>
    <param name="grasp_succeeded" />
    <ROS_service name="/arm/grasp_cup" service_type="plp_rosplan/GraspCup">
      <field_in_message field_name="success" part="response" />
    </ROS_service>
  </parameter_location>

  <parameter_location>
    <param name="grasp_message" />
    <ROS_service name="/arm/grasp_cup" service_type="plp_rosplan/GraspCup">
      <field_in_message field_name="message" part="response" />
    </ROS_service>
  </parameter_location>

  <!-- planning arguments only: the module does not take them -->
  <planning_only>
    <param name="cup" />
    <param name="room" />
  </planning_only>
</plps:code_generator_glue>
