<?xml version="1.0" encoding="utf-8"?>
<!-- Drive the base through an open door into the room behind it (sim_door_pass: command topic
     /pass_door/cmd, result topic /pass_door/result). -->
<plps:achieve_plp name="pass_door" version="1.0" glue_file_location="pass_door_glue.xml"
                  xmlns:plps="PLP-schemas">
  <parameters>
    <execution_parameters>
      <param name="door" type="door" />
      <param name="origin" type="room" />
      <param name="destination" type="room" />
    </execution_parameters>
    <input_parameters>
      <param name="odometry" read_frequency="20" />
    </input_parameters>
    <output_parameters>
      <param name="pass_result" />
    </output_parameters>
  </parameters>

  <variables>
    <var name="base_x" type="real" />
    <var name="base_y" type="real" />
  </variables>

  <required_resources>
    <resource name="robot_base">
      <status type="exclusive" />
    </resource>
  </required_resources>

  <preconditions>
    <predicate_condition name="robot_at">
      <field value="origin" />
    </predicate_condition>
    <predicate_condition name="door_between">
      <field value="door" />
      <field value="origin" />
      <field value="destination" />
    </predicate_condition>
    <predicate_condition name="door_open">
      <field value="door" />
    </predicate_condition>
  </preconditions>

  <concurrent_modules>
    <module name="navigate" concurrency_type="mutex" />
  </concurrent_modules>

  <side_effects>
    <not_effect>
      <predicate_effect name="robot_at">
        <field value="origin" />
      </predicate_effect>
    </not_effect>
  </side_effects>

  <progress_measures>
    <!-- the base moves every 2.5 s until it is through: longer than its look at the door and
         its turns in place -->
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
    <formula_condition key_description="passed">
      <expression value="pass_result" />
      <operator type="=" />
      <expression value="'succeeded'" />
    </formula_condition>
  </success_termination_condition>

  <success_probability>
    <probability value="0.97" />
  </success_probability>

  <runtime_given_success>
    <!-- a look at the door, then about 2.5 m through the doorway with two turns -->
    <distribution>
      <uniform>
        <lower_bound value="1.5" />
        <upper_bound value="4" />
      </uniform>
    </distribution>
  </runtime_given_success>

  <failure_modes>
    <!-- the door was believed open but is not: the module refuses before moving -->
    <failure_mode>
      <formula_condition key_description="door_closed">
        <expression value="pass_result" />
        <operator type="=" />
        <expression value="'door closed'" />
      </formula_condition>
      <conditional_probability>
        <not_condition>
          <predicate_condition name="door_open">
            <field value="door" />
          </predicate_condition>
        </not_condition>
        <probability value="1" />
      </conditional_probability>
    </failure_mode>
    <failure_mode>
      <formula_condition key_description="collision">
        <expression value="pass_result" />
        <operator type="=" />
        <expression value="'collision with the door frame'" />
      </formula_condition>
      <probability value="0.03" />
    </failure_mode>
  </failure_modes>

  <failure_termination_condition>
    <formula_condition key_description="not_passed">
      <expression value="pass_result" />
      <operator type="!=" />
      <expression value="'succeeded'" />
    </formula_condition>
  </failure_termination_condition>

  <runtime_given_failure>
    <distribution>
      <uniform>
        <lower_bound value="0.2" />
        <upper_bound value="2" />
      </uniform>
    </distribution>
  </runtime_given_failure>
</plps:achieve_plp>
