<?xml version="1.0"?>
<!-- The main job: a service robot brings a cup of coffee to the office desk.
     roslaunch plp_rosplan demo.launch seed:=N
     The plp_demo node compiles plps/ to PDDL, generates the dispatchers, starts demo_system.launch,
     asks the plan supervisor to reach the goal (replanning after failures), prints one line per
     action and a summary, and writes its files to out_dir. The launch ends when the demo is done. -->
<launch>
  <!-- 39: the first grasp slips, the supervisor replans, the coffee is delivered (plps/README.md
       lists the seeds and what they do; 0 runs without a failure). -->
  <arg name="seed" default="39"/>
  <!-- 2: two robots, two cups, two destinations (plps_fleet/; README: fleets) -->
  <arg name="robots" default="1"/>
  <arg name="library" value="$(eval 'plps' if int(arg('robots')) == 1 else 'plps_fleet')"/>
  <!-- robots:=2: robot1's cup detector stalls this many first requests (its module times out) -->
  <arg name="stall_robot1" default="0"/>
  <!-- robots:=2, false: start no robot's modules and dispatchers here; they run elsewhere (each
       robot's robot_modules.launch, e.g. on its own computer) and the demo waits for them -->
  <arg name="robot_modules" default="true"/>
  <arg name="plp_dir" default="$(find plp_rosplan)/$(arg library)"/>
  <arg name="problem_path" default="$(find plp_rosplan)/$(arg library)/problem_goal.pddl"/>
  <arg name="out_dir" default="$(env HOME)/.ros/plp_rosplan_demo"/>
  <arg name="timeout" default="150"/>
  <!-- false keeps the demo node up after the run (a rostest reads its result), true ends the launch. -->
  <arg name="exit_when_done" default="true"/>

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
