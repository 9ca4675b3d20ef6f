<?xml version="1.0"?>
<package format="2">
  <name>rosplan_dispatch_msgs</name>
  <version>0.1.0</version>
  <description>ROSPlan plan and dispatch messages, services and actions, field for field as ROSPlan
    HEAD c8de66a (identical md5 sums), shipped with plp_rosplan.</description>
  <maintainer email="plp_rosplan@example.org">plp_rosplan developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
