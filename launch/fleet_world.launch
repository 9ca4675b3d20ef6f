<launch>
  <!-- The two-robot coffee demo's world: plps_fleet/building.yaml with robot1 in the lab and
       robot2 in the kitchen (sim_fleet_world), and each robot's modules and dispatchers in its
       namespace (robot_modules.launch, the same nodes launched twice).
       stall_robot1: robot1's cup detector stalls this many first requests, so that its
       observe_cup times out and robot2 takes over.
       robot_modules: false starts only the world here, the robots' modules run elsewhere. -->
  <arg name="seed" default="0" />
  <arg name="dispatchers_launch" />
  <arg name="stall_robot1" default="0" />
  <arg name="robot_modules" default="true" />
  <arg name="building" default="$(find plp_rosplan)/plps_fleet/building.yaml" />

  <rosparam command="load" param="/building" file="$(arg building)" />
  <param name="/sim_seed" value="$(arg seed)" />
  <node pkg="plp_rosplan" type="sim_fleet_world" name="sim_fleet_world" output="log">
    <param name="robots" value="robot1:lab robot2:kitchen" />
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
