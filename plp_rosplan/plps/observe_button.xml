<?xml version="1.0" encoding="utf-8"?>
<!-- Find a door button in the room and observe its exact pose (sim_button_detector: service
     /button_detector/detect, result topic /button_detector/button_pose). Pressing needs it. -->
<plps:observe_plp name="observe_button" version="1.0" glue_file_location="observe_button_glue.xml"
                  xmlns:plps="PLP-schemas">
  <parameters>
    <execution_parameters>
      <param name="button" type="button" />
      <param name="room" type="room" />
    </execution_parameters>
    <output_parameters>
      <param name="button_pose">
        <field value="button" />
      </param>
      <param name="detection_succeeded" />
      <param name="detection_message" />
    </output_parameters>
  </parameters>

  <required_resources>
    <!-- the base stands still while the arm or the camera works -->
    <resource name="robot_base">
      <status type="exclusive" />
    </resource>
    <resource name="camera">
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
  </preconditions>

  <observation_goal_parameter>
    <param name="button_pose">
      <field value="button" />
    </param>
  </observation_goal_parameter>

  <failure_to_observe_probability>
    <probability value="0.05" />
  </failure_to_observe_probability>

  <failure_termination_condition>
    <formula_condition key_description="not_found">
      <expression value="detection_succeeded" />
      <operator type="=" />
      <expression value="FALSE" />
    </formula_condition>
  </failure_termination_condition>

  <correct_param_observation_probability>
    <!-- sigma 5 mm per axis; a push lands on the button within 3 cm -->
    <confidence_interval>
      <lower_bound value="-0.015" inclusive="true" />
      <upper_bound value="0.015" inclusive="true" />
    </confidence_interval>
    <confidence_level value="0.997" />
  </correct_param_observation_probability>

  <runtime_given_success>
    <distribution>
      <uniform>
        <lower_bound value="0.5" />
        <upper_bound value="1.5" />
      </uniform>
    </distribution>
  </runtime_given_success>

  <runtime_given_failure>
    <distribution>
      <uniform>
        <lower_bound value="0.5" />
        <upper_bound value="1.5" />
      </uniform>
    </distribution>
  </runtime_given_failure>
</plps:observe_plp>
