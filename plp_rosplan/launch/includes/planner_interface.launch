<?xml version="1.0"?>
<launch>
  <arg name="node_name"         default="rosplan_planner_interface"
       doc="Name of the planner interface node."/>
  <arg name="use_problem_topic" default="true"
       doc="true: plan the last problem received on problem_topic (written to problem_path first); false: plan problem_path as it is."/>
  <arg name="problem_topic"     default="/rosplan_problem_interface/problem_instance"
       doc="Topic of the generated problem (std_msgs/String) planned with use_problem_topic; a relative name is under the node."/>
  <arg name="planner_topic"     default="planner_output"
       doc="Topic the plan is published on (std_msgs/String, POPF plan lines, latched); a relative name is under the node."/>
  <arg name="domain_path"       default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"
       doc="PDDL domain file the planner reads; default: the turtlebot test domain."/>
  <arg name="data_path"         default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/plp_rosplan/')"
       doc="Folder the planner writes plan.pddl to; default: $ROS_HOME/plp_rosplan/ (~/.ros/plp_rosplan/ when ROS_HOME is unset), not the package, which may be read-only."/>
  <arg name="problem_path"      default="$(arg data_path)problem.pddl"
       doc="PDDL problem file the planner reads, written first from problem_topic when use_problem_topic is true; default: problem.pddl in data_path."/>
  <arg name="planner_command"   default="embedded"
       doc="embedded (or empty): the embedded planner, no binary needed; else a shell command with DOMAIN and PROBLEM placeholders whose output is in POPF or FF format (ROSPlan's common/bin/popf and ff commands are planned by the embedded planner too)."/>
  <arg name="planner_interface" default="popf_planner_interface"
       doc="Planner interface executable: popf_planner_interface (ROSPlan's name) or planner_interface, the same node."/>
  <arg name="planner_timeout"   default="60"
       doc="Seconds a planner run may take; a longer one is stopped and reported as a timeout."/>
  <arg name="allow_request_planner_commands" default="false"
       doc="false: a planning_server_params request or start_planning goal may name only embedded, this planner_command or a common/bin wrapper, other commands are refused; true: any command runs through the shell as in ROSPlan (whoever can call the service runs programs as this node's user)."/>

  <arg name="respawn"                 default="false"
       doc="true: roslaunch starts the node again respawn_delay seconds after it died (plp_rosplan's interfaced_planning_system.launch sets it); false: a dead node stays dead, as in ROSPlan."/>
  <arg name="respawn_delay"           default="1"
       doc="With respawn, seconds roslaunch waits before it starts a dead node again."/>

  <node name="$(arg node_name)" pkg="plp_rosplan" type="$(arg planner_interface)" respawn="$(arg respawn)"
        respawn_delay="$(arg respawn_delay)" output="screen">
    <param name="use_problem_topic" value="$(arg use_problem_topic)"/>
    <param name="problem_topic"     value="$(arg problem_topic)"/>
    <param name="planner_topic"     value="$(arg planner_topic)"/>
    <param name="domain_path"       value="$(arg domain_path)"/>
    <param name="problem_path"      value="$(arg problem_path)"/>
    <param name="data_path"         value="$(arg data_path)"/>
    <param name="planner_command"   value="$(arg planner_command)"/>
    <param name="planner_timeout"   value="$(arg planner_timeout)"/>
    <param name="allow_request_planner_commands" value="$(arg allow_request_planner_commands)"/>
  </node>
</launch>
