<?xml version="1.0" encoding="utf-8"?>
<!-- sim_cup_detector: a Trigger service that looks once; the pose is published just before it answers.
     The detector looks at the room the robot is in: cup and room are only the planner's. -->
<plps:code_generator_glue xmlns:plps="PLP-schemas">
  <parameter_location>
    <param name="cup_pose">
      <field value="cup" />
    </param>
    <ROS_topic name="/cup_detector/cup_pose" message_type="geometry_msgs/PoseStamped" />
  </parameter_location>

  <parameter_location>
    <param name="detection_succeeded" />
    <ROS_service name="/cup_detector/detect" service_type="std_srvs/Trigger">
      <field_in_message field_name="success" part="response" />
    </ROS_service>
  </parameter_location>

  <parameter_location>
    <param name="detection_message" />
    <ROS_service name="/cup_detector/detect" service_type="std_srvs/Trigger">
      <field_in_message field_name="message" part="response" />
    </ROS_service>
  </parameter_location>

  <trigger>
    <ROS_service name="/cup_detector/detect" service_type="std_srvs/Trigger" />
  </trigger>

  <!-- planning arguments only: the module does not take them -->
  <planning_only>
    <param name="cup" />
    <param name="room" />
  </planning_only>
</plps:code_generator_glue>
