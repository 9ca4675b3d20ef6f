<?xml version="1.0"?>
<!-- ROSPlan's planner interface include (same arguments), run by plp_rosplan; ~planner_timeout and the
     embedded planner are in $(find plp_rosplan)/launch/includes/planner_interface.launch. Unlike
     ROSPlan, a planning_server_params request or start_planning goal may name only "embedded", this
     planner_command or a common/bin wrapper: other commands are refused, unless that file's
     allow_request_planner_commands:=true runs them through the shell as ROSPlan does. -->
<launch>
  <arg name="node_name"         default="rosplan_planner_interface"/>
  <arg name="use_problem_topic" default="true"/>
  <arg name="problem_topic"     default="/rosplan_problem_interface/problem_instance"/>
  <arg name="planner_topic"     default="planner_output"/>
  <arg name="domain_path"       default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"/>
  <!-- Unlike ROSPlan, whose defaults write into its package's test/pddl/turtlebot/. -->
  <arg name="data_path"         default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/plp_rosplan/')"/>
  <arg name="problem_path"      default="$(arg data_path)problem.pddl"/>
  <arg name="planner_command"   default="timeout 10 $(find rosplan_planning_system)/common/bin/popf DOMAIN PROBLEM"/>
  <arg name="planner_interface" default="popf_planner_interface"/>

  <include file="$(find plp_rosplan)/launch/includes/planner_interface.launch" pass_all_args="true"/>
</launch>
