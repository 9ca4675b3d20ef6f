<?xml version="1.0"?>
<!-- ROSPlan's simulated action include (same arguments), run by plp_rosplan's simulatedAction. -->
<launch>
  <arg name="pddl_action_name"
       doc="PDDL operator this interface executes (required); its node is rosplan_interface_NAME, with - turned into _."/>
  <arg name="action_duration"        default="0.0"
       doc="Seconds each action takes (0: it ends at once; negative: its planned duration, from the dispatch)."/>
  <arg name="action_duration_stddev" default="0.0"
       doc="Standard deviation in seconds of a normally drawn duration, clipped at 0 (0: the duration is fixed)."/>
  <arg name="action_probability"     default="1.0"
       doc="Probability from 0 to 1 that an action succeeds; a failure rolls its at-start effects back and answers ACTION_FAILED."/>
  <arg name="knowledge_base"         default="rosplan_knowledge_base"
       doc="Node name of the knowledge base whose services are called."/>
  <arg name="action_dispatch_topic"  default="/rosplan_plan_dispatcher/action_dispatch"
       doc="Topic of the plan dispatcher's actions (ActionDispatch) this interface answers; a relative name is under the node."/>
  <arg name="action_feedback_topic"  default="/rosplan_plan_dispatcher/action_feedback"
       doc="Topic the feedback (ActionFeedback) is sent on; a relative name is under the node."/>

  <include file="$(find plp_rosplan)/launch/includes/simulated_action.launch" pass_all_args="true"/>
</launch>
