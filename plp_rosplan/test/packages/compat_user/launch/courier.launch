<?xml version="1.0"?>
<!-- The courier's planning system and C++ action interfaces, as a ROSPlan project writes it. -->
<launch>
  <arg name="problem_path" default="$(find compat_user)/pddl/problem.pddl"/>

  <include file="$(find rosplan_planning_system)/launch/interfaced_planning_system.launch">
    <arg name="domain_path"            value="$(find compat_user)/pddl/domain.pddl"/>
    <arg name="problem_path"           value="$(arg problem_path)"/>
    <arg name="autom_gen_problem_path" value="$(find rosplan_planning_system)/common/problem.pddl"/>
    <arg name="data_path"              value="$(find rosplan_planning_system)/common/"/>
    <arg name="planner_command"        value="timeout 3 $(find rosplan_planning_system)/common/bin/popf -n DOMAIN PROBLEM"/>
  </include>

  <node name="rosplan_interface_goto_waypoint" pkg="compat_user" type="rp_goto_waypoint" respawn="false" output="screen">
    <param name="knowledge_base"        value="rosplan_knowledge_base"/>
    <param name="pddl_action_name"      value="goto_waypoint"/>
    <param name="action_dispatch_topic" value="/rosplan_plan_dispatcher/action_dispatch"/>
    <param name="action_feedback_topic" value="/rosplan_plan_dispatcher/action_feedback"/>
  </node>

  <node name="rosplan_interface_pick_parcel" pkg="compat_user" type="rp_pick_parcel" respawn="false" output="screen">
    <param name="knowledge_base"        value="rosplan_knowledge_base"/>
    <param name="pddl_action_name"      value="pick_parcel"/>
    <param name="action_dispatch_topic" value="/rosplan_plan_dispatcher/action_dispatch"/>
    <param name="action_feedback_topic" value="/rosplan_plan_dispatcher/action_feedback"/>
  </node>
</launch>
