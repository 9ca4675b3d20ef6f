"""The simulated service robot: a building world and one module node per capability.

The modules are written like ordinary ROS nodes (their own topics, services and actions) and know
nothing about planning; the pure logic they share (map, physics, motion, perception, arm) lives in
plain-Python modules here so it is tested without a ROS master.  The ``*_node.py`` files are the thin
rospy edges.
"""
