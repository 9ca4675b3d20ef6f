<?xml version="1.0"?>
<!-- The main job: a service robot brings a cup of coffee to the office desk.
     roslaunch plp_rosplan demo.launch seed:=N
     The plp_demo node compiles plps/ to PDDL, generates the dispatchers, starts demo_system.launch,
     asks the plan supervisor to reach the goal (replanning after failures), prints one line per
     action and a summary, and writes its files to out_dir. The launch ends when the demo is done. -->
<launch>
  <arg name="seed" default="39"
       doc="Integer seed of the simulated modules' chance; with one robot, 39 makes the first grasp slip and the supervisor replan, 0 runs without a failure (plps/README.md lists the seeds)."/>
  <arg name="robots" default="1"
       doc="1: one robot, one cup (plps/); 2: two robots, two cups, two destinations (plps_fleet/; README: Fleets)."/>
  <arg name="library" value="$(eval 'plps' if int(arg('robots')) == 1 else 'plps_fleet')"/>
  <arg name="stall_robot1" default="0"
       doc="With robots:=2, how many first requests robot1's cup detector stalls, so that its observe_cup times out and robot2 takes over (0: none)."/>
  <arg name="robot_modules" default="true"
       doc="With robots:=2, false: start no robot's modules and dispatchers here, they run elsewhere (each robot's robot_modules.launch, e.g. on its own computer) and the demo waits for them."/>
  <arg name="plp_dir" default="$(find plp_rosplan)/$(arg library)"
       doc="Folder of the PLPs and glue files the demo compiles (read); default: plps/, or plps_fleet/ with robots:=2."/>
  <arg name="problem_path" default="$(find plp_rosplan)/$(arg library)/problem_goal.pddl"
       doc="PDDL problem with the initial state and the goal (read); default: problem_goal.pddl of the PLP folder."/>
  <arg name="out_dir" default="$(env HOME)/.ros/plp_rosplan_demo"
       doc="Folder the demo writes everything to: compiled PDDL, generated dispatchers, knowledge base file, logs, execution log, timeline and summary."/>
  <arg name="timeout" default="150"
       doc="Seconds the demo waits for the goal once it has asked the supervisor to reach it."/>
  <arg name="exit_when_done" default="true"
       doc="true: the launch ends when the demo is done; false: the demo node stays up afterwards (a rostest reads its result)."/>
  <arg name="dashboard" default="false"
       doc="true: also serve the live mission page (rosrun plp_rosplan dashboard) at http://127.0.0.1:dashboard_port/, and write a picture of it to out_dir/dashboard.png at the end (with chromium installed)."/>
  <arg name="dashboard_port" default="8765" doc="With dashboard, the page's TCP port on 127.0.0.1."/>

  <node if="$(arg dashboard)" pkg="plp_rosplan" type="dashboard" name="plp_dashboard" output="screen"
        args="--port $(arg dashboard_port) --screenshot $(arg out_dir)/dashboard.png"/>
  <node pkg="plp_rosplan" type="plp_demo" name="plp_demo" output="screen" required="$(arg exit_when_done)">
    <param name="seed" value="$(arg seed)"/>
    <param name="plp_dir" value="$(arg plp_dir)"/>
    <param name="problem_path" value="$(arg problem_path)"/>
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="timeout" value="$(arg timeout)"/>
    <param name="robots" value="$(arg robots)"/>
    <param name="stall_robot1" value="$(arg stall_robot1)"/>
    <param name="robot_modules" value="$(arg robot_modules)"/>
    <param name="stay_up" value="$(eval not arg('exit_when_done'))"/>
  </node>
</launch>
