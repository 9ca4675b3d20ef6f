<?xml version="1.0"?>
<launch>
  <arg name="node_name"         default="rosplan_planner_interface"/>
  <arg name="use_problem_topic" default="true"/>
  <arg name="problem_topic"     default="/rosplan_problem_interface/problem_instance"/>
  <arg name="planner_topic"     default="planner_output"/>
  <arg name="domain_path"       default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"/>
  <!-- written files go to a data folder ($ROS_HOME/plp_rosplan/), never into the package -->
  <arg name="data_path"         default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/plp_rosplan/')"/>
  <arg name="problem_path"      default="$(arg data_path)problem.pddl"/>
  <!-- "embedded" (or empty): unified-planning in-process; else a shell command with DOMAIN and PROBLEM -->
  <arg name="planner_command"   default="embedded"/>
  <arg name="planner_interface" default="popf_planner_interface"/>
  <arg name="planner_timeout"   default="60"/>
  <!-- false: a planning_server_params request or start_planning goal may name only "embedded", this
       node's planner_command or rosplan_planning_system's common/bin wrappers, any other command is
       refused; true: a request's command runs through the shell, as in ROSPlan (anyone who can call
       the service runs programs as this node's user) -->
  <arg name="allow_request_planner_commands" default="false"/>

  <node name="$(arg node_name)" pkg="plp_rosplan" type="$(arg planner_interface)" respawn="false" output="screen">
    <param name="use_problem_topic" value="$(arg use_problem_topic)"/>
    <param name="problem_topic"     value="$(arg problem_topic)"/>
    <param name="planner_topic"     value="$(arg planner_topic)"/>
    <param name="domain_path"       value="$(arg domain_path)"/>
    <param name="problem_path"      value="$(arg problem_path)"/>
    <param name="data_path"         value="$(arg data_path)"/>
    <param name="planner_command"   value="$(arg planner_command)"/>
    <param name="planner_timeout"   value="$(arg planner_timeout)"/>
    <param name="allow_request_planner_commands" value="$(arg allow_request_planner_commands)"/>
  </node>
</launch>
