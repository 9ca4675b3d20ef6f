# Where each sensed predicate or function comes from.
topics:
  # (door_open ?wp): true for office while /office_door/open says so
  door_open:
    params:
      - office
    topic: /office_door/open
    msg_type: std_msgs/Bool
    operation: msg.data
  # (battery_level ?v): a function, the charge published on /battery
  battery_level:
    params:
      - '*'
    topic: /battery
    msg_type: std_msgs/Float32
    operation: msg.data * 100
