"""A seeded outage for the fleet demo: a module node whose first requests never get an answer in time.

``~stall_first`` (default 0) requests are held for ``~stall_seconds`` (default 60 s) and then
answered as failed, as a driver that has frozen would (the dispatcher's timeout ends the action
long before).  Set on one robot's node only, it makes that robot's module time out while the same
node of the other robot works.
"""

from __future__ import annotations

import rospy

from plp_rosplan.mock.ros_io import ModuleParams


class Stall:
    def __init__(self, params: ModuleParams) -> None:
        self.params = params
        self.stalled = 0

    def hold(self) -> bool:
        """True (after the hold) when this request was one of the stalled ones."""
        if self.stalled >= int(self.params.get("stall_first", 0)):
            return False
        self.stalled += 1
        seconds = float(self.params.get("stall_seconds", 60.0))
        rospy.logwarn("%s: stalling request %d for %.0f s", self.params.node, self.stalled, seconds)
        rospy.sleep(seconds)
        return True
