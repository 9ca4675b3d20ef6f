# The building of the coffee-delivery demo: the map every simulated module reads (as the ROS
# parameter /building) and the world the initial state in problem_goal.pddl describes.
# Metres in the map frame; rooms are rectangles meeting along walls, openings are gaps in a wall.
#
#   y=6 +-----------+-----------+-----------+
#       |  kitchen  |  office   |   hall    |
#       |  counter  D   desk    P           |
#       |           |           |           |
#   y=3 +----P------+-----------+-------P---+
#       |                corridor           |
# y=1.5 +-----------------------+-------P---+
#                               |    lab    |
#   y=0                         +-----------+
#       x=0         3           6           9
#   P: passage (always open)   D: office_door, opened by the button beside it in the kitchen
frame: map
rooms:
  lab:      {min: [6, 0], max: [9, 1.5], waypoint: [7.5, 0.75, 1.5708]}
  corridor: {min: [0, 1.5], max: [9, 3], waypoint: [4.5, 2.25, 3.1416]}
  kitchen:  {min: [0, 3], max: [3, 6], waypoint: [2.2, 4.8, 1.5708]}
  office:   {min: [3, 3], max: [6, 6], waypoint: [4.4, 4.5, 1.5708]}
  hall:     {min: [6, 3], max: [9, 6], waypoint: [7.5, 4.5, 3.1416]}
passages:
  lab_corridor:     {rooms: [lab, corridor], from: [7, 1.5], to: [8, 1.5]}
  kitchen_corridor: {rooms: [kitchen, corridor], from: [1, 3], to: [2, 3]}
  corridor_hall:    {rooms: [corridor, hall], from: [7.5, 3], to: [8.5, 3]}
  hall_office:      {rooms: [hall, office], from: [6, 4.5], to: [6, 5.5]}
doors:
  office_door: {rooms: [kitchen, office], from: [3, 4], to: [3, 5], open: false, opening_time: 1.0}
buttons:
  office_door_button: {door: office_door, room: kitchen, position: [2.95, 5.2, 1.1]}
surfaces:
  kitchen_counter: {room: kitchen, min: [0.3, 5.4], max: [2.8, 6.0], height: 0.9}
  office_desk:     {room: office, min: [3.4, 5.2], max: [5.0, 5.9], height: 0.75}
objects:
  coffee_cup: {position: [2.2, 5.7], surface: kitchen_counter}
