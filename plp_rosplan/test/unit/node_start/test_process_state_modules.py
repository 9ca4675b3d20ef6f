"""Every preloaded module whose import-time values come from the process's environment or arguments
is one the forked node imports again (fork_server.PROCESS_STATE_MODULES): otherwise a node would
keep the fork server's values (its namespace, remappings, master, log folder).

The preloaded modules are imported in fresh interpreters under two different sets of ROS
environment variables and node arguments, twice under the first set to leave out values that
differ from run to run anyway (addresses, times); every module-level value of a simple kind (text,
number, or a list or mapping of them) that still differs names a module that reads the process's
state when imported."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from plp_rosplan.node_start import fork_server

# Modules whose process-dependent values a forked node need not import again, and why.
HARMLESS = {
    # argv is the node's own: the forked node sets sys.argv; orig_argv stays the server's command
    # line, which is how ps shows a forked node too.
    "sys": {"argv", "orig_argv"},
}

FINGERPRINT = r"""
import importlib, json, sys

sys.argv = json.loads(sys.argv[1])
from plp_rosplan.node_start import starter

for name in starter.PRELOAD:
    try:
        importlib.import_module(name)
    except Exception:  # the fork server leaves such a module to the node, as this does
        pass

SCALARS = (str, int, float, bool)


def simple(value):
    if isinstance(value, SCALARS):
        return True
    if isinstance(value, (list, tuple)):
        return all(isinstance(item, SCALARS) for item in value)
    if isinstance(value, dict):
        return all(isinstance(k, str) and isinstance(v, SCALARS) for k, v in value.items())
    return False


values = {}
for name, module in list(sys.modules.items()):
    if name == "__main__":  # this program, not a preloaded module
        continue
    try:
        found = vars(module)
    except TypeError:
        continue
    for attribute, value in list(found.items()):
        if simple(value):
            values[f"{name} {attribute}"] = repr(value)
print(json.dumps(values))
"""


def _fingerprint(tag: str) -> dict[str, str]:
    env = {
        **os.environ,
        "ROS_NAMESPACE": f"/{tag}",
        "ROS_MASTER_URI": f"http://{tag}:11311",
        "ROS_HOSTNAME": tag,
        "ROS_IP": "10.0.0.1" if tag == "alpha" else "10.0.0.2",
        "ROS_LOG_DIR": f"/tmp/{tag}-log",
        "ROS_HOME": f"/tmp/{tag}-home",
        "TMPDIR": f"/tmp/{tag}-tmp",
    }
    argv = [
        f"{tag}_node",
        f"__name:={tag}",
        f"__ns:=/{tag}",
        f"__log:=/tmp/{tag}.log",
        f"__master:=http://{tag}:11311",
        f"__hostname:={tag}",
        f"chatter:=/{tag}/chatter",
        f"_rate:={len(tag)}",
    ]
    run = subprocess.run(
        [sys.executable, "-c", FINGERPRINT, json.dumps(argv)],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    return json.loads(run.stdout)


def test_modules_that_read_the_process_state_at_import_are_imported_again_by_each_node():
    alpha, alpha_again, beta = _fingerprint("alpha"), _fingerprint("alpha"), _fingerprint("beta")
    changing = {key for key in alpha.keys() | alpha_again.keys() if alpha.get(key) != alpha_again.get(key)}
    from_the_process = {
        key for key in alpha.keys() | beta.keys() if alpha.get(key) != beta.get(key) and key not in changing
    }
    assert "rospy.names _mappings" in from_the_process, "the two runs had different arguments"
    unlisted = sorted(
        key
        for key in from_the_process
        if key.split(" ")[0] not in fork_server.PROCESS_STATE_MODULES
        and key.split(" ")[1] not in HARMLESS.get(key.split(" ")[0], set())
    )
    assert unlisted == [], (
        "these preloaded modules take values from the environment or arguments at import: add them "
        "to fork_server.PROCESS_STATE_MODULES (or, if harmless, to HARMLESS here, saying why)"
    )
