; The two-robot coffee demo: the building of building.yaml, two robots, two cups, two destinations.
; robot1 starts in the lab beside cup_2, robot2 in the kitchen beside cup_1.  plp compile adds each
; robot's lock facts (free_arm robot1, idle_navigate robot2, ...) for every robot object.
(define (problem coffee_fleet)
  (:domain plp_domain)
  (:objects
    robot1 robot2 - robot
    lab corridor kitchen office hall - room
    cup_1 cup_2 - cup
    kitchen_counter office_desk lab_bench corridor_shelf hall_table - surface
  )
  (:init
    (robot_at robot1 lab) (hand_empty robot1)
    (robot_at robot2 kitchen) (hand_empty robot2)
    (connected lab corridor) (connected corridor lab)
    (connected kitchen corridor) (connected corridor kitchen)
    (connected corridor hall) (connected hall corridor)
    (connected hall office) (connected office hall)
    (cup_in cup_1 kitchen) (cup_in cup_2 lab)
    (surface_in kitchen_counter kitchen) (surface_in office_desk office)
    (surface_in lab_bench lab) (surface_in corridor_shelf corridor) (surface_in hall_table hall)
  )
  (:goal (and
    (cup_on cup_1 corridor_shelf)
    (cup_on cup_2 hall_table)
  ))
)
