<?xml version="1.0" encoding="utf-8"?>
<!-- Keep the held cup of coffee level while the robot carries it, until it is put down
     (sim_cup_stabiliser: service /cup_stabiliser/enable, tilt on /cup_stabiliser/tilt).
     The arm first settles into its carry posture, so the condition starts false. -->
<plps:maintain_plp name="carry_cup_level" version="1.0" glue_file_location="carry_cup_level_glue.xml"
                   xmlns:plps="PLP-schemas">
  <parameters>
    <execution_parameters>
      <param name="cup" type="cup" />
    </execution_parameters>
    <input_parameters>
      <param name="cup_tilt" read_frequency="10" />
      <param name="object_detected" read_frequency="20" />
    </input_parameters>
  </parameters>

  <variables>
    <var name="cup_is_level" type="boolean" />
  </variables>

  <constants>
    <!-- beyond this tilt (radians) the coffee spills over the rim -->
    <constant name="spill_tilt" type="real" value="0.35" />
  </constants>

  <preconditions>
    <predicate_condition name="holding">
      <field value="cup" />
    </predicate_condition>
  </preconditions>

  <concurrent_modules>
    <module name="navigate" concurrency_type="parallel" />
    <module name="pass_door" concurrency_type="parallel" />
    <module name="place_cup" concurrency_type="parallel" />
  </concurrent_modules>

  <maintained_condition>
    <formula_condition key_description="level">
      <expression value="cup_is_level" />
      <operator type="=" />
      <expression value="TRUE" />
    </formula_condition>
    <initially_false />
    <time_until_true>
      <distribution>
        <uniform>
          <lower_bound value="0.2" />
          <upper_bound value="0.4" />
        </uniform>
      </distribution>
    </time_until_true>
  </maintained_condition>

  <!-- the cup has left the gripper: it was put down -->
  <success_termination_condition>
    <formula_condition key_description="cup_released">
      <expression value="object_detected" />
      <operator type="=" />
      <expression value="FALSE" />
    </formula_condition>
  </success_termination_condition>

  <failure_termination_conditions>
    <formula_condition key_description="coffee_spilled">
      <expression value="|cup_tilt|" />
      <operator type="greater" />
      <expression value="spill_tilt" />
    </formula_condition>
  </failure_termination_conditions>

  <success_probability>
    <probability value="0.97" />
  </success_probability>

  <runtime_given_success>
    <!-- as long as the carry the plan asks for: a door and a placing, or three corridors -->
    <distribution>
      <uniform>
        <lower_bound value="3" />
        <upper_bound value="30" />
      </uniform>
    </distribution>
  </runtime_given_success>

  <failure_modes>
    <!-- a bump or a jerk of the base the wrist cannot compensate -->
    <failure_mode>
      <formula_condition key_description="disturbance">
        <expression value="|cup_tilt|" />
        <operator type="greater" />
        <expression value="spill_tilt" />
      </formula_condition>
      <probability value="0.03" />
    </failure_mode>
  </failure_modes>

  <runtime_given_failure>
    <distribution>
      <uniform>
        <lower_bound value="1" />
        <upper_bound value="6" />
      </uniform>
    </distribution>
  </runtime_given_failure>
</plps:maintain_plp>
