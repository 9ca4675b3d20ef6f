<?xml version="1.0"?>
<package format="2">
  <name>rosplan_action_interface</name>
  <version>0.1.0</version>
  <description>ROSPlan's Python action interface (ActionInterfaceManager.py and its YAML configuration:
    PDDL actions as actionlib goals or service calls) for plp_rosplan, without eval of configuration
    strings, honouring ~knowledge_base and cancel_action.</description>
  <maintainer email="plp_rosplan@example.org">plp_rosplan developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>plp_rosplan</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>rospy</exec_depend>
</package>
