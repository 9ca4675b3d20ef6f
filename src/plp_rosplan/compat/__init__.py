"""What lets a ROSPlan project run unchanged: planner command lines, the Python action interface and the
sensing interface of ROSPlan, on plp_rosplan's nodes (the catkin packages are in rosplan_compat/)."""
