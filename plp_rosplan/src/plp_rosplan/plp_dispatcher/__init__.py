"""PLP dispatchers: one per PLP, speaking ROSPlan's action-interface protocol to the plan dispatcher
and the PLP's glue channels to a module that knows nothing about planning.  (ROSPlan's own plan
dispatcher, which sends the plan's actions to them, is ``plp_rosplan.planning.dispatch``.)

Above ``runs`` (the run rules it shares with the monitor: wiring, values, termination, timeouts,
message types), ``compiler`` (how a PLP was compiled: ``compiler.mapping``, assumptions) and ``plans`` (plan
actions, effect updates); it imports nothing of ``monitor``.  The files that configure it are
written by ``plp_rosplan.generator``.

Pure core, no rospy: ``configure`` (from a generated file's settings to everything the runtime
needs), ``runtime`` (``DispatcherRuntime``, the protocol: dispatch, feedback, effects, cancel,
replanning requests), ``resolution`` (where each execution parameter's value comes from),
``triggering`` (building and sending trigger and stop messages), ``kb_facts`` and ``kb_writes``
(deciding and writing facts), ``observation`` (what a sensing module's answer says),
``assumption_revision`` (PO mode), ``goal_gate`` (goals on their way to an action server),
``fleet_dispatch`` (one dispatcher per robot for a per-robot PLP).

ROS edge: ``ros_ports`` (the runtime's ports over rospy, actionlib and the KB services),
``dispatcher_node`` (a generated file run alone calls ``dispatcher_node.run_dispatcher``, the host
of several ``dispatcher_node.run_hosted_files``), ``dispatchers_client`` (which dispatchers
listen, seen from the master).
"""
