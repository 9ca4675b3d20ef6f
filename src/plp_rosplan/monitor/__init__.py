"""PLP monitors and profile calibration: is each module performing as its PLP promises?

Pure core: ``distributions`` (runtime distribution math, shared by the whole code base),
``truth`` (three-valued conditions), ``estimate`` (the PLP's numbers for one run), ``tracker`` (one
execution, on the dispatcher's termination rules), ``monitor`` (every module, mutex and resource
conflicts), ``report`` (the report message fields), ``watch`` (which glue channels to follow),
``log`` (the JSON lines execution log), ``calibrate`` (statistics), ``rewrite`` (calibrated PLPs
into a new folder), ``plot`` and ``command`` (``plp calibrate``).  ROS edge: ``node``
(``rosrun plp_rosplan plp_monitor PLP_DIR``).
"""
