"""Security tests: each reproduces an attack on the stack (another local user, a hostile data file,
a hostile ROS request) and checks that it is refused or harmless.  They run without a ROS master,
like the unit tests; the ones that need a second local user create it when running as root (as CI
does) and are skipped, saying why, otherwise."""

import importlib.util
import os
import sys

if importlib.util.find_spec("plp_rosplan") is None:
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "src"))
