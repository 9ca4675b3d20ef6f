<?xml version="1.0"?>
<!-- `plp run` as a launch file: roslaunch plp_rosplan plp_run.launch plp_dir:=DIR problem:=FILE
     compiles the PLP library, generates its dispatchers, starts the knowledge base, the planning
     system with the plan supervisor, the dispatchers and the monitor, reaches the problem's goal with
     your modules (started by you, e.g. by a launch file that includes this one), prints the
     story and writes it to out, then ends the launch. roslaunch's exit status does not tell the
     outcome: summary.txt in out ends with "plp run: goal achieved" or why not, and the node's exit
     status (0 achieved, 1 the supervisor gave up, 2 bad input, 3 system not up, 4 timeout) is in
     roslaunch's "process has died" line. roslaunch's ros-args listing shows the empty defaults (timeout,
     options) as required; they are not. Paths must be absolute ($(find my_pkg)/plps): a node that
     roslaunch starts runs in ROS_HOME. -->
<launch>
  <arg name="plp_dir" doc="the folder of your PLP and glue files (absolute)"/>
  <arg name="problem" doc="your PDDL problem: objects, initial state and goal (absolute)"/>
  <arg name="out" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/plp_rosplan/run')"
       doc="where the run writes the compiled PDDL, the dispatchers, the knowledge base's saved state and its report"/>
  <arg name="timeout" default="" doc="seconds from asking for the goal to the supervisor's result; empty: no limit"/>
  <arg name="fresh" default="false" doc="true: delete the knowledge base's saved state first; false: resume it when there is one"/>
  <arg name="service_wait" default="5" doc="seconds a dispatcher waits for its module at each action (more for modules still starting)"/>
  <arg name="max_attempts" default="10" doc="planning attempts before the supervisor gives up"/>
  <arg name="options" default="" doc="further plp run options, e.g. '--classical' or '--mode po'"/>
  <arg name="dashboard" default="false" doc="true: also serve the live mission page at http://127.0.0.1:dashboard_port/"/>
  <arg name="dashboard_port" default="8765" doc="with dashboard, the page's TCP port"/>

  <!-- roslaunch evaluates $(eval) only as a whole attribute -->
  <arg name="timeout_option" value="$(eval '--timeout ' + str(arg('timeout')) if str(arg('timeout')) else '')"
       doc="set from timeout"/>
  <arg name="fresh_option" value="$(eval '--fresh' if arg('fresh') else '')" doc="set from fresh"/>
  <arg name="dashboard_option"
       value="$(eval '--dashboard --dashboard-port ' + str(arg('dashboard_port')) if arg('dashboard') else '')"
       doc="set from dashboard and dashboard_port"/>

  <node name="plp_run" pkg="plp_rosplan" type="plp" output="screen" required="true"
        args="run $(arg plp_dir) --problem $(arg problem) --out $(arg out) --service-wait $(arg service_wait)
              --max-attempts $(arg max_attempts) $(arg timeout_option) $(arg fresh_option)
              $(arg dashboard_option) $(arg options)"/>
</launch>
