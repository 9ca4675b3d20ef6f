"""PLP monitors and profile calibration: is each module performing as its PLP promises?

Layer 4: the run rules it judges by (termination, estimates, distributions, wiring) are
:mod:`plp_rosplan.runs`, shared with the dispatchers; it imports nothing of ``plp_dispatcher``.

Pure core: ``tracker`` (one execution, on the dispatcher's termination rules), ``monitor`` (every
module, mutex and resource conflicts), ``execution_report`` (the report message fields), ``watch``
(which glue channels to follow), ``log`` (the JSON lines execution log), ``calibrate``
(statistics), ``rewrite`` (calibrated PLPs into a new folder), ``plot`` and ``calibrate_command``
(``plp calibrate``).  ROS edge: ``monitor_node`` (``rosrun plp_rosplan plp_monitor PLP_DIR``).
"""
