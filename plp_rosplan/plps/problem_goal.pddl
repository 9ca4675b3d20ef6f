; The coffee-delivery demo: the building as sim_world starts it (plps/building.yaml) and the goal.
; Load it into the knowledge base after the domain compiled from this folder (plp compile plps);
; the compiler's own bookkeeping facts (free_<resource>, idle_<plp>, total-cost) come from its
; problem_template.pddl.
;
;   kitchen --office_door-- office      the door is closed; office_door_button (kitchen) opens it
;      |                      |
;   corridor ---- hall -------+         passages are always open
;      |
;     lab                               the robot starts here, localisation unknown
(define (problem coffee_delivery)
  (:domain plp_domain)
  (:objects
    lab corridor kitchen office hall - room
    office_door - door
    office_door_button - button
    coffee_cup - cup
    kitchen_counter office_desk - surface
  )
  (:init
    (robot_at lab)
    (hand_empty)
    (connected lab corridor) (connected corridor lab)
    (connected kitchen corridor) (connected corridor kitchen)
    (connected corridor hall) (connected hall corridor)
    (connected hall office) (connected office hall)
    (door_between office_door kitchen office) (door_between office_door office kitchen)
    (button_in office_door_button kitchen)
    (button_of office_door_button office_door)
    (cup_in coffee_cup kitchen)
    (surface_in kitchen_counter kitchen)
    (surface_in office_desk office)
  )
  (:goal (and
    (cup_on coffee_cup office_desk)
  ))
)
