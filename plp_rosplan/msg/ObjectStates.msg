# The simulated world's ground truth about its movable objects (like gazebo_msgs/ModelStates),
# published by sim_world on /sim_world/objects. Perception modules read it to simulate a camera.
string[] name
geometry_msgs/Pose[] pose   # in the map frame
string[] support            # the surface it rests on, "floor", or "gripper" while held
