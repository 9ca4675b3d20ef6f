<launch>
  <!-- The two-robot coffee demo's world: plps_fleet/building.yaml with robot1 in the lab and
       robot2 in the kitchen (sim_fleet_world), and each robot's modules and dispatchers in its
       namespace (robot_modules.launch, the same nodes launched twice). -->
  <arg name="seed" default="0"
       doc="Integer seed of the simulated modules' chance (/sim_seed)." />
  <arg name="dispatchers_launch"
       doc="The dispatchers.launch plp generate wrote for plps_fleet/." />
  <arg name="stall_robot1" default="0"
       doc="How many first requests robot1's cup detector stalls, so that its observe_cup times out and robot2 takes over (0: none)." />
  <arg name="robot_modules" default="true"
       doc="false: start only the world here; the robots' modules and dispatchers run elsewhere (each robot's robot_modules.launch)." />
  <arg name="state_file" default=""
       doc="JSON file name each robot's world saves its state to (robot1_NAME beside it) and takes up again when the world is respawned (empty: a respawned world starts from the map)." />
  <arg name="building" default="$(find plp_rosplan)/plps_fleet/building.yaml"
       doc="YAML building (rooms, passages, doors, surfaces, cups), loaded as /building; default: the fleet demo's." />

  <rosparam command="load" param="/building" file="$(arg building)" />
  <param name="/sim_seed" value="$(arg seed)" />
  <node pkg="plp_rosplan" type="sim_fleet_world" name="sim_fleet_world" output="log" respawn="true" respawn_delay="1">
    <param name="robots" value="robot1:lab robot2:kitchen" />
    <param name="state_file" value="$(arg state_file)" />
  </node>
  <include if="$(arg robot_modules)" file="$(find plp_rosplan)/launch/robot_modules.launch">
    <arg name="robot" value="robot1" />
    <arg name="dispatchers_launch" value="$(arg dispatchers_launch)" />
    <arg name="stall_detector" value="$(arg stall_robot1)" />
  </include>
  <include if="$(arg robot_modules)" file="$(find plp_rosplan)/launch/robot_modules.launch">
    <arg name="robot" value="robot2" />
    <arg name="dispatchers_launch" value="$(arg dispatchers_launch)" />
  </include>
</launch>
