"""PLP action interfaces: one dispatcher per PLP, speaking ROSPlan's action-interface protocol to
the plan dispatcher and the PLP's glue channels to a module that knows nothing about planning.

Layer 4: above ``runs`` (the run rules it shares with the monitor: wiring, values, termination,
timeouts, message types), ``compiler`` (how a PLP was compiled: ``compiler.mapping``, assumptions) and
``planning`` (plan actions, effect updates); it imports nothing of ``monitor``.

Generating (``plp generate``): ``generate_command`` (the subcommand), ``codegen`` (checks every
PLP and glue file, writes the dispatcher files and the launch file from ``templates/``).

Running (pure core, no rospy): ``configure`` (from a generated file's settings to everything the
runtime needs), ``runtime.DispatcherRuntime`` (the protocol: dispatch, feedback, effects, cancel,
replanning requests), ``resolution`` (where each execution parameter's value comes from),
``triggering`` (building and sending trigger and stop messages), ``kb_facts`` and ``kb_writes``
(deciding and writing facts), ``observation`` (what a sensing module's answer says),
``assumption_revision`` (PO mode), ``goal_gate`` (goals on their way to an action server).

ROS edge: ``dispatcher_node`` (the ports over rospy and actionlib; a generated file run alone calls
``dispatcher_node.run_dispatcher``).
"""
