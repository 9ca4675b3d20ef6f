<?xml version="1.0"?>
<!-- ROSPlan's rosplan_knowledge_base.launch, plus problem_path and persist_path. -->
<launch>
  <arg name="domain_path" default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"
       doc="PDDL domain file (.pddl) the knowledge base serves; default: the turtlebot test domain."/>
  <arg name="problem_path" default=""
       doc="PDDL problem file whose objects, facts, goals and metric the knowledge base starts with; empty: it starts empty."/>
  <arg name="use_unknowns" default="false"
       doc="Accepted for ROSPlan compatibility; it has no effect, as in ROSPlan."/>
  <arg name="kb_rate" default="100"
       doc="Hz (positive) at which timed initial literals are looked at under simulated time; on the wall clock they fire when due."/>
  <arg name="persist_path" default=""
       doc="SQLite file keeping the knowledge base's state across restarts (each accepted change is committed before the answer; a saved state is resumed instead of loading problem_path); empty: memory only, as in ROSPlan."/>
  <arg name="persist_fsync" default="false"
       doc="true: fsync every commit of persist_path, so that the state also survives a power cut (slower updates)."/>
  <arg name="respawn" default="true"
       doc="true: with persist_path, roslaunch starts the knowledge base again respawn_delay seconds after it died, and it resumes its saved state (without persist_path it would come back with problem_path's initial state, so it is not started again); false: a dead knowledge base stays dead, as in ROSPlan."/>
  <arg name="respawn_delay" default="1"
       doc="With respawn, seconds roslaunch waits before it starts a dead knowledge base again."/>

  <node name="rosplan_knowledge_base" pkg="plp_rosplan" type="knowledge_base" output="screen"
        respawn="$(eval arg('respawn') and arg('persist_path') != '')" respawn_delay="$(arg respawn_delay)">
    <param name="domain_path" value="$(arg domain_path)"/>
    <param name="problem_path" value="$(arg problem_path)"/>
    <param name="use_unknowns" value="$(arg use_unknowns)"/>
    <param name="kb_rate" value="$(arg kb_rate)"/>
    <param name="persist_path" value="$(arg persist_path)"/>
    <param name="persist_fsync" value="$(arg persist_fsync)"/>
  </node>
</launch>
