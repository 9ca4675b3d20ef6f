"""One run of a PLP library against its goal, as ``plp run`` and the demo make it:
``preparation`` (the run's files, compiling and generating through ``plp compile`` and
``plp generate``, the dispatchers to wait for), ``outcome`` (exit statuses, the verdict, where the
knowledge base starts from), ``ros_session`` (the launched system, the recorder of the story, the
goal request, the report), ``run_command`` (the command line) and ``run_node`` (the run itself)."""
