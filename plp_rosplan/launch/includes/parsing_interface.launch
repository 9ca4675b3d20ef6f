<?xml version="1.0"?>
<launch>
  <arg name="node_name"         default="rosplan_parsing_interface"
       doc="Name of the parsing interface node."/>
  <arg name="knowledge_base"    default="rosplan_knowledge_base"
       doc="Node name of the knowledge base whose services are called."/>
  <arg name="epsilon_time"      default="0.01"
       doc="Seconds an Esterel plan graph's edge ends before a timed initial literal that threatens its condition (pddl_esterel_plan_parser only)."/>
  <arg name="planner_topic"     default="/rosplan_planner_interface/planner_output"
       doc="Topic of the planner output (std_msgs/String, POPF plan lines) that is parsed; a relative name is under the node."/>
  <arg name="plan_topic"        default="complete_plan"
       doc="Topic the parsed plan is published on (latched); a relative name is under the node."/>
  <arg name="parsing_interface" default="pddl_esterel_plan_parser"
       doc="Parser executable: pddl_esterel_plan_parser (publishes an EsterelPlan) or pddl_simple_plan_parser (a CompletePlan); the dispatcher must take the same kind."/>

  <arg name="respawn"                 default="false"
       doc="true: roslaunch starts the node again respawn_delay seconds after it died (plp_rosplan's interfaced_planning_system.launch sets it); false: a dead node stays dead, as in ROSPlan."/>
  <arg name="respawn_delay"           default="1"
       doc="With respawn, seconds roslaunch waits before it starts a dead node again."/>

  <node name="$(arg node_name)" pkg="plp_rosplan" type="$(arg parsing_interface)" respawn="$(arg respawn)"
        respawn_delay="$(arg respawn_delay)" output="screen">
    <param name="knowledge_base" value="$(arg knowledge_base)"/>
    <param name="epsilon_time"   value="$(arg epsilon_time)"/>
    <param name="planner_topic"  value="$(arg planner_topic)"/>
    <param name="plan_topic"     value="$(arg plan_topic)"/>
  </node>
</launch>
