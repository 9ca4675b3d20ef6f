<?xml version="1.0" encoding="utf-8"?>
<!-- Grasp the cup at the pose a detector observed and bring it to the carry posture (sim_grasp:
     service /arm/grasp_cup). The grip may slip on the way: the cup falls to the floor, in the
     same room, and its observed pose is stale. -->
<plps:achieve_plp name="grasp_cup" version="1.0" glue_file_location="grasp_cup_glue.xml"
                  xmlns:plps="PLP-schemas">
  <parameters>
    <execution_parameters>
      <param name="cup" type="cup" />
      <param name="room" type="room" />
      <!-- from the message store: observe_cup's output -->
      <param name="cup_pose">
        <field value="cup" />
      </param>
    </execution_parameters>
    <input_parameters>
      <param name="object_detected" read_frequency="20" />
    </input_parameters>
    <output_parameters>
      <param name="grasp_succeeded" />
      <param name="grasp_message" />
    </output_parameters>
  </parameters>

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
    <predicate_condition name="cup_in">
      <field value="cup" />
      <field value="room" />
    </predicate_condition>
    <predicate_condition name="hand_empty" />
  </preconditions>

  <side_effects>
    <not_effect>
      <predicate_effect name="hand_empty" />
    </not_effect>
    <not_effect>
      <predicate_effect name="cup_in">
        <field value="cup" />
        <field value="room" />
      </predicate_effect>
    </not_effect>
    <!-- once the arm has touched the cup, the observed pose no longer says where it is -->
    <assignment_effect key_description="observed_pose_stale">
      <param name="cup_pose">
        <field value="cup" />
      </param>
      <expression value="NULL" />
    </assignment_effect>
  </side_effects>

  <achievement_goal>
    <predicate_condition name="holding">
      <field value="cup" />
    </predicate_condition>
  </achievement_goal>

  <success_termination_condition>
    <formula_condition key_description="arm_reports_grasp">
      <expression value="grasp_succeeded" />
      <operator type="=" />
      <expression value="TRUE" />
    </formula_condition>
    <formula_condition key_description="gripper_holds_object">
      <expression value="object_detected" />
      <operator type="=" />
      <expression value="TRUE" />
    </formula_condition>
  </success_termination_condition>

  <success_probability>
    <probability value="0.85" />
  </success_probability>

  <runtime_given_success>
    <!-- reach 0.8-1.2 s, close 0.3 s, carry posture 0.5 s -->
    <distribution>
      <uniform>
        <lower_bound value="1.4" />
        <upper_bound value="2.6" />
      </uniform>
    </distribution>
  </runtime_given_success>

  <failure_modes>
    <!-- the grip slips on the way to the carry posture: the gripper reports empty, the cup is on the floor -->
    <failure_mode>
      <formula_condition key_description="slipped">
        <expression value="grasp_message" />
        <operator type="=" />
        <expression value="'cup slipped from the gripper while lifting'" />
      </formula_condition>
      <probability value="0.13" />
    </failure_mode>
    <!-- the cup is not where it was observed: the gripper closes on air -->
    <failure_mode>
      <formula_condition key_description="cup_not_at_pose">
        <expression value="grasp_message" />
        <operator type="=" />
        <expression value="'no cup at the given pose: gripper closed empty'" />
      </formula_condition>
      <probability value="0.02" />
    </failure_mode>
  </failure_modes>

  <failure_termination_condition>
    <formula_condition key_description="not_grasped">
      <expression value="grasp_succeeded" />
      <operator type="=" />
      <expression value="FALSE" />
    </formula_condition>
  </failure_termination_condition>

  <runtime_given_failure>
    <distribution>
      <uniform>
        <lower_bound value="1.1" />
        <upper_bound value="2.6" />
      </uniform>
    </distribution>
  </runtime_given_failure>
</plps:achieve_plp>
