# ROSPlan's executable names for plp_rosplan's nodes. The relays are written into the devel space (and
# installed) instead of being kept as files here: this folder lies inside plp_rosplan's package folder,
# where rosrun and roslaunch would then find each name twice, since plp_rosplan has scripts of the same
# names. "#!/usr/bin/env python3" runs the interpreter of the caller's environment (the virtualenv).
function(rosplan_relay name module call_arguments)
  set(staging "${CMAKE_CURRENT_BINARY_DIR}/relays/${name}")
  file(WRITE "${staging}"
    "#!/usr/bin/env python3\n\"\"\"ROSPlan's ${name}, run by plp_rosplan.\"\"\"\n\nfrom ${module} import main\n\nmain(${call_arguments})\n")
  file(COPY "${staging}" DESTINATION "${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}"
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  install(PROGRAMS "${staging}" DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()
