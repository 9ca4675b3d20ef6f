# PDDL actions as actionlib goals and service calls. Load into the node's private namespace:
#   <node pkg="rosplan_action_interface" type="ActionInterfaceManager.py" name="rosplan_action_interfaces">
#     <rosparam command="load" file="$(find rosplan_action_interface)/config/example_config.yaml"/>
#   </node>
actions:
  # (goto_waypoint ?v ?from ?to): drive with move_base to the pose stored under /rosplan_demo_waypoints/wp/<to>
  - name: goto_waypoint
    interface_type: actionlib
    default_actionlib_topic: move_base
    default_actionlib_msg_type: move_base_msgs/MoveBase
    default_actionlib_goal:
      target_pose.header.frame_id: map
      target_pose.pose.position.x: ($rosparam /rosplan_demo_waypoints/wp/($pddlparam to))[0]
      target_pose.pose.position.y: ($rosparam /rosplan_demo_waypoints/wp/($pddlparam to))[1]
      target_pose.pose.orientation.w: 1.0

  # (clear_costmap): a service call; success when the service answers
  - name: clear_costmap
    interface_type: service
    default_service: /move_base/clear_costmaps
    default_service_type: std_srvs/Empty
