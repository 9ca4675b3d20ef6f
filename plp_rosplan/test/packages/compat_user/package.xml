<?xml version="1.0"?>
<package format="2">
  <name>compat_user</name>
  <version>0.0.1</version>
  <description>Action interfaces written the way ROSPlan users write them, built against
    rosplan_planning_system by the compat rostests.</description>
  <maintainer email="plp_rosplan@example.org">plp_rosplan developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>rosplan_dispatch_msgs</depend>
  <depend>rosplan_knowledge_msgs</depend>
  <depend>rosplan_planning_system</depend>
</package>
