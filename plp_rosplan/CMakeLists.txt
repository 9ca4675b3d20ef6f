cmake_minimum_required(VERSION 3.0.2)
project(plp_rosplan)

find_package(catkin REQUIRED COMPONENTS
  message_generation std_msgs std_srvs diagnostic_msgs geometry_msgs actionlib_msgs
  rosplan_knowledge_msgs rosplan_dispatch_msgs)

catkin_python_setup()

# Every .msg/.srv in msg/ and srv/ is generated; adding a file needs no edit here.
file(GLOB PLP_MSGS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg ${CMAKE_CURRENT_SOURCE_DIR}/msg/*.msg)
file(GLOB PLP_SRVS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/srv ${CMAKE_CURRENT_SOURCE_DIR}/srv/*.srv)
file(GLOB PLP_ACTIONS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/action ${CMAKE_CURRENT_SOURCE_DIR}/action/*.action)
if(PLP_MSGS)
  add_message_files(FILES ${PLP_MSGS})
endif()
if(PLP_SRVS)
  add_service_files(FILES ${PLP_SRVS})
endif()
if(PLP_ACTIONS)
  add_action_files(FILES ${PLP_ACTIONS})
endif()
if(PLP_MSGS OR PLP_SRVS OR PLP_ACTIONS)
  generate_messages(DEPENDENCIES std_msgs diagnostic_msgs geometry_msgs actionlib_msgs
    rosplan_knowledge_msgs rosplan_dispatch_msgs)
endif()

catkin_package(CATKIN_DEPENDS message_runtime rospy std_msgs std_srvs diagnostic_msgs
  geometry_msgs actionlib_msgs rosplan_knowledge_msgs rosplan_dispatch_msgs)

# Plain install, not catkin_install_python: its devel-space relays would pin /usr/bin/python3, which
# lacks the virtualenv's packages, and would make every script name ambiguous for rosrun. From the
# devel space, rosrun and roslaunch run scripts/ directly ("#!/usr/bin/env python3" = the venv's).
file(GLOB PLP_SCRIPTS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/*)
if(PLP_SCRIPTS)
  install(PROGRAMS ${PLP_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
install(DIRECTORY launch plps plps_fleet DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION} OPTIONAL)
