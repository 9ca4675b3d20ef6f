"""The planning system, ROSPlan's pipeline, without ROS: the problem written from the knowledge base
(``problem``), plan dispatch as event-driven state machines (``dispatch``), replanning until the
goals hold (``supervisor``) and what it learns from failures that repeat (``repeated_failures``),
ROSPlan's simulated action (``simulated_action``) and the latest message of a topic (``inbox``);
``nodes/`` holds the thin rospy nodes over them.  Planning itself is the embedded planner's
(``plp_rosplan.planner``); plans are ``plp_rosplan.plans``.
"""
