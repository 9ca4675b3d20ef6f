<?xml version="1.0" encoding="utf-8"?>
<!-- Put the held cup down on a surface within reach (sim_place: service /arm/place_cup, given the
     surface's name like MoveIt's support_surface_name). The coffee must arrive level. -->
<plps:achieve_plp name="place_cup" version="1.0" glue_file_location="place_cup_glue.xml"
                  xmlns:plps="PLP-schemas">
  <parameters>
    <execution_parameters>
      <param name="cup" type="cup" />
      <param name="surface" type="surface" />
      <param name="room" type="room" />
    </execution_parameters>
    <input_parameters>
      <param name="object_detected" read_frequency="20" />
      <param name="cup_tilt" read_frequency="10" />
    </input_parameters>
    <output_parameters>
      <param name="place_succeeded" />
      <param name="place_message" />
    </output_parameters>
  </parameters>

  <variables>
    <var name="cup_is_level" type="boolean" />
  </variables>

  <required_resources>
    <!-- the base stands still while the arm or the camera works -->
    <resource name="robot_base">
      <status type="exclusive" />
    </resource>
    <resource name="arm">
      <status type="exclusive" />
    </resource>
  </required_resources>

  <preconditions>
    <predicate_condition name="robot_at">
      <field value="room" />
    </predicate_condition>
    <predicate_condition name="surface_in">
      <field value="surface" />
      <field value="room" />
    </predicate_condition>
    <predicate_condition name="holding">
      <field value="cup" />
    </predicate_condition>
    <!-- kept level by carry_cup_level -->
    <formula_condition key_description="coffee_level">
      <expression value="cup_is_level" />
      <operator type="=" />
      <expression value="TRUE" />
    </formula_condition>
  </preconditions>

  <side_effects>
    <not_effect>
      <predicate_effect name="holding">
        <field value="cup" />
      </predicate_effect>
    </not_effect>
    <predicate_effect name="hand_empty" />
    <predicate_effect name="cup_in">
      <field value="cup" />
      <field value="room" />
    </predicate_effect>
  </side_effects>

  <achievement_goal>
    <predicate_condition name="cup_on">
      <field value="cup" />
      <field value="surface" />
    </predicate_condition>
  </achievement_goal>

  <success_termination_condition>
    <formula_condition key_description="arm_reports_placed">
      <expression value="place_succeeded" />
      <operator type="=" />
      <expression value="TRUE" />
    </formula_condition>
    <formula_condition key_description="gripper_empty">
      <expression value="object_detected" />
      <operator type="=" />
      <expression value="FALSE" />
    </formula_condition>
  </success_termination_condition>

  <success_probability>
    <probability value="0.97" />
  </success_probability>

  <runtime_given_success>
    <!-- reach 0.8-1.2 s, release and retract 0.4 s -->
    <distribution>
      <uniform>
        <lower_bound value="1" />
        <upper_bound value="2.2" />
      </uniform>
    </distribution>
  </runtime_given_success>

  <failure_modes>
    <!-- the arm's motion planner finds no way to the place pose: the cup stays in hand -->
    <failure_mode>
      <formula_condition key_description="no_arm_motion">
        <expression value="place_message" />
        <operator type="=" />
        <expression value="'no arm motion found to the place pose'" />
      </formula_condition>
      <probability value="0.03" />
    </failure_mode>
  </failure_modes>

  <failure_termination_condition>
    <formula_condition key_description="not_placed">
      <expression value="place_succeeded" />
      <operator type="=" />
      <expression value="FALSE" />
    </formula_condition>
  </failure_termination_condition>

  <runtime_given_failure>
    <distribution>
      <uniform>
        <lower_bound value="0.3" />
        <upper_bound value="1" />
      </uniform>
    </distribution>
  </runtime_given_failure>
</plps:achieve_plp>
