<?xml version="1.0"?>
<!-- ROSPlan's problem interface include (same arguments), run by plp_rosplan. -->
<launch>
  <arg name="node_name"         default="rosplan_problem_interface"/>
  <arg name="knowledge_base"    default="rosplan_knowledge_base"/>
  <arg name="domain_path"       default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"/>
  <!-- Unlike ROSPlan, whose default writes into its package's test/pddl/turtlebot/. -->
  <arg name="problem_path"      default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/plp_rosplan/problem.pddl')"/>
  <arg name="problem_topic"     default="problem_instance"/>
  <arg name="planning_language" default="PDDL"/>

  <include file="$(find plp_rosplan)/launch/includes/problem_interface.launch" pass_all_args="true"/>
</launch>
