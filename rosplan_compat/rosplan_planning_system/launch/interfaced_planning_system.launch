<?xml version="1.0"?>
<!-- ROSPlan's interfaced planning system (same path and arguments), run by plp_rosplan. The default
     planner_command is ROSPlan's; the planner interface recognises this package's common/bin/popf and
     plans with the embedded planner. plp_rosplan's own arguments (planner_timeout, supervise,
     persist_path, ...) are those of $(find plp_rosplan)/launch/interfaced_planning_system.launch. -->
<launch>
  <arg name="domain_path"            default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"/>
  <arg name="problem_path"           default=""/>
  <arg name="autom_gen_problem_path" default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/problem.pddl"/>
  <arg name="data_path"              default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/"/>
  <arg name="use_problem_topic"      default="true"/>
  <arg name="planner_command"        default="timeout 10 $(find rosplan_planning_system)/common/bin/popf DOMAIN PROBLEM"/>
  <arg name="planner_interface"      default="popf_planner_interface"/>
  <!-- beyond ROSPlan: a request's planner_command other than "embedded", planner_command above or a
       common/bin wrapper is refused unless this is true (then it runs through the shell, as in ROSPlan) -->
  <arg name="allow_request_planner_commands" default="false"/>

  <include file="$(find plp_rosplan)/launch/interfaced_planning_system.launch" pass_all_args="true"/>
</launch>
