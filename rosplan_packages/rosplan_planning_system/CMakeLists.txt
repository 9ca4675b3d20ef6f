cmake_minimum_required(VERSION 3.0.2)
project(rosplan_planning_system)

set(exported_components roscpp rospy actionlib std_msgs std_srvs diagnostic_msgs roslib
  rosplan_dispatch_msgs rosplan_knowledge_msgs)
find_package(catkin REQUIRED COMPONENTS ${exported_components})

# Users list this package in find_package and link ${catkin_LIBRARIES}: that brings the library and the
# packages its header includes, as with ROSPlan.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES rosplan_action_interface
  CATKIN_DEPENDS ${exported_components})

include_directories(include ${catkin_INCLUDE_DIRS})
add_library(rosplan_action_interface src/RPActionInterface.cpp)
add_dependencies(rosplan_action_interface ${catkin_EXPORTED_TARGETS})
target_link_libraries(rosplan_action_interface ${catkin_LIBRARIES})

# The workspace links to this folder: its real parent holds the shared CMake code.
get_filename_component(package_dir "${CMAKE_CURRENT_SOURCE_DIR}" REALPATH)
get_filename_component(compat_root "${package_dir}" DIRECTORY)
include("${compat_root}/cmake/rosplan_relays.cmake")
rosplan_relay(problemInterface plp_rosplan.planning.nodes.problem_interface "")
rosplan_relay(popf_planner_interface plp_rosplan.planning.nodes.planner_interface "")
rosplan_relay(pddl_simple_plan_parser plp_rosplan.planning.nodes.parsing_interface "\"simple\"")
rosplan_relay(pddl_esterel_plan_parser plp_rosplan.planning.nodes.parsing_interface "\"esterel\"")
rosplan_relay(pddl_simple_plan_dispatcher plp_rosplan.planning.nodes.plan_dispatcher "\"simple\"")
rosplan_relay(pddl_esterel_plan_dispatcher plp_rosplan.planning.nodes.plan_dispatcher "\"esterel\"")
rosplan_relay(simulatedAction plp_rosplan.planning.nodes.simulated_action_node "")

install(TARGETS rosplan_action_interface
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY common/bin DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/common USE_SOURCE_PERMISSIONS)
