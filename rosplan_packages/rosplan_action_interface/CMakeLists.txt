cmake_minimum_required(VERSION 3.0.2)
project(rosplan_action_interface)

find_package(catkin REQUIRED)
catkin_package()

install(PROGRAMS scripts/ActionInterfaceManager.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
