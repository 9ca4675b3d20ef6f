<?xml version="1.0"?>
<!-- ROSPlan's simulated action interface, at ROSPlan's path of this include (the one file of this
     name in the package, so that `roslaunch plp_rosplan simulated_action.launch` finds it). The node
     is named rosplan_interface_<action> with '-' turned into '_' (ROS names cannot contain '-';
     ROSPlan's launch file fails on such actions). -->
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
  <!-- beyond ROSPlan -->
  <arg name="seed"                   default=""
       doc="Integer seed that makes the simulated durations and outcomes repeatable; empty: random."/>

  <node name="$(eval 'rosplan_interface_' + arg('pddl_action_name').replace('-', '_'))" pkg="plp_rosplan"
        type="simulatedAction" respawn="false" output="screen">
    <param name="pddl_action_name"       value="$(arg pddl_action_name)"/>
    <param name="action_duration"        value="$(arg action_duration)"/>
    <param name="action_duration_stddev" value="$(arg action_duration_stddev)"/>
    <param name="action_probability"     value="$(arg action_probability)"/>
    <param name="knowledge_base"         value="$(arg knowledge_base)"/>
    <param name="action_dispatch_topic"  value="$(arg action_dispatch_topic)"/>
    <param name="action_feedback_topic"  value="$(arg action_feedback_topic)"/>
    <param if="$(eval arg('seed') != '')" name="seed" value="$(arg seed)"/>
  </node>
</launch>
