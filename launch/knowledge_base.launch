<?xml version="1.0"?>
<!-- ROSPlan's rosplan_knowledge_base.launch, plus problem_path and persist_path. -->
<launch>
  <arg name="domain_path" default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"/>
  <arg name="problem_path" default=""/>
  <arg name="use_unknowns" default="false"/>
  <arg name="kb_rate" default="100"/>
  <!-- SQLite file keeping the KB state across restarts; empty = memory only (ROSPlan's behaviour). -->
  <arg name="persist_path" default=""/>
  <!-- true: fsync every commit, so it also survives a power cut (slower updates). -->
  <arg name="persist_fsync" default="false"/>

  <node name="rosplan_knowledge_base" pkg="plp_rosplan" type="knowledge_base" output="screen">
    <param name="domain_path" value="$(arg domain_path)"/>
    <param name="problem_path" value="$(arg problem_path)"/>
    <param name="use_unknowns" value="$(arg use_unknowns)"/>
    <param name="kb_rate" value="$(arg kb_rate)"/>
    <param name="persist_path" value="$(arg persist_path)"/>
    <param name="persist_fsync" value="$(arg persist_fsync)"/>
  </node>
</launch>
