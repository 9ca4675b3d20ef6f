<?xml version="1.0"?>
<!-- ROSPlan's dispatch interface include (same arguments), run by plp_rosplan. -->
<launch>
  <arg name="node_name"               default="rosplan_plan_dispatcher"
       doc="Name of the plan dispatcher node."/>
  <arg name="knowledge_base"          default="rosplan_knowledge_base"
       doc="Node name of the knowledge base whose services are called."/>
  <arg name="plan_topic"              default="/rosplan_parsing_interface/complete_plan"
       doc="Topic of the parsed plan that is dispatched (EsterelPlan or CompletePlan, as plan_dispatcher takes); a relative name is under the node."/>
  <arg name="action_dispatch_topic"   default="action_dispatch"
       doc="Topic the actions are sent on (ActionDispatch, latched); a relative name is under the node."/>
  <arg name="action_feedback_topic"   default="action_feedback"
       doc="Topic of the action interfaces' feedback (ActionFeedback); a relative name is under the node."/>
  <arg name="display_edge_type"       default="false"
       doc="true: the plan graph (DOT on ~plan_graph) colours edges by type (condition green, start-end red, interference blue); false: active edges red, the others black."/>
  <arg name="timeout_actions"         default="false"
       doc="true: an action outside its time window or past its planned duration fails the dispatch; false: no deadlines."/>
  <arg name="action_timeout_fraction" default="0"
       doc="With timeout_actions, widen every time window and deadline by this fraction of itself (0: none; 0.5: half as long again)."/>

  <!-- beyond ROSPlan -->
  <arg name="respawn"                 default="false"
       doc="true: roslaunch starts the node again respawn_delay seconds after it died (plp_rosplan's interfaced_planning_system.launch sets it); false: a dead node stays dead, as in ROSPlan."/>

  <include file="$(find plp_rosplan)/launch/includes/dispatch_interface.launch" pass_all_args="true"/>
</launch>
