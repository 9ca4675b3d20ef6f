# The building of the two-robot coffee demo: plps/building.yaml with a bench in the lab, a shelf in
# the corridor, a table in the hall and two cups (cup_1 on the kitchen counter, cup_2 on the lab bench).  Every robot's
# modules read it as the ROS parameter /building; sim_fleet_world holds the robots in it.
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
  lab_bench:       {room: lab, min: [8.2, 0.2], max: [8.9, 1.3], height: 0.8}
  corridor_shelf:  {room: corridor, min: [4.0, 1.55], max: [5.0, 1.9], height: 0.9}
  hall_table:      {room: hall, min: [7.0, 5.4], max: [8.2, 5.95], height: 0.75}
objects:
  cup_1: {position: [2.2, 5.7], surface: kitchen_counter}
  cup_2: {position: [8.4, 0.75], surface: lab_bench}
