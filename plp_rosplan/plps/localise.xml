<?xml version="1.0" encoding="utf-8"?>
<!-- Localise the robot in the map and keep the estimate up to date (sim_localiser, amcl-like:
     service /global_localization, estimate on /amcl_pose every 0.5 s once converged).
     A repeat module: after the first estimate it keeps publishing, with its period. -->
<plps:observe_plp name="localise" version="1.0" glue_file_location="localise_glue.xml"
                  xmlns:plps="PLP-schemas">
  <repeat period="0.5" />
  <parameters>
    <input_parameters>
      <param name="odometry" read_frequency="20" />
    </input_parameters>
    <output_parameters>
      <param name="robot_pose" error_param="position_variance" />
    </output_parameters>
  </parameters>

  <variables>
    <var name="position_variance" type="real">
      <possible_range min_value="0" min_inclusive="true" max_value="0.01" max_inclusive="true" />
    </var>
  </variables>

  <observation_goal_parameter>
    <param name="robot_pose" />
  </observation_goal_parameter>

  <failure_to_observe_probability>
    <!-- in look-alike surroundings the particle filter can take long to converge -->
    <probability value="0.05" />
  </failure_to_observe_probability>

  <correct_param_observation_probability>
    <!-- position error: sigma 2 cm -->
    <confidence_interval>
      <lower_bound value="-0.06" inclusive="true" />
      <upper_bound value="0.06" inclusive="true" />
    </confidence_interval>
    <confidence_level value="0.997" />
  </correct_param_observation_probability>

  <runtime_given_success>
    <!-- convergence, then the next publication -->
    <distribution>
      <uniform>
        <lower_bound value="0.5" />
        <upper_bound value="1.6" />
      </uniform>
    </distribution>
  </runtime_given_success>

  <runtime_given_failure>
    <distribution>
      <other_dist description="no estimate: the filter converges only after about 6 s, past the timeout" />
    </distribution>
  </runtime_given_failure>
</plps:observe_plp>
