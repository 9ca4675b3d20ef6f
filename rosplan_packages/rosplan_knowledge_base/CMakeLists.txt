cmake_minimum_required(VERSION 3.0.2)
project(rosplan_knowledge_base)

find_package(catkin REQUIRED)
catkin_package()

# The workspace links to this folder: its real parent holds the shared CMake code.
get_filename_component(package_dir "${CMAKE_CURRENT_SOURCE_DIR}" REALPATH)
get_filename_component(compat_root "${package_dir}" DIRECTORY)
include("${compat_root}/cmake/rosplan_relays.cmake")
rosplan_relay(knowledgeBase plp_rosplan.kb.kb_node "")

install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
