topics:
    door_open:
        params:
            - wp2
        topic: /compat_test/door_wp2
        msg_type: std_msgs/Bool
        operation: msg.data == True
