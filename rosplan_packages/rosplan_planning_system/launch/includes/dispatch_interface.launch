<?xml version="1.0"?>
<!-- ROSPlan's dispatch interface include (same arguments), run by plp_rosplan. -->
<launch>
  <arg name="node_name"               default="rosplan_plan_dispatcher"/>
  <arg name="knowledge_base"          default="rosplan_knowledge_base"/>
  <arg name="plan_topic"              default="/rosplan_parsing_interface/complete_plan"/>
  <arg name="action_dispatch_topic"   default="action_dispatch"/>
  <arg name="action_feedback_topic"   default="action_feedback"/>
  <arg name="display_edge_type"       default="false"/>
  <arg name="timeout_actions"         default="false"/>
  <arg name="action_timeout_fraction" default="0"/>

  <include file="$(find plp_rosplan)/launch/includes/dispatch_interface.launch" pass_all_args="true"/>
</launch>
