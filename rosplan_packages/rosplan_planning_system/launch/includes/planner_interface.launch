<?xml version="1.0"?>
<!-- ROSPlan's planner interface include (same arguments), run by plp_rosplan; ~planner_timeout and the
     embedded planner are in $(find plp_rosplan)/launch/includes/planner_interface.launch. Unlike
     ROSPlan, a planning_server_params request or start_planning goal may name only "embedded", this
     planner_command or a common/bin wrapper: other commands are refused, unless that file's
     allow_request_planner_commands:=true runs them through the shell as ROSPlan does. -->
<launch>
  <arg name="node_name"         default="rosplan_planner_interface"
       doc="Name of the planner interface node."/>
  <arg name="use_problem_topic" default="true"
       doc="true: plan the last problem received on problem_topic (written to problem_path first); false: plan problem_path as it is."/>
  <arg name="problem_topic"     default="/rosplan_problem_interface/problem_instance"
       doc="Topic of the generated problem (std_msgs/String) planned with use_problem_topic; a relative name is under the node."/>
  <arg name="planner_topic"     default="planner_output"
       doc="Topic the plan is published on (std_msgs/String, POPF plan lines, latched); a relative name is under the node."/>
  <arg name="domain_path"       default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"
       doc="PDDL domain file the planner reads; default: the turtlebot test domain."/>
  <!-- Unlike ROSPlan, whose defaults write into its package's test/pddl/turtlebot/. -->
  <arg name="data_path"         default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/plp_rosplan/')"
       doc="Folder the planner writes plan.pddl to; default: $ROS_HOME/plp_rosplan/ (~/.ros/plp_rosplan/ when ROS_HOME is unset), not the package, which may be read-only."/>
  <arg name="problem_path"      default="$(arg data_path)problem.pddl"
       doc="PDDL problem file the planner reads, written first from problem_topic when use_problem_topic is true; default: problem.pddl in data_path."/>
  <arg name="planner_command"   default="timeout 10 $(find rosplan_planning_system)/common/bin/popf DOMAIN PROBLEM"
       doc="Shell command with DOMAIN and PROBLEM placeholders whose output is in POPF or FF format; the default, ROSPlan's, names this package's common/bin/popf, which the embedded planner answers within 10 s; embedded: the embedded planner."/>
  <arg name="planner_interface" default="popf_planner_interface"
       doc="Planner interface executable: popf_planner_interface (ROSPlan's name) or planner_interface, the same node."/>

  <!-- beyond ROSPlan -->
  <arg name="respawn"                 default="false"
       doc="true: roslaunch starts the node again respawn_delay seconds after it died (plp_rosplan's interfaced_planning_system.launch sets it); false: a dead node stays dead, as in ROSPlan."/>

  <include file="$(find plp_rosplan)/launch/includes/planner_interface.launch" pass_all_args="true"/>
</launch>
