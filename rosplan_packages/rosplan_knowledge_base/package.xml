<?xml version="1.0"?>
<package format="2">
  <name>rosplan_knowledge_base</name>
  <version>0.1.0</version>
  <description>ROSPlan's knowledge base package name, executable (knowledgeBase) and launch file, running
    plp_rosplan's knowledge base, so that ROSPlan launch files work unchanged.</description>
  <maintainer email="plp_rosplan@example.org">plp_rosplan developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>plp_rosplan</exec_depend>
  <exec_depend>rosplan_knowledge_msgs</exec_depend>
</package>
