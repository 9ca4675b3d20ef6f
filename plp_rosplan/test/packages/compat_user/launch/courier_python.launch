<?xml version="1.0"?>
<!-- The courier with ROSPlan's Python action interface and sensing interface, as a project writes it. -->
<launch>
  <include file="$(find rosplan_planning_system)/launch/interfaced_planning_system.launch">
    <arg name="domain_path"            value="$(find compat_user)/pddl/domain.pddl"/>
    <arg name="problem_path"           value="$(find compat_user)/pddl/problem_door_sensed.pddl"/>
    <arg name="autom_gen_problem_path" value="$(find rosplan_planning_system)/common/problem.pddl"/>
    <arg name="data_path"              value="$(find rosplan_planning_system)/common/"/>
    <arg name="planner_command"        value="timeout 3 $(find rosplan_planning_system)/common/bin/popf -n DOMAIN PROBLEM"/>
  </include>

  <rosparam param="/compat_test/waypoints">
    wp0: [0.0, 0.0]
    wp1: [4.5, 1.0]
    wp2: [-2.0, 3.5]
  </rosparam>

  <node name="rosplan_action_interfaces" pkg="rosplan_action_interface" type="ActionInterfaceManager.py" respawn="false" output="screen">
    <rosparam command="load" file="$(find compat_user)/config/action_interfaces.yaml"/>
    <param name="knowledge_base"        value="rosplan_knowledge_base"/>
    <param name="action_dispatch_topic" value="/rosplan_plan_dispatcher/action_dispatch"/>
    <param name="action_feedback_topic" value="/rosplan_plan_dispatcher/action_feedback"/>
  </node>

  <node name="rosplan_sensing_interface" pkg="rosplan_sensing_interface" type="sensing_interface.py" respawn="false" output="screen">
    <rosparam command="load" file="$(find compat_user)/config/sensing.yaml"/>
    <param name="main_rate" value="10"/>
  </node>
</launch>
