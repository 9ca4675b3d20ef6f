<?xml version="1.0"?>
<!-- ROSPlan's rosplan_knowledge_base.launch (same arguments), starting plp_rosplan's knowledge base. -->
<launch>
  <arg name="domain_path"  default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"
       doc="PDDL domain file (.pddl) the knowledge base serves; default: the turtlebot test domain."/>
  <arg name="use_unknowns" default="false"
       doc="Accepted for ROSPlan compatibility; it has no effect, as in ROSPlan."/>
  <arg name="kb_rate"      default="100"
       doc="Hz (positive) at which timed initial literals are looked at under simulated time; on the wall clock they fire when due."/>

  <!-- beyond ROSPlan -->
  <arg name="respawn"      default="false"
       doc="true: with plp_rosplan's persist_path, roslaunch starts the knowledge base again after it died and it resumes its saved state; false: a dead knowledge base stays dead, as in ROSPlan."/>

  <include file="$(find plp_rosplan)/launch/knowledge_base.launch" pass_all_args="true"/>
</launch>
