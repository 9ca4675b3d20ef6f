<?xml version="1.0"?>
<package format="2">
  <name>plp_rosplan</name>
  <version>0.1.0</version>
  <description>Plug'n'play task planning for ROS 1: Performance Level Profiles (PLPs) compiled to PDDL,
    generated dispatcher nodes, and a rospy reimplementation of ROSPlan (knowledge base, problem,
    planner, parsing and dispatch interfaces) with the same names and messages.</description>
  <maintainer email="plp_rosplan@example.org">plp_rosplan developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>rosplan_knowledge_msgs</depend>
  <depend>rosplan_dispatch_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <test_depend>rostest</test_depend>
</package>
