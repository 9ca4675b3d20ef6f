<?xml version="1.0"?>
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
  <arg name="plan_dispatcher"         default="pddl_esterel_plan_dispatcher"
       doc="Dispatcher executable: pddl_esterel_plan_dispatcher (concurrent, takes an EsterelPlan) or pddl_simple_plan_dispatcher (one action after the other, a CompletePlan); pair it with the parser."/>
  <arg name="action_timeout_margin"   default="1.0"
       doc="With timeout_actions, seconds added to every deadline for message latency."/>
  <arg name="precondition_wait"       default="1.0"
       doc="Seconds to wait, while no action runs, for an action's false at-start conditions to hold before the dispatch fails."/>
  <arg name="action_deadline_factor"  default="0"
       doc="Positive: an action without final feedback (achieved or failed) after max(duration x this factor, duration + action_deadline_margin) seconds is reported ACTION_FAILED and ends the dispatch, whatever timeout_actions says (plp_rosplan's interfaced_planning_system.launch sets 3); 0: no such deadline, as in ROSPlan."/>
  <arg name="action_deadline_margin"  default="10"
       doc="With action_deadline_factor, the least seconds an action is given beyond its planned duration."/>

  <arg name="respawn"                 default="false"
       doc="true: roslaunch starts the node again respawn_delay seconds after it died (plp_rosplan's interfaced_planning_system.launch sets it); false: a dead node stays dead, as in ROSPlan."/>
  <arg name="respawn_delay"           default="1"
       doc="With respawn, seconds roslaunch waits before it starts a dead node again."/>

  <node name="$(arg node_name)" pkg="plp_rosplan" type="$(arg plan_dispatcher)" respawn="$(arg respawn)"
        respawn_delay="$(arg respawn_delay)" output="screen">
    <param name="knowledge_base"          value="$(arg knowledge_base)"/>
    <param name="plan_topic"              value="$(arg plan_topic)"/>
    <param name="action_dispatch_topic"   value="$(arg action_dispatch_topic)"/>
    <param name="action_feedback_topic"   value="$(arg action_feedback_topic)"/>
    <param name="display_edge_type"       value="$(arg display_edge_type)"/>
    <param name="timeout_actions"         value="$(arg timeout_actions)"/>
    <param name="action_timeout_fraction" value="$(arg action_timeout_fraction)"/>
    <param name="action_timeout_margin"   value="$(arg action_timeout_margin)"/>
    <param name="precondition_wait"       value="$(arg precondition_wait)"/>
    <param name="action_deadline_factor"  value="$(arg action_deadline_factor)"/>
    <param name="action_deadline_margin"  value="$(arg action_deadline_margin)"/>
  </node>
</launch>
