"""ROSPlan's knowledge base: a pure-Python core (items, state, matching, validation, loading,
SQLite persistence and message store) and a thin rospy node."""
