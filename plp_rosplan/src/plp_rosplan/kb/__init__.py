"""ROSPlan's knowledge base: a pure-Python core (items, state, matching, validation, loading,
SQLite persistence and message store, the firing of timed knowledge when due), a thin rospy node
(``kb_node``), and the typed client other nodes call it with (``kb_client``; its names, error and
retry rule, without rospy, in ``kb_services``).  ``plp load-table`` puts tables of messages into the
message store: ``load_table_command`` (the command), ``table_messages`` (a table's entries as
messages) and ``table_loader_client`` (the store's service)."""
