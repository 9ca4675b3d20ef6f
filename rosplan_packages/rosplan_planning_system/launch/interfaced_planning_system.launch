<?xml version="1.0"?>
<!-- ROSPlan's interfaced planning system (same path and arguments), run by plp_rosplan. The default
     planner_command is ROSPlan's; the planner interface recognises this package's common/bin/popf and
     plans with the embedded planner. plp_rosplan's own arguments (planner_timeout, supervise,
     persist_path, ...) are those of $(find plp_rosplan)/launch/interfaced_planning_system.launch.
     Unlike ROSPlan, a planning_server_params request may name only "embedded", this planner_command
     or a common/bin wrapper; that file's allow_request_planner_commands:=true runs any request's
     command through the shell, as ROSPlan does. -->
<launch>
  <arg name="domain_path"            default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"
       doc="PDDL domain file (.pddl) of the knowledge base and the planner; default: the turtlebot test domain."/>
  <arg name="problem_path"           default=""
       doc="PDDL problem file whose objects, facts, goals and metric the knowledge base starts with; empty: it starts empty."/>
  <!-- Unlike ROSPlan, whose defaults write into its package's test/pddl/turtlebot/. -->
  <arg name="data_path"              default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/plp_rosplan/')"
       doc="Folder the planner writes plan.pddl to; default: $ROS_HOME/plp_rosplan/ (~/.ros/plp_rosplan/ when ROS_HOME is unset), not the package, which may be read-only."/>
  <arg name="autom_gen_problem_path" default="$(arg data_path)problem.pddl"
       doc="File (.pddl) the problem interface writes the generated problem to and the planner plans; default: problem.pddl in data_path."/>
  <arg name="use_problem_topic"      default="true"
       doc="true: the planner plans the problem the problem interface published (writing it to autom_gen_problem_path first); false: it reads autom_gen_problem_path."/>
  <arg name="planner_command"        default="timeout 10 $(find rosplan_planning_system)/common/bin/popf DOMAIN PROBLEM"
       doc="Shell command with DOMAIN and PROBLEM placeholders whose output is in POPF or FF format; the default, ROSPlan's, names this package's common/bin/popf, which the embedded planner answers within 10 s; embedded: the embedded planner."/>
  <arg name="planner_interface"      default="popf_planner_interface"
       doc="Planner interface executable: popf_planner_interface (ROSPlan's name) or planner_interface, the same node."/>

  <!-- beyond ROSPlan: plp_rosplan's own file restarts dead nodes and gives each action a deadline -->
  <arg name="respawn"                default="false"
       doc="true: roslaunch starts a planning-system node again after it died (the knowledge base only with persist_path); false: a dead node stays dead, as in ROSPlan."/>
  <arg name="action_deadline_factor" default="0"
       doc="Positive: an action without final feedback after max(duration x this factor, duration + 10 s) is reported ACTION_FAILED and ends the dispatch; 0: no such deadline, as in ROSPlan."/>

  <include file="$(find plp_rosplan)/launch/interfaced_planning_system.launch" pass_all_args="true"/>
</launch>
