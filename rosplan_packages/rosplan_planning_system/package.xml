<?xml version="1.0"?>
<package format="2">
  <name>rosplan_planning_system</name>
  <version>0.1.0</version>
  <description>ROSPlan's planning-system package name for plp_rosplan: ROSPlan's launch files and
    executable names starting plp_rosplan's nodes, the C++ action-interface base class
    KCL_rosplan::RPActionInterface (library rosplan_action_interface), and common/bin/popf, Metric-FF
    and ff planned by plp_rosplan's embedded planner.</description>
  <maintainer email="plp_rosplan@example.org">plp_rosplan developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>actionlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>roslib</depend>
  <depend>rosplan_dispatch_msgs</depend>
  <depend>rosplan_knowledge_msgs</depend>
  <exec_depend>plp_rosplan</exec_depend>
  <exec_depend>rosplan_knowledge_base</exec_depend>
</package>
