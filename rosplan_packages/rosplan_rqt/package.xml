<?xml version="1.0"?>
<package format="2">
  <name>rosplan_rqt</name>
  <version>0.1.0</version>
  <description>ROSPlan's rqt package name and its Esterel plan viewer executable (scripts/esterel_plan_viewer.py),
    which here starts plp_rosplan's mission dashboard, a read-only web page on 127.0.0.1, so that ROSPlan
    launch files that start the viewer run without rqt.</description>
  <maintainer email="plp_rosplan@example.org">plp_rosplan developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>plp_rosplan</exec_depend>
</package>
