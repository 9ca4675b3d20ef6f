; A parcel courier: drive between waypoints (doors must be open), pick parcels up.
(define (domain parcel_courier)

(:requirements :strips :typing :durative-actions)

(:types
	waypoint
	robot
	parcel
)

(:predicates
	(robot_at ?v - robot ?wp - waypoint)
	(parcel_at ?p - parcel ?wp - waypoint)
	(carrying ?v - robot ?p - parcel)
	(door_open ?wp - waypoint)
	(visited ?wp - waypoint)
	(light_on ?wp - waypoint)
)

;; Move to any waypoint whose door is open
(:durative-action goto_waypoint
	:parameters (?v - robot ?from ?to - waypoint)
	:duration ( = ?duration 2)
	:condition (and
		(at start (robot_at ?v ?from))
		(at start (door_open ?to)))
	:effect (and
		(at start (not (robot_at ?v ?from)))
		(at end (robot_at ?v ?to))
		(at end (visited ?to)))
)

;; Pick a parcel up where the robot is
(:durative-action pick_parcel
	:parameters (?v - robot ?p - parcel ?wp - waypoint)
	:duration ( = ?duration 1)
	:condition (and
		(over all (robot_at ?v ?wp))
		(at start (parcel_at ?p ?wp)))
	:effect (and
		(at start (not (parcel_at ?p ?wp)))
		(at end (carrying ?v ?p)))
)
)
