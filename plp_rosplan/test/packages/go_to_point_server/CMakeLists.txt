cmake_minimum_required(VERSION 3.0.2)
project(go_to_point_server)

find_package(catkin REQUIRED COMPONENTS message_generation actionlib_msgs geometry_msgs)

add_action_files(FILES GoToPoint.action)
generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs)

catkin_package(CATKIN_DEPENDS message_runtime actionlib_msgs geometry_msgs)

install(PROGRAMS scripts/go_to_point.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
