"""Which generated dispatchers listen for actions, seen from the ROS master.

A dispatcher runs alone as node ``<ns>/plp_<name>_dispatcher``, or inside a host node
``<ns>/plp_dispatchers`` that lists in its ``~dispatchers`` parameter the ones it runs once all of
them listen.  Either way a dispatcher is named here as the node it would be alone, so a caller
waits for the same names whichever way the launch file starts them.
"""

from __future__ import annotations

import rosgraph
import rospy


def listening_dispatchers(dispatch_topic: str, caller: str) -> dict[str, str]:
    """Each dispatcher whose node subscribes to ``dispatch_topic``, with the node it runs in
    (every subscriber counts as its own dispatcher too, so a plain action interface is listed)."""
    master = rosgraph.Master(caller)
    _, subscriptions, _ = master.getSystemState()
    names: dict[str, str] = {}
    for topic, nodes in subscriptions:
        if topic != dispatch_topic:
            continue
        for node in nodes:
            names[node] = node
            hosted = rospy.get_param(node + "/dispatchers", [])
            namespace = node.rsplit("/", 1)[0]
            names.update({f"{namespace}/{name}": node for name in hosted if isinstance(name, str)})
    return names
