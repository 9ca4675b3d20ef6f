"""The processor time of a Fast Downward run's process group, which its quiet window counts."""

import os
import subprocess
import sys
import time
from pathlib import Path

from plp_rosplan.planner.fast_downward import _GroupCpu

BUSY = "import time\nend = time.process_time() + 30\nwhile time.process_time() < end: pass\n"
TICKS = os.sysconf("SC_CLK_TCK")


def own_cpu(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICKS


def busy(**options) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", BUSY], **options)


def test_counts_the_group_processes_and_no_other():
    searched = busy(start_new_session=True)
    other = busy(start_new_session=True)
    try:
        clock = _GroupCpu(searched.pid)
        while own_cpu(searched.pid) < 0.3:
            time.sleep(0.05)
        before = own_cpu(searched.pid)
        seconds = clock.seconds()
        after = own_cpu(searched.pid)
        assert before <= seconds <= after
        again = clock.seconds()  # read from the member kept, without a scan
        assert seconds <= again <= own_cpu(searched.pid)
    finally:
        for child in (searched, other):
            child.kill()
            child.wait()
    assert clock.seconds() == 0.0  # the group has no living process left
