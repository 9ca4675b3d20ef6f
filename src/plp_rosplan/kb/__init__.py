"""ROSPlan's knowledge base: a pure-Python core (items, state, matching, validation, loading,
SQLite persistence and message store, the firing of timed knowledge when due), a thin rospy node
(``kb_node``), and the typed client other nodes call it with (``kb_client``; its names, error and
retry rule, without rospy, in ``kb_services``)."""
