<?xml version="1.0"?>
<!-- ROSPlan's simulated action include (same arguments), run by plp_rosplan's simulatedAction. -->
<launch>
  <arg name="pddl_action_name"/>
  <arg name="action_duration"        default="0.0"/>
  <arg name="action_duration_stddev" default="0.0"/>
  <arg name="action_probability"     default="1.0"/>
  <arg name="knowledge_base"         default="rosplan_knowledge_base"/>
  <arg name="action_dispatch_topic"  default="/rosplan_plan_dispatcher/action_dispatch"/>
  <arg name="action_feedback_topic"  default="/rosplan_plan_dispatcher/action_feedback"/>

  <include file="$(find plp_rosplan)/launch/simulated_action.launch" pass_all_args="true"/>
</launch>
