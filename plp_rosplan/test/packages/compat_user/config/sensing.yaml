topics:
    door_open:
        params:
            - wp2
        topic: /compat_test/door_wp2
        msg_type: std_msgs/Bool
        operation: msg.data == True
services:
    light_on:
        params:
            - '*'
        service: /compat_test/lights
        srv_type: std_srvs/Trigger
        time_between_calls: 0.5
functions:
    - $(find compat_user)/config/sensing_functions.py
