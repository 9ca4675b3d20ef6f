<launch>
  <!-- One robot of the fleet demo: its simulated module nodes (the same nodes as sim_world.launch
       starts for the one robot) and its dispatchers of the per-robot PLPs, all in the robot's
       namespace. Launch it on the robot's own computer as well as here (README: several machines).
       robot: the robot's PDDL object and namespace.
       dispatchers_launch: the dispatchers.launch plp generate wrote for plps_fleet/.
       stall_detector: the robot's cup detector stalls this many first requests (a seeded outage). -->
  <arg name="robot" />
  <arg name="dispatchers_launch" />
  <arg name="stall_detector" default="0" />

  <group ns="$(arg robot)">
    <node pkg="plp_rosplan" type="sim_navigation" name="sim_navigation" output="log" />
    <node pkg="plp_rosplan" type="sim_cup_detector" name="sim_cup_detector" output="log">
      <param name="stall_first" value="$(arg stall_detector)" />
    </node>
    <node pkg="plp_rosplan" type="sim_grasp" name="sim_grasp" output="log" />
    <node pkg="plp_rosplan" type="sim_place" name="sim_place" output="log" />
    <include file="$(arg dispatchers_launch)">
      <arg name="robot" value="$(arg robot)" />
    </include>
  </group>
</launch>
