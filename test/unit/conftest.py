"""Unit tests run without a ROS master. With `source env.sh` the package comes from the catkin devel
space (which also holds its generated messages); without it, straight from src/."""

import importlib.util
import os
import sys

if importlib.util.find_spec("plp_rosplan") is None:
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "src"))
