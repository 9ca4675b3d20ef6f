<?xml version="1.0" encoding="utf-8"?>
<!-- Watch the door from the room the robot is in to the room beyond until the laser sees it open (sim_door_detector:
     the door's name on /door_detector/watch, readings on /door_detector/door_open). -->
<plps:detect_plp name="detect_door_open" version="1.0" glue_file_location="detect_door_open_glue.xml"
                 xmlns:plps="PLP-schemas">
  <parameters>
    <execution_parameters>
      <param name="door" type="door" />
      <param name="room" type="room" />
      <param name="beyond" type="room" />
    </execution_parameters>
    <output_parameters>
      <param name="door_seen_open" />
    </output_parameters>
  </parameters>

  <required_resources>
    <resource name="laser">
      <status type="frequency" frequency="5" />
    </resource>
  </required_resources>

  <preconditions>
    <predicate_condition name="robot_at">
      <field value="room" />
    </predicate_condition>
    <predicate_condition name="door_between">
      <field value="door" />
      <field value="room" />
      <field value="beyond" />
    </predicate_condition>
  </preconditions>

  <detection_goal result_parameter_name="door_seen_open">
    <predicate_condition name="door_open">
      <field value="door" />
    </predicate_condition>
  </detection_goal>

  <success_prob_given_condition>
    <!-- a reading of an open door is right 98% of the time -->
    <probability value="0.98" />
  </success_prob_given_condition>

  <failure_termination_condition>
    <formula_condition key_description="seen_closed">
      <expression value="door_seen_open" />
      <operator type="=" />
      <expression value="FALSE" />
    </formula_condition>
  </failure_termination_condition>
</plps:detect_plp>
