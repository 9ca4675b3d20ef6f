#!/usr/bin/env python3
"""A module written the way a student writes one, for the monitor's rostest: on a command on
/toy_fetch/cmd it works ``~duration`` seconds, then publishes ``~result`` on /toy_fetch/result."""

import threading

import rospy
from std_msgs.msg import String


def main():
    rospy.init_node("toy_fetch")
    duration = float(rospy.get_param("~duration", 2.0))
    result = rospy.get_param("~result", "done")
    publisher = rospy.Publisher("/toy_fetch/result", String, queue_size=10)

    def work(command):
        rospy.sleep(duration)
        rospy.loginfo(f"toy_fetch: fetched {command.data}: {result}")
        publisher.publish(String(result))

    rospy.Subscriber(
        "/toy_fetch/cmd", String, lambda command: threading.Thread(target=work, args=(command,)).start()
    )
    rospy.spin()


if __name__ == "__main__":
    main()
