"""The rospy nodes of the planning system; each is a thin layer over the pure ``planning`` modules."""
