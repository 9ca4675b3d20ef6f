<?xml version="1.0"?>
<!-- ROSPlan's parsing interface include (same arguments), run by plp_rosplan. -->
<launch>
  <arg name="node_name"      default="rosplan_parsing_interface"
       doc="Name of the parsing interface node."/>
  <arg name="knowledge_base" default="rosplan_knowledge_base"
       doc="Node name of the knowledge base whose services are called."/>
  <arg name="epsilon_time"   default="0.01"
       doc="Seconds an Esterel plan graph's edge ends before a timed initial literal that threatens its condition (pddl_esterel_plan_parser only)."/>
  <arg name="planner_topic"  default="/rosplan_planner_interface/planner_output"
       doc="Topic of the planner output (std_msgs/String, POPF plan lines) that is parsed; a relative name is under the node."/>
  <arg name="plan_topic"     default="complete_plan"
       doc="Topic the parsed plan is published on (latched); a relative name is under the node."/>

  <!-- beyond ROSPlan -->
  <arg name="respawn"                 default="false"
       doc="true: roslaunch starts the node again respawn_delay seconds after it died (plp_rosplan's interfaced_planning_system.launch sets it); false: a dead node stays dead, as in ROSPlan."/>

  <include file="$(find plp_rosplan)/launch/includes/parsing_interface.launch" pass_all_args="true"/>
</launch>
