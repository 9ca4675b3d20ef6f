"""The embedded planner: plans a PDDL domain and problem with the engines installed from PyPI, chosen
from the problem's features, and says what happened.  It knows nothing of ROS or of the knowledge
base, so it can be used alone.

For other tools, one function: ``plp_rosplan.planner.plan_command.plan_files(domain, problem,
timeout=60.0, engine="", quiet_window=0.5) -> PlanningResult`` plans two PDDL files in this process
with the same portfolio the planner node runs, and never raises for bad input.  Of the result,
``PlanningResult.outcome`` (``backends.Outcome``: plan found, no plan, timeout, crashed, invalid
input, not installed) says what happened, ``PlanningResult.plan`` holds POPF plan lines,
``PlanningResult.describe()`` the one log line (engine, time, route, why not the other engines),
``plan_command.EXIT_STATUS`` the exit status a command gives for it.

Modules: ``backends`` (the outcome and result types, the ``Planner`` protocol, the client of the planner
node's worker and the external-command planner), ``engine_registry`` (the engines and their order per
problem class, as data), ``portfolio`` (asks them in order), ``determinisation`` (PPDDL's probabilistic
effects made one action per outcome), ``static_folding`` (static functions folded into the model before
the engines are chosen), ``canonical_pddl`` (the user's PDDL in the plain dialect every engine reads),
``fast_downward`` (Fast Downward on PDDL files), ``integer_costs`` (fractional action costs made
integers for it), ``enhsp`` (ENHSP on PDDL files), ``up_engines`` (tamer, aries, enhsp through unified-
planning), ``cost_search`` (aries' cheapest plan), ``sequential_form`` and ``schedule`` (a temporal
problem planned classically, then given its concurrency back), ``forked`` (a search in a child process
killed at its deadline), ``embedded_worker`` (the planner node's planning process), ``plan_command``
(``rosrun plp_rosplan plan``), ``binary_commands`` and ``binary_wrapper`` (ROSPlan's planner programs
common/bin/popf, Metric-FF and ff: recognising their command lines, and the programs themselves).
"""
