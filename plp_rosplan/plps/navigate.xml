<?xml version="1.0" encoding="utf-8"?>
<!-- Drive the base from one room to an adjacent one through an open passage (sim_navigation,
     actionlib /move_base). The goal is the destination room's frame; odometry shows the motion. -->
<plps:achieve_plp name="navigate" version="1.0" glue_file_location="navigate_glue.xml"
                  xmlns:plps="PLP-schemas">
  <parameters>
    <execution_parameters>
      <param name="origin" type="room" />
      <param name="destination" type="room" />
    </execution_parameters>
    <input_parameters>
      <!-- the localiser's estimate: navigation needs the robot localised (see localise.xml) -->
      <param name="robot_pose" read_frequency="2" />
      <param name="odometry" read_frequency="20" />
    </input_parameters>
    <output_parameters>
      <param name="goal_status" />
      <param name="goal_status_text" />
    </output_parameters>
  </parameters>

  <variables>
    <var name="base_x" type="real" />
    <var name="base_y" type="real" />
  </variables>

  <constants>
    <!-- actionlib_msgs/GoalStatus values -->
    <constant name="goal_succeeded" type="integer" value="3" />
    <constant name="goal_aborted" type="integer" value="4" />
  </constants>

  <required_resources>
    <resource name="robot_base">
      <status type="exclusive" />
    </resource>
  </required_resources>

  <preconditions>
    <predicate_condition name="robot_at">
      <field value="origin" />
    </predicate_condition>
    <predicate_condition name="connected">
      <field value="origin" />
      <field value="destination" />
    </predicate_condition>
  </preconditions>

  <concurrent_modules>
    <module name="pass_door" concurrency_type="mutex" />
  </concurrent_modules>

  <side_effects>
    <not_effect>
      <predicate_effect name="robot_at">
        <field value="origin" />
      </predicate_effect>
    </not_effect>
  </side_effects>

  <progress_measures>
    <!-- the base moves every 2.5 s until it arrives: longer than the 1 s it waits in front of
         a blocked opening before giving up, and than its turns in place, so that the module's own
         report of a blocked or stuck base is what ends such a run -->
    <progress_measure frequency="0.4">
      <formula_condition key_description="moving">
        <expression value="hypot(base_x - base_x@pre, base_y - base_y@pre)" />
        <operator type="greater_equal" />
        <expression value="0.1" />
      </formula_condition>
    </progress_measure>
  </progress_measures>

  <achievement_goal>
    <predicate_condition name="robot_at">
      <field value="destination" />
    </predicate_condition>
  </achievement_goal>

  <success_termination_condition>
    <formula_condition key_description="goal_reached">
      <expression value="goal_status" />
      <operator type="=" />
      <expression value="goal_succeeded" />
    </formula_condition>
  </success_termination_condition>

  <success_probability>
    <!-- someone stands in a doorway on about 8% of the trips -->
    <probability value="0.92" />
  </success_probability>

  <runtime_given_success>
    <!-- 4 to 6 m between room waypoints at up to 2.5 m/s, with turns in place -->
    <distribution>
      <uniform>
        <lower_bound value="2" />
        <upper_bound value="7" />
      </uniform>
    </distribution>
  </runtime_given_success>

  <failure_modes>
    <failure_mode>
      <formula_condition key_description="path_blocked">
        <expression value="goal_status_text" />
        <operator type="=" />
        <expression value="'path blocked by an obstacle'" />
      </formula_condition>
      <probability value="0.07" />
    </failure_mode>
    <failure_mode>
      <formula_condition key_description="stuck">
        <expression value="goal_status_text" />
        <operator type="=" />
        <expression value="'robot stuck: no progress towards the goal'" />
      </formula_condition>
      <probability value="0.01" />
    </failure_mode>
  </failure_modes>

  <failure_termination_condition>
    <formula_condition key_description="goal_aborted">
      <expression value="goal_status" />
      <operator type="=" />
      <expression value="goal_aborted" />
    </formula_condition>
  </failure_termination_condition>

  <runtime_given_failure>
    <!-- the base stops in front of the blocked opening and waits 1 s before giving up -->
    <distribution>
      <uniform>
        <lower_bound value="1" />
        <upper_bound value="4" />
      </uniform>
    </distribution>
  </runtime_given_failure>
</plps:achieve_plp>
