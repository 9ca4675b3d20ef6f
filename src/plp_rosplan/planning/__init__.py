"""The planning system: problem, planner, plan text, Esterel graph, dispatch and replanning cores.

The embedded planner, for other tools: ``plp_rosplan.planning.plan_command.plan_files(domain,
problem, timeout=60.0, engine="", quiet_window=0.5) -> PlanningResult`` plans two PDDL files in this
process with the same portfolio the planner node runs, and never raises for bad input.  Of the
result, ``PlanningResult.outcome`` (``planners.Outcome``: plan found, no plan, timeout, crashed,
invalid input, not installed) says what happened, ``PlanningResult.plan`` holds POPF plan lines,
``PlanningResult.describe()`` the one log line (engine, time, route, why not the other engines),
``plan_command.EXIT_STATUS`` the exit status a command gives for it.

Planner modules: ``planners`` (the outcome and result types, the ``Planner`` protocol, the embedded
planner's client and the external-command planner), ``engine_registry`` (the engines and their
order per problem class, as data), ``portfolio`` (asks them in order), ``fast_downward`` (Fast
Downward on PDDL files), ``up_engines`` (tamer, aries, enhsp through unified-planning),
``cost_search`` (aries' cheapest plan), ``sequential_form`` and ``schedule`` (a temporal problem
planned classically, then given its concurrency back), ``forked`` (a search in a child process
killed at its deadline), ``embedded_worker`` (the node's planner process), ``plan_command`` (``rosrun
plp_rosplan plan``).
"""
