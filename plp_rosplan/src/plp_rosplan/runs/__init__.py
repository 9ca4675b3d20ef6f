"""What a PLP run means, without ROS: the rules the dispatchers and the monitor share.

Layer 2: imports only ``plp``, ``pddl`` and itself; ``plp_dispatcher`` and ``monitor`` sit above
it, and the compiler needs nothing from it (a PLP's numbers for planning are in the PLP model and
its kind profiles, :mod:`plp_rosplan.plp.kinds`).

* ``wiring.wire(plp, glue) -> Wiring``: which channels trigger, stop and feed a module;
* ``transports.transport(channel) -> Transport``: what a channel kind means (the part a trigger
  writes, the answer, streaming, visibility to a monitor, stopping, its classes, sending through
  the module's port), one module per kind: ``topic_transport``, ``service_transport``,
  ``action_transport`` (base and port protocol: ``channel_transport``);
* ``message_types``: the genpy classes behind glue channels, field types, value conversion;
* ``values.ParameterValues``: the parameter, constant and variable values a run's conditions see;
* ``truth``: three-valued conditions (holds, fails, undecided with the reason), ``NoFacts``;
* ``termination.RunMonitor``: when and how a run ends, per PLP kind (failure modes, termination
  conditions, goals, module answers, timeouts, progress measures, the maintained condition), with
  what each kind states read from its profile (:mod:`plp_rosplan.plp.kinds`);
* ``timeouts.TimeoutPolicy``: how long a run may take (the quantile, margin, floor, default);
* ``distributions``: runtime distributions as numbers (scipy, loaded when first needed), mixtures,
  fitting;
* ``run_estimate.estimate_run(plp, env, world) -> RunEstimate``: what a PLP promises for one run.
"""
