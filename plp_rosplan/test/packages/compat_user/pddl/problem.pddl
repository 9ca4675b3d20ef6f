(define (problem fetch_the_letter) (:domain parcel_courier)
(:objects
    wp0 wp1 wp2 - waypoint
    kenny - robot
    letter - parcel
)
(:init
    (robot_at kenny wp0)
    (parcel_at letter wp2)
    (door_open wp0) (door_open wp1)  (door_open wp2)
)
(:goal (and
    (carrying kenny letter)
    (visited wp1)
))
)
