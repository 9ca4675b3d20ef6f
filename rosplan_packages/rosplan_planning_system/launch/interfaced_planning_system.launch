<?xml version="1.0"?>
<!-- ROSPlan's interfaced planning system (same path and arguments), run by plp_rosplan. The default
     planner_command is ROSPlan's; the planner interface recognises this package's common/bin/popf and
     plans with the embedded planner. plp_rosplan's own arguments (planner_timeout, supervise,
     persist_path, ...) are those of $(find plp_rosplan)/launch/interfaced_planning_system.launch.
     Unlike ROSPlan, a planning_server_params request may name only "embedded", this planner_command
     or a common/bin wrapper; that file's allow_request_planner_commands:=true runs any request's
     command through the shell, as ROSPlan does. -->
<launch>
  <arg name="domain_path"            default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"/>
  <arg name="problem_path"           default=""/>
  <!-- Unlike ROSPlan, whose defaults write into its package's test/pddl/turtlebot/. -->
  <arg name="data_path"              default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/plp_rosplan/')"/>
  <arg name="autom_gen_problem_path" default="$(arg data_path)problem.pddl"/>
  <arg name="use_problem_topic"      default="true"/>
  <arg name="planner_command"        default="timeout 10 $(find rosplan_planning_system)/common/bin/popf DOMAIN PROBLEM"/>
  <arg name="planner_interface"      default="popf_planner_interface"/>

  <include file="$(find plp_rosplan)/launch/interfaced_planning_system.launch" pass_all_args="true"/>
</launch>
