<?xml version="1.0"?>
<!-- ROSPlan's interfaced planning system, with ROSPlan's arguments: a ROSPlan launch file works after
     changing the package name to plp_rosplan. The default planner is the embedded one (no binary);
     planner_command:="timeout 10 /path/popf DOMAIN PROBLEM" runs an external planner instead.
     supervise:=true adds the plan supervisor, which replans until the goals hold. It waits for a call
     of /rosplan_plan_supervisor/supervise, so that a launch file can bring its action interfaces up
     first; supervisor_autostart:=true makes it start at once instead, as soon as the planning
     services answer (for systems whose action interfaces are surely up by then). -->
<launch>
  <arg name="domain_path"            default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"/>
  <arg name="problem_path"           default=""/>
  <!-- What the planning system writes (the generated problem, the planner's plan.pddl) goes to a
       data folder, $ROS_HOME/plp_rosplan/ (~/.ros/plp_rosplan/ when ROS_HOME is unset), never into
       the package, which may be read-only. -->
  <arg name="data_path"              default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/plp_rosplan/')"/>
  <arg name="autom_gen_problem_path" default="$(arg data_path)problem.pddl"/>
  <arg name="use_problem_topic"      default="true"/>
  <arg name="planner_command"        default="embedded"/>
  <arg name="planner_interface"      default="popf_planner_interface"/>
  <!-- beyond ROSPlan -->
  <arg name="planner_timeout"        default="60"/>
  <!-- true: a planning_server_params request may carry any planner_command, run through the shell as
       in ROSPlan; false: only "embedded", planner_command above and the common/bin wrappers -->
  <arg name="allow_request_planner_commands" default="false"/>
  <arg name="parsing_interface"      default="pddl_esterel_plan_parser"/>
  <arg name="plan_dispatcher"        default="pddl_esterel_plan_dispatcher"/>
  <arg name="supervise"              default="false"/>
  <arg name="max_attempts"           default="10"/>
  <!-- identical failures of one action in a row after which its module is out of service for the run -->
  <arg name="same_failure_limit"     default="2"/>
  <arg name="supervisor_autostart"   default="false"/>
  <!-- SQLite file keeping the KB state across restarts; empty = memory only (ROSPlan's behaviour). -->
  <arg name="persist_path"           default=""/>

  <node name="rosplan_knowledge_base" pkg="plp_rosplan" type="knowledgeBase" respawn="false" output="screen">
    <param name="domain_path" value="$(arg domain_path)"/>
    <param name="problem_path" value="$(arg problem_path)"/>
    <param name="use_unknowns" value="false"/>
    <param name="persist_path" value="$(arg persist_path)"/>
  </node>

  <include file="$(find plp_rosplan)/launch/includes/problem_interface.launch">
    <arg name="knowledge_base" value="rosplan_knowledge_base"/>
    <arg name="domain_path"    value="$(arg domain_path)"/>
    <arg name="problem_path"   value="$(arg autom_gen_problem_path)"/>
    <arg name="problem_topic"  value="problem_instance"/>
  </include>

  <include file="$(find plp_rosplan)/launch/includes/planner_interface.launch">
    <arg name="use_problem_topic" value="$(arg use_problem_topic)"/>
    <arg name="problem_topic"     value="/rosplan_problem_interface/problem_instance"/>
    <arg name="planner_topic"     value="planner_output"/>
    <arg name="domain_path"       value="$(arg domain_path)"/>
    <arg name="problem_path"      value="$(arg autom_gen_problem_path)"/>
    <arg name="data_path"         value="$(arg data_path)"/>
    <arg name="planner_command"   value="$(arg planner_command)"/>
    <arg name="planner_interface" value="$(arg planner_interface)"/>
    <arg name="planner_timeout"   value="$(arg planner_timeout)"/>
    <arg name="allow_request_planner_commands" value="$(arg allow_request_planner_commands)"/>
  </include>

  <include file="$(find plp_rosplan)/launch/includes/parsing_interface.launch">
    <arg name="knowledge_base"    value="rosplan_knowledge_base"/>
    <arg name="planner_topic"     value="/rosplan_planner_interface/planner_output"/>
    <arg name="plan_topic"        value="complete_plan"/>
    <arg name="parsing_interface" value="$(arg parsing_interface)"/>
  </include>

  <include file="$(find plp_rosplan)/launch/includes/dispatch_interface.launch">
    <arg name="knowledge_base"        value="rosplan_knowledge_base"/>
    <arg name="plan_topic"            value="/rosplan_parsing_interface/complete_plan"/>
    <arg name="action_dispatch_topic" value="action_dispatch"/>
    <arg name="action_feedback_topic" value="action_feedback"/>
    <arg name="plan_dispatcher"       value="$(arg plan_dispatcher)"/>
  </include>

  <node if="$(arg supervise)" name="rosplan_plan_supervisor" pkg="plp_rosplan" type="plan_supervisor"
        respawn="false" output="screen">
    <param name="max_attempts" value="$(arg max_attempts)"/>
    <param name="same_failure_limit" value="$(arg same_failure_limit)"/>
    <param name="autostart" value="$(arg supervisor_autostart)"/>
  </node>
</launch>
