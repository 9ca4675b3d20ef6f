<?xml version="1.0"?>
<!-- Everything the coffee-delivery demo runs, started by the plp_demo node (demo.launch) once it has
     compiled plps/ and generated the dispatchers: plp_system.launch (the durable knowledge base, the
     planning system with the plan supervisor, the generated dispatchers with the PLP monitor), and
     the simulated building with its module nodes. -->
<launch>
  <arg name="domain_path"
       doc="The compiled PDDL domain (.pddl) of the knowledge base and the planner."/>
  <arg name="problem_path"
       doc="The compiled PDDL problem the knowledge base starts with, unless persist_path holds a state."/>
  <arg name="generated_problem_path"
       doc="File (.pddl) the problem interface writes the generated problem to before each attempt."/>
  <arg name="data_path"
       doc="Folder the planner writes plan.pddl to."/>
  <arg name="persist_path"
       doc="SQLite file keeping the knowledge base's state across restarts."/>
  <arg name="dispatchers_launch"
       doc="The dispatchers.launch plp generate wrote for the PLP library."/>
  <arg name="monitor_log"
       doc="JSON lines file the PLP monitor appends each ended execution to."/>
  <arg name="seed" default="1"
       doc="Integer seed of the simulated modules' chance (plps/README.md lists the seeds)."/>
  <arg name="start_room" default="lab"
       doc="Room of the building (plps/building.yaml) the one robot starts in."/>
  <arg name="robots" default="1"
       doc="1: the one-robot demo (sim_world.launch); 2: the fleet demo (fleet_world.launch: two robots, each with its modules and dispatchers)."/>
  <arg name="stall_robot1" default="0"
       doc="With robots:=2, how many first requests robot1's cup detector stalls, so that its observe_cup times out and robot2 takes over (0: none)."/>
  <arg name="robot_modules" default="true"
       doc="With robots:=2, false: start no robot's modules and dispatchers here, they run elsewhere (each robot's robot_modules.launch, e.g. on its own computer) and the demo waits for them."/>
  <arg name="world" default="true"
       doc="true: start the one-robot demo's simulated world and modules here; false: they already run (plp_demo starts sim_world.launch first, as a robot's modules are up before its planning system starts)."/>
  <arg name="world_state" default=""
       doc="JSON file the simulated world saves its state to, so that a respawned world goes on where it was (empty: none)."/>
  <!-- the portfolio plans either building in about 2 s -->
  <arg name="planner_timeout" default="$(eval 10 if int(arg('robots')) == 1 else 30)"
       doc="Seconds a planner run may take; a longer one is stopped and reported as a timeout (default: 10 for one robot, 30 for two)."/>

  <!-- The cost search stops once no cheaper plan came for this long (Fast Downward's anytime
       search improves within tenths of a second; every second here delays each replan). -->
  <param name="/rosplan_planner_interface/planner_quiet_window" value="0.5"/>

  <!-- the fleet's per-robot dispatchers are started with each robot's modules (fleet_world.launch);
       the monitor follows each robot's modules in the robot's namespace -->
  <param if="$(eval int(arg('robots')) > 1)" name="/plp_monitor/robots"
         value="$(eval ' '.join('robot' + str(number) for number in range(1, int(arg('robots')) + 1)))"/>
  <include file="$(find plp_rosplan)/launch/plp_system.launch">
    <arg name="domain_path" value="$(arg domain_path)"/>
    <arg name="problem_path" value="$(arg problem_path)"/>
    <arg name="generated_problem_path" value="$(arg generated_problem_path)"/>
    <arg name="data_path" value="$(arg data_path)"/>
    <arg name="persist_path" value="$(arg persist_path)"/>
    <arg name="dispatchers_launch" value="$(arg dispatchers_launch)"/>
    <arg name="monitor_log" value="$(arg monitor_log)"/>
    <arg name="max_attempts" value="8"/>
    <!-- a plan for this building is found in about 2 s; a problem without a plan must not cost
         the demo a minute -->
    <arg name="planner_timeout" value="$(arg planner_timeout)"/>
  </include>

  <include if="$(eval int(arg('robots')) > 1)" file="$(find plp_rosplan)/launch/fleet_world.launch">
    <arg name="seed" value="$(arg seed)"/>
    <arg name="dispatchers_launch" value="$(arg dispatchers_launch)"/>
    <arg name="stall_robot1" value="$(arg stall_robot1)"/>
    <arg name="robot_modules" value="$(arg robot_modules)"/>
    <arg name="state_file" value="$(arg world_state)"/>
  </include>

  <include if="$(eval int(arg('robots')) == 1 and arg('world'))" file="$(find plp_rosplan)/launch/sim_world.launch">
    <arg name="seed" value="$(arg seed)"/>
    <arg name="start_room" value="$(arg start_room)"/>
    <arg name="state_file" value="$(arg world_state)"/>
  </include>
</launch>
