<launch>
  <!-- One robot of the fleet demo: its simulated module nodes (the same nodes as sim_world.launch
       starts for the one robot) and its dispatchers of the per-robot PLPs, all in the robot's
       namespace. Launch it on the robot's own computer as well as here (README: several machines).
       The module nodes are respawned when they die (the dispatchers' launch file respawns those). -->
  <arg name="robot"
       doc="The robot's PDDL object and namespace (robot1, robot2)." />
  <arg name="dispatchers_launch"
       doc="The dispatchers.launch plp generate wrote for plps_fleet/." />
  <arg name="stall_detector" default="0"
       doc="How many first requests the robot's cup detector stalls, a seeded outage (0: none)." />

  <group ns="$(arg robot)">
    <node pkg="plp_rosplan" type="sim_navigation" name="sim_navigation" output="log" respawn="true" respawn_delay="1" />
    <node pkg="plp_rosplan" type="sim_cup_detector" name="sim_cup_detector" output="log" respawn="true" respawn_delay="1">
      <param name="stall_first" value="$(arg stall_detector)" />
    </node>
    <node pkg="plp_rosplan" type="sim_grasp" name="sim_grasp" output="log" respawn="true" respawn_delay="1" />
    <node pkg="plp_rosplan" type="sim_place" name="sim_place" output="log" respawn="true" respawn_delay="1" />
    <include file="$(arg dispatchers_launch)">
      <arg name="robot" value="$(arg robot)" />
    </include>
  </group>
</launch>
