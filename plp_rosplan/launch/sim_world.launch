<launch>
  <!-- The simulated service robot: the building world and its modules, one per capability. Every
       node is respawned when it dies, as a robot's drivers are. -->
  <arg name="seed" default="0"
       doc="Integer seed that replays the modules' chance (grasp slips, missed buttons, blocked paths; plps/README.md lists the seeds)." />
  <arg name="start_room" default="lab"
       doc="Room of the building the robot starts in." />
  <arg name="one_process" default="true"
       doc="true: the ten modules in one process (sim_modules), which starts them in a fraction of the CPU time; false: one node each, as on a robot." />
  <arg name="building" default="$(find plp_rosplan)/plps/building.yaml"
       doc="YAML building (rooms, passages, doors, surfaces, cups), loaded as /building; default: the coffee demo's." />
  <arg name="state_file" default=""
       doc="JSON file the world saves its state to and takes up again when it is respawned, so that it goes on where it was, as the knowledge base says (empty: a respawned world starts from the map)." />

  <rosparam command="load" param="/building" file="$(arg building)" />
  <param name="/sim_seed" value="$(arg seed)" />

  <node pkg="plp_rosplan" type="sim_world" name="sim_world" output="log" respawn="true" respawn_delay="1">
    <param name="start_room" value="$(arg start_room)" />
    <param name="state_file" value="$(arg state_file)" />
  </node>
  <!-- The modules' parameters have the same names either way (/sim_grasp/slip_probability). -->
  <node if="$(arg one_process)" pkg="plp_rosplan" type="sim_modules" name="sim_modules" output="log" respawn="true" respawn_delay="1" />
  <node unless="$(arg one_process)" pkg="plp_rosplan" type="sim_localiser" name="sim_localiser" output="log" respawn="true" respawn_delay="1" />
  <node unless="$(arg one_process)" pkg="plp_rosplan" type="sim_navigation" name="sim_navigation" output="log" respawn="true" respawn_delay="1" />
  <node unless="$(arg one_process)" pkg="plp_rosplan" type="sim_door_pass" name="sim_door_pass" output="log" respawn="true" respawn_delay="1" />
  <node unless="$(arg one_process)" pkg="plp_rosplan" type="sim_cup_detector" name="sim_cup_detector" output="log" respawn="true" respawn_delay="1" />
  <node unless="$(arg one_process)" pkg="plp_rosplan" type="sim_button_detector" name="sim_button_detector" output="log" respawn="true" respawn_delay="1" />
  <node unless="$(arg one_process)" pkg="plp_rosplan" type="sim_door_detector" name="sim_door_detector" output="log" respawn="true" respawn_delay="1" />
  <node unless="$(arg one_process)" pkg="plp_rosplan" type="sim_grasp" name="sim_grasp" output="log" respawn="true" respawn_delay="1" />
  <node unless="$(arg one_process)" pkg="plp_rosplan" type="sim_place" name="sim_place" output="log" respawn="true" respawn_delay="1" />
  <node unless="$(arg one_process)" pkg="plp_rosplan" type="sim_press_button" name="sim_press_button" output="log" respawn="true" respawn_delay="1" />
  <node unless="$(arg one_process)" pkg="plp_rosplan" type="sim_cup_stabiliser" name="sim_cup_stabiliser" output="log" respawn="true" respawn_delay="1" />
</launch>
