<?xml version="1.0"?>
<package format="2">
  <name>rosplan_sensing_interface</name>
  <version>0.1.0</version>
  <description>ROSPlan's sensing interface (scripts/sensing_interface.py and its YAML configuration:
    topics and services as knowledge-base facts and functions), Python 3, for plp_rosplan; operations are
    evaluated by plp_rosplan's expression interpreter, never by eval.</description>
  <maintainer email="plp_rosplan@example.org">plp_rosplan developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>plp_rosplan</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
</package>
