<?xml version="1.0"?>
<!-- ROSPlan's rosplan_knowledge_base.launch (same arguments), starting plp_rosplan's knowledge base. -->
<launch>
  <arg name="domain_path"  default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"/>
  <arg name="use_unknowns" default="false"/>
  <arg name="kb_rate"      default="100"/>

  <include file="$(find plp_rosplan)/launch/knowledge_base.launch" pass_all_args="true"/>
</launch>
