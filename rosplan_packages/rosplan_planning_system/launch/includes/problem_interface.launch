<?xml version="1.0"?>
<!-- ROSPlan's problem interface include (same arguments), run by plp_rosplan. -->
<launch>
  <arg name="node_name"         default="rosplan_problem_interface"
       doc="Name of the problem interface node."/>
  <arg name="knowledge_base"    default="rosplan_knowledge_base"
       doc="Node name of the knowledge base whose services are called."/>
  <arg name="domain_path"       default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"
       doc="PDDL domain file, passed on as ~domain_path as in ROSPlan (the problem interface takes the domain from the knowledge base)."/>
  <!-- Unlike ROSPlan, whose default writes into its package's test/pddl/turtlebot/. -->
  <arg name="problem_path"      default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/plp_rosplan/problem.pddl')"
       doc="File (.pddl) the generated problem is written to; default: $ROS_HOME/plp_rosplan/problem.pddl (~/.ros/plp_rosplan/ when ROS_HOME is unset), not the package, which may be read-only."/>
  <arg name="problem_topic"     default="problem_instance"
       doc="Topic the generated problem is published on (std_msgs/String, latched); a relative name is under the node."/>
  <arg name="planning_language" default="PDDL"
       doc="Language of the generated problem: PDDL (or empty); others are refused."/>

  <!-- beyond ROSPlan -->
  <arg name="respawn"                 default="false"
       doc="true: roslaunch starts the node again respawn_delay seconds after it died (plp_rosplan's interfaced_planning_system.launch sets it); false: a dead node stays dead, as in ROSPlan."/>

  <include file="$(find plp_rosplan)/launch/includes/problem_interface.launch" pass_all_args="true"/>
</launch>
