<?xml version="1.0"?>
<!-- ROSPlan's sensing example launch file (same argument); pass your own configuration with config. -->
<launch>
  <arg name="main_rate" default="10"
       doc="Hz at which changed sensed values are sent to the knowledge base (one update_array each period)."/>
  <arg name="config"    default="$(find rosplan_sensing_interface)/launch/example.yaml"
       doc="YAML configuration (topics, services, functions) loaded into the node; default: ROSPlan's example."/>

  <node name="rosplan_sensing_interface" pkg="rosplan_sensing_interface" type="sensing_interface.py"
        respawn="false" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param name="main_rate" value="$(arg main_rate)"/>
  </node>
</launch>
