<?xml version="1.0"?>
<launch>
  <arg name="node_name"         default="rosplan_problem_interface"/>
  <arg name="knowledge_base"    default="rosplan_knowledge_base"/>
  <arg name="domain_path"       default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"/>
  <!-- the generated problem goes to a data folder ($ROS_HOME/plp_rosplan/), never into the package -->
  <arg name="problem_path"      default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/plp_rosplan/problem.pddl')"/>
  <arg name="problem_topic"     default="problem_instance"/>
  <arg name="planning_language" default="PDDL"/>

  <node name="$(arg node_name)" pkg="plp_rosplan" type="problemInterface" respawn="false" output="screen">
    <param name="knowledge_base"    value="$(arg knowledge_base)"/>
    <param name="domain_path"       value="$(arg domain_path)"/>
    <param name="problem_path"      value="$(arg problem_path)"/>
    <param name="problem_topic"     value="$(arg problem_topic)"/>
    <param name="planning_language" value="$(arg planning_language)"/>
  </node>
</launch>
