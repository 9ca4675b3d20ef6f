"""What the rostest clients that compile PLPs and launch generated dispatchers share."""

import os
import shutil
import subprocess
import sys
import tempfile
import time
import traceback
import unittest

import roslaunch
import rospy

from plp_rosplan.plp_dispatcher.dispatchers_client import listening_dispatchers

DISPATCH_TOPIC = "/rosplan_plan_dispatcher/action_dispatch"
PLANNING_LAUNCH = os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "..", "launch", "interfaced_planning_system.launch"
)


def plp(*arguments):
    """Runs the plp command; returns its output, failing the test on a non-zero exit."""
    completed = subprocess.run(
        [sys.executable, "-m", "plp_rosplan.cli", *arguments], capture_output=True, text=True
    )
    if completed.returncode != 0:
        raise AssertionError(f"plp {' '.join(arguments)} failed:\n{completed.stdout}{completed.stderr}")
    return completed.stdout


class GeneratedSystemTestCase(unittest.TestCase):
    """Starts a system once per class in ``start()`` (subclasses set ``launch`` to their
    ROSLaunchParent) in a fresh work folder, and stops it after the last test."""

    # rostest --text reports an error raised in setUpClass as a pass: it is kept and raised by
    # every test instead.
    setup_error = None
    launch = None
    work = ""
    work_prefix = "plp_rosplan_test_"

    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.mkdtemp(prefix=cls.work_prefix)
        try:
            cls.start()
        except Exception:
            cls.setup_error = traceback.format_exc()

    @classmethod
    def start(cls):
        raise AssertionError(f"{cls.__name__} must define start()")

    def setUp(self):
        if self.setup_error:
            self.fail(f"set-up failed:\n{self.setup_error}")

    @classmethod
    def tearDownClass(cls):
        if cls.launch is not None:
            cls.launch.shutdown()
        if cls.work:
            shutil.rmtree(cls.work, ignore_errors=True)

    @classmethod
    def launch_system(cls, domain, problem, dispatchers_launch):
        """Starts the planning system (embedded planner) on ``domain`` and ``problem`` with the
        generated ``dispatchers_launch`` as written (no argument)."""
        planning = [
            PLANNING_LAUNCH,
            f"domain_path:={domain}",
            f"problem_path:={problem}",
            f"autom_gen_problem_path:={os.path.join(cls.work, 'problem.pddl')}",
            f"data_path:={cls.work}/",
        ]
        roslaunch.configure_logging(rospy.get_param("/run_id"))
        cls.launch = roslaunch.parent.ROSLaunchParent(
            rospy.get_param("/run_id"), [(planning[0], planning[1:]), dispatchers_launch], is_core=False
        )
        cls.launch.start()

    @classmethod
    def wait_for_dispatchers(cls, publisher, count, caller, timeout=60.0):
        """``count`` generated dispatchers (``/plp_<name>_dispatcher``, each alone or in one
        host node) listen to action_dispatch, and ``publisher`` (if any) reaches their nodes."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            listening = {
                name: node
                for name, node in listening_dispatchers(DISPATCH_TOPIC, caller).items()
                if name.startswith("/plp_") and name.endswith("_dispatcher")
            }
            nodes = len(set(listening.values()))
            if len(listening) >= count and (publisher is None or publisher.get_num_connections() >= nodes):
                return
            time.sleep(0.5)
        raise AssertionError(f"{count} generated dispatchers did not start within {timeout:g} s")
