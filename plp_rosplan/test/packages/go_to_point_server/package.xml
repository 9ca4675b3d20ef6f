<?xml version="1.0"?>
<package format="2">
  <name>go_to_point_server</name>
  <version>0.1.0</version>
  <description>
    A go-to-point action server in the style of a robotics course project: it knows nothing of
    planning. The plp_rosplan tests integrate it with PLP and glue files only.
  </description>
  <maintainer email="plp_rosplan@example.org">plp_rosplan</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>actionlib_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
</package>
