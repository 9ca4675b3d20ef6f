<?xml version="1.0"?>
<!-- The planning system for one PLP library, as `plp run` and the demo start it once the library is
     compiled and its dispatchers generated: the knowledge base (loading the compiled domain and the
     completed problem, or resuming its saved state), the planning system with the plan supervisor
     (interfaced_planning_system.launch; the supervisor waits for a call of
     /rosplan_plan_supervisor/supervise), and the generated dispatchers with the PLP monitor.
     The modules the dispatchers drive are not started here.  A planning-system node that dies is
     started again (interfaced_planning_system.launch's respawn default). -->
<launch>
  <arg name="domain_path" doc="the compiled domain (plp compile's domain.pddl)"/>
  <arg name="problem_path" doc="the problem the knowledge base loads when it has no saved state (plp compile's problem.pddl)"/>
  <arg name="generated_problem_path" doc="where the problem interface writes the problem of each planning attempt"/>
  <arg name="data_path" doc="the planner's data folder (ends with /)"/>
  <arg name="persist_path" doc="the SQLite file of the knowledge base's saved state; empty: memory only"/>
  <arg name="dispatchers_launch" doc="plp generate's dispatchers.launch"/>
  <arg name="monitor" default="true" doc="true: start plp_monitor on the library's PLPs"/>
  <arg name="monitor_log" doc="the monitor's JSON-lines log"/>
  <arg name="max_attempts" default="10" doc="planning attempts the supervisor makes before it gives up"/>
  <arg name="planner_timeout" default="60" doc="seconds the planner may take for one attempt"/>
  <arg name="service_wait" default="5" doc="seconds a dispatcher waits for its module's service or action server at each action"/>
  <arg name="dashboard" default="false" doc="true: also serve the live mission page (rosrun plp_rosplan dashboard) on 127.0.0.1"/>
  <arg name="dashboard_port" default="8765" doc="with dashboard, the page's TCP port"/>
  <arg name="load_tables" default="true"
       doc="false: the dispatchers do not load their glues' message tables at launch (plp run stores them itself before it asks for the goal, so that no action starts before they are in)"/>

  <include file="$(find plp_rosplan)/launch/interfaced_planning_system.launch">
    <arg name="domain_path" value="$(arg domain_path)"/>
    <arg name="problem_path" value="$(arg problem_path)"/>
    <arg name="autom_gen_problem_path" value="$(arg generated_problem_path)"/>
    <arg name="data_path" value="$(arg data_path)"/>
    <arg name="persist_path" value="$(arg persist_path)"/>
    <arg name="supervise" value="true"/>
    <arg name="supervisor_autostart" value="false"/>
    <arg name="max_attempts" value="$(arg max_attempts)"/>
    <arg name="planner_timeout" value="$(arg planner_timeout)"/>
    <!-- the planner reads the problem file the problem interface has written when its service
         answers; the problem topic may still carry the previous problem when planning starts -->
    <arg name="use_problem_topic" value="false"/>
    <arg name="dashboard" value="$(arg dashboard)"/>
    <arg name="dashboard_port" value="$(arg dashboard_port)"/>
  </include>

  <include file="$(arg dispatchers_launch)">
    <arg name="monitor" value="$(arg monitor)"/>
    <arg name="monitor_log" value="$(arg monitor_log)"/>
    <arg name="service_wait" value="$(arg service_wait)"/>
    <arg name="load_tables" value="false" unless="$(arg load_tables)"/>
  </include>
</launch>
