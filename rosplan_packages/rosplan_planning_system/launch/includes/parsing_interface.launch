<?xml version="1.0"?>
<!-- ROSPlan's parsing interface include (same arguments), run by plp_rosplan. -->
<launch>
  <arg name="node_name"      default="rosplan_parsing_interface"/>
  <arg name="knowledge_base" default="rosplan_knowledge_base"/>
  <arg name="epsilon_time"   default="0.01"/>
  <arg name="planner_topic"  default="/rosplan_planner_interface/planner_output"/>
  <arg name="plan_topic"     default="complete_plan"/>

  <include file="$(find plp_rosplan)/launch/includes/parsing_interface.launch" pass_all_args="true"/>
</launch>
