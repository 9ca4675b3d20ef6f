"""How a node program of the package starts: forked from a process that has already imported rospy.

A robot's planning system is about ten Python node processes started at once, and each spends most
of its start-up importing the same modules (rospy, the message classes, the package).  On a small
machine these imports, not the nodes' own work, decide when the first action is dispatched.  A node
script therefore asks a fork server (:mod:`.fork_server`) to fork a process that already holds those
modules; the forked process takes over the script's arguments, environment, working folder and
standard streams, so it is the same node the script would have been.  The script
(:mod:`.starter`) stays the process roslaunch started: it forwards signals to the node and exits
with the node's status.  Without a usable fork server the script runs the node itself.
"""
