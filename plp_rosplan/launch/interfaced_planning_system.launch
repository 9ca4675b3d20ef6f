<?xml version="1.0"?>
<!-- ROSPlan's interfaced planning system, with ROSPlan's arguments: a ROSPlan launch file works after
     changing the package name to plp_rosplan. The default planner is the embedded one (no binary);
     planner_command:="timeout 10 /path/popf DOMAIN PROBLEM" runs an external planner instead.
     supervise:=true adds the plan supervisor, which replans until the goals hold. It waits for a call
     of /rosplan_plan_supervisor/supervise, so that a launch file can bring its action interfaces up
     first; supervisor_autostart:=true makes it start at once instead, as soon as the planning
     services answer (for systems whose action interfaces are surely up by then). -->
<launch>
  <arg name="domain_path"            default="$(find plp_rosplan)/test/fixtures/pddl/turtlebot/domain.pddl"
       doc="PDDL domain file (.pddl) of the knowledge base and the planner; default: the turtlebot test domain."/>
  <arg name="problem_path"           default=""
       doc="PDDL problem file whose objects, facts, goals and metric the knowledge base starts with; empty: it starts empty."/>
  <arg name="data_path"              default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/plp_rosplan/')"
       doc="Folder the planner writes plan.pddl to; default: $ROS_HOME/plp_rosplan/ (~/.ros/plp_rosplan/ when ROS_HOME is unset), not the package, which may be read-only."/>
  <arg name="autom_gen_problem_path" default="$(arg data_path)problem.pddl"
       doc="File (.pddl) the problem interface writes the generated problem to and the planner plans; default: problem.pddl in data_path."/>
  <arg name="use_problem_topic"      default="true"
       doc="true: the planner plans the problem the problem interface published (writing it to autom_gen_problem_path first); false: it reads autom_gen_problem_path."/>
  <arg name="planner_command"        default="embedded"
       doc="embedded (or empty): the embedded planner, no binary needed; else a shell command with DOMAIN and PROBLEM placeholders whose output is in POPF or FF format (ROSPlan's common/bin/popf and ff commands are planned by the embedded planner too)."/>
  <arg name="planner_interface"      default="popf_planner_interface"
       doc="Planner interface executable: popf_planner_interface (ROSPlan's name) or planner_interface, the same node."/>
  <!-- beyond ROSPlan -->
  <arg name="planner_timeout"        default="60"
       doc="Seconds a planner run may take; a longer one is stopped and reported as a timeout."/>
  <arg name="allow_request_planner_commands" default="false"
       doc="false: a planning_server_params request or start_planning goal may name only embedded, this planner_command or a common/bin wrapper, other commands are refused; true: any command runs through the shell as in ROSPlan (whoever can call the service runs programs as this node's user)."/>
  <arg name="parsing_interface"      default="pddl_esterel_plan_parser"
       doc="Parser executable: pddl_esterel_plan_parser (publishes an EsterelPlan) or pddl_simple_plan_parser (a CompletePlan); the dispatcher must take the same kind."/>
  <arg name="plan_dispatcher"        default="pddl_esterel_plan_dispatcher"
       doc="Dispatcher executable: pddl_esterel_plan_dispatcher (concurrent, takes an EsterelPlan) or pddl_simple_plan_dispatcher (one action after the other, a CompletePlan); pair it with the parser."/>
  <arg name="supervise"              default="false"
       doc="true: also start the plan supervisor (rosplan_plan_supervisor), which replans until the goals hold."/>
  <arg name="max_attempts"           default="10"
       doc="With supervise, how many problem, plan, parse and dispatch attempts the supervisor makes at most."/>
  <arg name="same_failure_limit"     default="2"
       doc="With supervise, after this many identical failures in a row of one grounded action its module is out of service for the run, so the next plan does without it (or the supervisor stops, saying why); 0: retry every failure."/>
  <arg name="supervisor_autostart"   default="false"
       doc="With supervise, true: the supervisor starts as soon as the planning services answer; false: it waits for a call of /rosplan_plan_supervisor/supervise."/>
  <arg name="persist_path"           default=""
       doc="SQLite file keeping the knowledge base's state across restarts (each accepted change is committed before the answer; a saved state is resumed instead of loading problem_path); empty: memory only, as in ROSPlan."/>
  <arg name="respawn"                default="true"
       doc="true: roslaunch starts a planning-system node again respawn_delay seconds after it died (the knowledge base only with persist_path, so that it comes back with its state, not the initial problem's); false: a dead node stays dead, as in ROSPlan."/>
  <arg name="respawn_delay"          default="1"
       doc="With respawn, seconds roslaunch waits before it starts a dead node again."/>
  <!-- The deadline of an action: max(duration x action_deadline_factor, duration +
       action_deadline_margin).  A planned duration is a PLP's expected runtime, in whole seconds:
       the demo's slowest normal runs take up to 1.9 times it (carry_cup_level: 3-30 s, planned 16 s;
       navigate: 2-7 s, planned 4 s), and a PLP dispatcher reports its own timeout by the 0.99
       quantile of the runtime plus 2 s: for each of the demo's PLPs within 2.3 times the duration or
       within 3 s beyond it.  Three times the duration, and at least 10 s beyond it (a module whose service
       is still coming up is waited for, a loaded machine lags), comes only after an action
       interface had every chance to answer, so the deadline fires on an interface that is gone,
       not on a slow run. -->
  <arg name="action_deadline_factor" default="3"
       doc="Positive: an action without final feedback (achieved or failed) after max(duration x this factor, duration + action_deadline_margin) seconds is reported ACTION_FAILED and ends the dispatch, so that the supervisor plans again; 0: no such deadline, as in ROSPlan."/>
  <arg name="action_deadline_margin" default="10"
       doc="With action_deadline_factor, the least seconds an action is given beyond its planned duration."/>
  <arg name="supervisor_state_path"  default="$(eval arg('persist_path') + '.supervisor.json' if arg('persist_path') else '')"
       doc="With supervise, JSON file where the supervisor keeps its run (attempts, what it learned) so that a restarted supervisor goes on with it; default: beside persist_path (its name plus .supervisor.json), none without persist_path."/>
  <arg name="dashboard"              default="false"
       doc="true: also serve the live mission page (rosrun plp_rosplan dashboard: plan, Esterel graph, knowledge base, modules, supervisor) at http://127.0.0.1:dashboard_port/, this computer only."/>
  <arg name="dashboard_port"         default="8765"
       doc="With dashboard, the page's TCP port."/>

  <node if="$(arg dashboard)" name="plp_dashboard" pkg="plp_rosplan" type="dashboard" output="screen"
        args="--port $(arg dashboard_port)" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"/>

  <!-- A knowledge base without persist_path would come back with problem_path's initial state, and
       every later plan would start from a world that is not there: it is not started again. -->
  <node name="rosplan_knowledge_base" pkg="plp_rosplan" type="knowledgeBase" output="screen"
        respawn="$(eval arg('respawn') and arg('persist_path') != '')" respawn_delay="$(arg respawn_delay)">
    <param name="domain_path" value="$(arg domain_path)"/>
    <param name="problem_path" value="$(arg problem_path)"/>
    <param name="use_unknowns" value="false"/>
    <param name="persist_path" value="$(arg persist_path)"/>
  </node>

  <include file="$(find plp_rosplan)/launch/includes/problem_interface.launch">
    <arg name="respawn"           value="$(arg respawn)"/>
    <arg name="respawn_delay"     value="$(arg respawn_delay)"/>
    <arg name="knowledge_base" value="rosplan_knowledge_base"/>
    <arg name="domain_path"    value="$(arg domain_path)"/>
    <arg name="problem_path"   value="$(arg autom_gen_problem_path)"/>
    <arg name="problem_topic"  value="problem_instance"/>
  </include>

  <include file="$(find plp_rosplan)/launch/includes/planner_interface.launch">
    <arg name="respawn"           value="$(arg respawn)"/>
    <arg name="respawn_delay"     value="$(arg respawn_delay)"/>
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
    <arg name="respawn"           value="$(arg respawn)"/>
    <arg name="respawn_delay"     value="$(arg respawn_delay)"/>
    <arg name="knowledge_base"    value="rosplan_knowledge_base"/>
    <arg name="planner_topic"     value="/rosplan_planner_interface/planner_output"/>
    <arg name="plan_topic"        value="complete_plan"/>
    <arg name="parsing_interface" value="$(arg parsing_interface)"/>
  </include>

  <include file="$(find plp_rosplan)/launch/includes/dispatch_interface.launch">
    <arg name="respawn"           value="$(arg respawn)"/>
    <arg name="respawn_delay"     value="$(arg respawn_delay)"/>
    <arg name="action_deadline_factor" value="$(arg action_deadline_factor)"/>
    <arg name="action_deadline_margin" value="$(arg action_deadline_margin)"/>
    <arg name="knowledge_base"        value="rosplan_knowledge_base"/>
    <arg name="plan_topic"            value="/rosplan_parsing_interface/complete_plan"/>
    <arg name="action_dispatch_topic" value="action_dispatch"/>
    <arg name="action_feedback_topic" value="action_feedback"/>
    <arg name="plan_dispatcher"       value="$(arg plan_dispatcher)"/>
  </include>

  <node if="$(arg supervise)" name="rosplan_plan_supervisor" pkg="plp_rosplan" type="plan_supervisor"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" output="screen">
    <param name="max_attempts" value="$(arg max_attempts)"/>
    <param name="same_failure_limit" value="$(arg same_failure_limit)"/>
    <param name="autostart" value="$(arg supervisor_autostart)"/>
    <param name="state_path" value="$(arg supervisor_state_path)"/>
    <!-- one value per launch: a supervisor started again by this launch goes on with the run its
         state file holds, one started by a later launch does not -->
    <param name="launch_id" value="$(anon launch)"/>
  </node>
</launch>
