"""What a dispatcher does before it is ready: no more than it needs."""

import subprocess
import sys
from pathlib import Path

PLPS = Path(__file__).resolve().parents[3] / "plps"


def test_configuring_a_dispatcher_does_not_load_scipy():
    # scipy costs a second or more to import here; a dispatcher needs it first for the timeout of
    # its first run, after it is subscribed, and the runtime does not count that time as the run's.
    code = (
        "import sys\n"
        "from plp_rosplan.plp_dispatcher.configure import DispatcherSettings, configure\n"
        "from plp_rosplan.plp_dispatcher.runtime import DispatcherRuntime\n"
        f"configure(DispatcherSettings({str(PLPS)!r}, 'navigate', 'navigate'))\n"
        "print('scipy' in sys.modules, 'plp_rosplan.runs.distributions' in sys.modules)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["False", "True"]
