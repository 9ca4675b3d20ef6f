actions:
    # drive with move_base to the waypoint's coordinates, kept on the parameter server
    - name: goto_waypoint
      interface_type: actionlib
      default_actionlib_topic: /compat_test/move_base
      default_actionlib_msg_type: move_base_msgs/MoveBase
      default_actionlib_goal:
          target_pose.header.frame_id: map
          target_pose.pose.position.x: ($rosparam /compat_test/waypoints/($pddlparam to))[0]
          target_pose.pose.position.y: ($rosparam /compat_test/waypoints/($pddlparam to))[1]
          target_pose.pose.orientation.w: 1

    # the gripper is a Trigger service; it must answer success
    - name: pick_parcel
      interface_type: service
      default_service: /compat_test/pick
      default_service_type: std_srvs/Trigger
      default_service_response:
          success: true
      pddl_parameters: [p]
      parameter_values:
          - values: [letter]
            service: /compat_test/pick_gently

    # kept from the example this file was copied from: the courier's domain has no such action, and the
    # interface runs on without it, as ROSPlan's does
    - name: clear_costmap
      interface_type: service
      default_service: /move_base/clear_costmaps
      default_service_type: std_srvs/Empty
