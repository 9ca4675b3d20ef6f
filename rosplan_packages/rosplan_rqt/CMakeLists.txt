cmake_minimum_required(VERSION 3.0.2)
project(rosplan_rqt)

find_package(catkin REQUIRED)
catkin_package()

install(PROGRAMS scripts/esterel_plan_viewer.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
