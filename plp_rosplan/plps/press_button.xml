<?xml version="1.0" encoding="utf-8"?>
<!-- Push the button that opens a door, at the pose a detector observed (sim_press_button: service
     /arm/press_button). The arm answers once it has pushed; the door's hinge (/door_states) tells
     whether the button clicked. The only gripper must be free. -->
<plps:achieve_plp name="press_button" version="1.0" glue_file_location="press_button_glue.xml"
                  xmlns:plps="PLP-schemas">
  <parameters>
    <execution_parameters>
      <param name="button" type="button" />
      <param name="door" type="door" />
      <param name="room" type="room" />
      <!-- from the message store: observe_button's output -->
      <param name="button_pose">
        <field value="button" />
      </param>
    </execution_parameters>
    <input_parameters>
      <param name="door_states" read_frequency="20" />
    </input_parameters>
    <output_parameters>
      <param name="push_made" />
      <param name="push_message" />
    </output_parameters>
  </parameters>

  <variables>
    <var name="door_angle" type="real">
      <possible_range min_value="0" min_inclusive="true" max_value="PI/2" max_inclusive="true" />
    </var>
  </variables>

  <constants>
    <!-- the hinge angle from which the base fits through (90% of fully open) -->
    <constant name="passable_angle" type="real" value="1.4" />
  </constants>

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
    <predicate_condition name="button_in">
      <field value="button" />
      <field value="room" />
    </predicate_condition>
    <predicate_condition name="button_of">
      <field value="button" />
      <field value="door" />
    </predicate_condition>
    <predicate_condition name="hand_empty" />
  </preconditions>

  <achievement_goal>
    <predicate_condition name="door_open">
      <field value="door" />
    </predicate_condition>
  </achievement_goal>

  <success_termination_condition>
    <formula_condition key_description="door_swung_open">
      <expression value="door_angle" />
      <operator type="greater_equal" />
      <expression value="passable_angle" />
    </formula_condition>
  </success_termination_condition>

  <success_probability>
    <probability value="0.9" />
  </success_probability>

  <runtime_given_success>
    <!-- reaching the button (0.5-0.8 s), then the door swings wide enough in 0.9 s -->
    <distribution>
      <uniform>
        <lower_bound value="1.2" />
        <upper_bound value="3" />
      </uniform>
    </distribution>
  </runtime_given_success>

  <failure_modes>
    <failure_mode>
      <description value="the push lands beside the button: the arm reports the push, the door stays closed (recognised by the timeout)" />
      <probability value="0.09" />
    </failure_mode>
    <failure_mode>
      <formula_condition key_description="out_of_reach">
        <expression value="push_made" />
        <operator type="=" />
        <expression value="FALSE" />
      </formula_condition>
      <probability value="0.01" />
    </failure_mode>
  </failure_modes>

  <failure_termination_condition>
    <formula_condition key_description="no_push">
      <expression value="push_made" />
      <operator type="=" />
      <expression value="FALSE" />
    </formula_condition>
  </failure_termination_condition>

  <runtime_given_failure>
    <distribution>
      <uniform>
        <lower_bound value="0" />
        <upper_bound value="3" />
      </uniform>
    </distribution>
  </runtime_given_failure>
</plps:achieve_plp>
