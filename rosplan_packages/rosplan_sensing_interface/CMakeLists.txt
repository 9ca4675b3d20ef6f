cmake_minimum_required(VERSION 3.0.2)
project(rosplan_sensing_interface)

find_package(catkin REQUIRED)
catkin_package()

install(PROGRAMS scripts/sensing_interface.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
