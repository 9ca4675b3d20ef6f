cmake_minimum_required(VERSION 2.8.3)
project(compat_user)

add_compile_options(-std=c++11)

find_package(catkin REQUIRED COMPONENTS
  roscpp
  std_msgs
  rosplan_dispatch_msgs
  rosplan_knowledge_msgs
  rosplan_planning_system
)

catkin_package(
  INCLUDE_DIRS include
  CATKIN_DEPENDS roscpp std_msgs rosplan_dispatch_msgs rosplan_knowledge_msgs rosplan_planning_system
)

include_directories(include ${catkin_INCLUDE_DIRS})

add_executable(rp_goto_waypoint src/RPGotoWaypoint.cpp)
add_dependencies(rp_goto_waypoint ${catkin_EXPORTED_TARGETS})
target_link_libraries(rp_goto_waypoint ${catkin_LIBRARIES})

add_executable(rp_pick_parcel src/RPPickParcel.cpp)
add_dependencies(rp_pick_parcel ${catkin_EXPORTED_TARGETS})
target_link_libraries(rp_pick_parcel ${catkin_LIBRARIES})
