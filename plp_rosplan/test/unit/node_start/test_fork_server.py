"""Node scripts started through the fork server: the forked node is the script's node (its arguments,
environment, folder, streams, remappings), signals and exit status pass through, the node ends with
its script, a stale or broken server is never used, and the off switch runs the node in the script.

Each test runs real scripts (``start_node``) as subprocesses against a fork server of its own name;
the first script of a test starts that server, as the first node of a roslaunch does."""

from __future__ import annotations

import contextlib
import json
import os
import re
import resource
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import uuid
from pathlib import Path

import pytest

from plp_rosplan.node_start import fork_server, process_settings, server_link

NODE = """
import json, os, resource, sys, time

VERSION = "{version}"


def main(*args):
    import rospy.names

    # the test signals the node once it has read this line: the handler must already be in place
    try:
        print(json.dumps({{
            "version": VERSION,
            "pid": os.getpid(),
            "ppid": os.getppid(),
            "argv": sys.argv,
            "args": list(args),
            "cwd": os.getcwd(),
            "colour": os.environ.get("COLOUR"),
            "mappings": rospy.names.get_mappings(),
            "namespace": rospy.names.get_namespace(),
            "interpreter": sys.executable,
            "nice": os.getpriority(os.PRIO_PROCESS, 0),
            "umask": os.umask(0o022),
            "affinity": sorted(os.sched_getaffinity(0)),
            "open_files": list(resource.getrlimit(resource.RLIMIT_NOFILE)),
        }}), flush=True)
        if "wait" in args:
            time.sleep(60)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(3)
    if "fail" in args:
        raise RuntimeError("the node's own error")
    if "kill_self" in args:
        os.kill(os.getpid(), 9)
    sys.exit(int(args[0]) if args and args[0].isdigit() else 0)
"""

SCRIPT = """
import sys
from plp_rosplan.node_start.starter import start_node

start_node("example_node:main", *[a for a in sys.argv[1:] if ":=" not in a])
"""


class Folder:
    """A folder with a node module and its script, and the fork server name the test owns."""

    def __init__(self, path: Path, server: str) -> None:
        self.path = path
        self.server = server
        (path / "script.py").write_text(SCRIPT)
        self.write_node("1")
        pythonpath = os.pathsep.join([str(path), os.environ.get("PYTHONPATH", "")])
        self.env = {**os.environ, "PYTHONPATH": pythonpath, server_link.SERVER_VARIABLE: server}

    def write_node(self, version: str) -> None:
        node = self.path / "example_node.py"
        node.write_text(NODE.format(version=version))
        # a new modification time even within the file system's time resolution
        stamp = time.time() + int(version)
        os.utime(node, (stamp, stamp))

    def start(self, *args: str, preexec=None, **env: str) -> subprocess.Popen[str]:
        return subprocess.Popen(
            [sys.executable, str(self.path / "script.py"), *args],
            preexec_fn=preexec,
            cwd=self.path,
            env={**self.env, **env},
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )

    def run(self, *args: str, preexec=None, **env: str) -> tuple[int, dict, str]:
        script = self.start(*args, preexec=preexec, **env)
        out, err = script.communicate(timeout=60)
        first = out.splitlines()[0] if out else "{}"
        return script.returncode, json.loads(first), err


@pytest.fixture
def folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    server = f"plp-rosplan-test-{uuid.uuid4().hex[:12]}"
    # a socket folder of the test's own, short enough for a socket address
    cache = tempfile.mkdtemp(prefix="plp-test-")
    monkeypatch.setenv("XDG_CACHE_HOME", cache)
    monkeypatch.delenv("XDG_RUNTIME_DIR", raising=False)
    yield Folder(tmp_path, server)
    for pid in _server_pids(server):
        os.kill(pid, signal.SIGTERM)
    shutil.rmtree(cache, ignore_errors=True)


def _server_pids(server: str) -> list[int]:
    pids = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                command = (entry / "cmdline").read_bytes().split(b"\0")
            except OSError:
                continue
            if server.encode() in command and b"plp_rosplan.node_start.fork_server" in command:
                pids.append(int(entry.name))
    return pids


def _listen_as_server(name: str) -> socket.socket:
    """A stand-in for the server ``name``, where the scripts look for it."""
    folder = server_link.open_socket_folder()
    with contextlib.suppress(FileNotFoundError):
        os.unlink(server_link.socket_file(name), dir_fd=folder)
    listener = server_link.new_socket()
    listener.bind(server_link.address(folder, name))
    os.close(folder)
    listener.listen(8)
    return listener


def _wait_until(condition, what: str, limit: float = 20.0) -> None:
    deadline = time.monotonic() + limit
    while not condition():
        assert time.monotonic() < deadline, what
        time.sleep(0.02)


def _first_line(script: subprocess.Popen[str]) -> dict:
    assert script.stdout is not None
    return json.loads(script.stdout.readline())


def test_the_forked_node_is_the_scripts_node(folder):
    status, node, _ = folder.run("5", "__name:=kb", "__ns:=/robot1", COLOUR="blue")
    assert status == 5
    (server,) = _server_pids(folder.server)
    assert node["ppid"] == server, "forked by the server, not run by the script"
    assert node["argv"][1:] == ["5", "__name:=kb", "__ns:=/robot1"]
    assert node["args"] == ["5"]
    assert node["cwd"] == str(folder.path)
    assert node["colour"] == "blue"
    # rospy's remappings come from the node's own arguments, not from the server's
    assert node["mappings"] == {"__name": "kb", "__ns": "/robot1"}
    assert node["namespace"] == "/robot1/"
    assert node["interpreter"] == sys.executable


def test_every_node_gets_its_own_arguments_and_environment(folder):
    first = folder.run("0", COLOUR="red")[1]
    second = folder.run("0", ROS_NAMESPACE="/robot2")[1]
    assert first["pid"] != second["pid"] and first["ppid"] == second["ppid"]
    assert (first["colour"], second["colour"]) == ("red", None)
    assert (first["namespace"], second["namespace"]) == ("/", "/robot2/")
    assert second["mappings"] == {}


def test_the_node_takes_the_scripts_priority_mask_cpus_and_limits(folder):
    server_node = folder.run("0")[1]
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    cpus = sorted(os.sched_getaffinity(0))

    def as_launch_prefix_and_ulimit_would() -> None:
        os.nice(5)
        os.umask(0o027)
        os.sched_setaffinity(0, cpus[:1])
        resource.setrlimit(resource.RLIMIT_NOFILE, (soft // 2, hard))

    node = folder.run("0", preexec=as_launch_prefix_and_ulimit_would)[1]
    assert node["ppid"] == server_node["ppid"], "forked by the server the first script started"
    assert (server_node["nice"], node["nice"]) == (
        os.getpriority(os.PRIO_PROCESS, 0),
        server_node["nice"] + 5,
    )
    assert node["umask"] == 0o027
    assert node["affinity"] == cpus[:1]
    assert node["open_files"] == [soft // 2, hard]
    assert folder.run("0")[1]["open_files"] == [soft, hard], "the next node has its own script's limits"


def test_settings_a_process_cannot_take_are_named():
    settings = process_settings.read()
    assert process_settings.take(settings) is None
    impossible = {**settings, "affinity": [os.cpu_count() + 64]}
    reason = process_settings.take(impossible)
    assert reason is not None and reason.startswith("its priority, scheduling or CPU affinity")
    assert sorted(os.sched_getaffinity(0)) == settings["affinity"]


def test_a_node_that_cannot_take_the_scripts_settings_runs_in_the_script(folder):
    """The node forked for the script reports it could not take the script's settings."""
    listener = _listen_as_server(folder.server)

    def fork_an_unfit_node() -> None:
        link, _ = listener.accept()
        link.recv(server_link.MAX_MESSAGE)
        with subprocess.Popen(["sleep", "30"]) as node:
            server_link.send(link, {"pid": node.pid})
            server_link.send(link, {"unfit": "its limit RLIMIT_NOFILE 10/10 (not permitted)"})
            link.recv(16)  # until the script closes the link
            node.kill()
        link.close()

    server = threading.Thread(target=fork_an_unfit_node, daemon=True)
    server.start()
    script = folder.start("0")
    node = _first_line(script)
    _, err = script.communicate(timeout=30)
    server.join(10)
    listener.close()
    assert node["pid"] == script.pid
    said = "the node cannot take its limit RLIMIT_NOFILE 10/10 (not permitted)"
    assert f"fork server: {said}; starting the node in this process" in err


def test_the_nodes_error_reaches_the_scripts_stderr_and_status(folder):
    status, _, err = folder.run("fail")
    assert status == 1
    assert "RuntimeError: the node's own error" in err


def test_sigint_to_the_script_interrupts_the_node(folder):
    script = folder.start("wait")
    node = _first_line(script)
    script.send_signal(signal.SIGINT)
    out, _ = script.communicate(timeout=30)
    assert out.splitlines() == ["interrupted"]
    assert script.returncode == 3
    assert not Path(f"/proc/{node['pid']}").exists()


def test_a_node_ended_by_a_signal_ends_its_script_by_that_signal(folder):
    script = folder.start("wait")
    _first_line(script)
    script.send_signal(signal.SIGTERM)
    script.communicate(timeout=30)
    assert script.returncode == -signal.SIGTERM
    status, _, _ = folder.run("kill_self")
    assert status == -signal.SIGKILL


def test_the_node_ends_when_its_script_is_killed(folder):
    script = folder.start("wait")
    node = _first_line(script)
    script.kill()
    script.communicate(timeout=30)
    _wait_until(lambda: not Path(f"/proc/{node['pid']}").exists(), "the node outlived its killed script")


def test_a_changed_module_is_never_served_stale(folder):
    assert folder.run("0")[1]["version"] == "1"
    (old_server,) = _server_pids(folder.server)
    folder.write_node("2")
    node = folder.run("0")[1]
    assert node["version"] == "2"
    assert node["ppid"] != old_server, "a fresh server forked the node"


def test_the_off_switch_runs_the_node_in_the_script(folder):
    script = folder.start("0", **{server_link.SERVER_VARIABLE: "off"})
    node = _first_line(script)
    script.communicate(timeout=30)
    assert node["pid"] == script.pid
    assert _server_pids(folder.server) == []


def test_a_server_that_never_forks_leaves_the_node_to_the_script(folder):
    """Something listens under the server's name but closes every connection unanswered."""
    listener = _listen_as_server(folder.server)
    served: list[int] = []

    def refuse() -> None:
        while len(served) < 2:
            link, _ = listener.accept()
            link.recv(server_link.MAX_MESSAGE)
            served.append(1)
            link.close()

    refusing = threading.Thread(target=refuse, daemon=True)
    refusing.start()
    script = folder.start("0")
    node = _first_line(script)
    script.communicate(timeout=30)
    refusing.join(10)
    listener.close()
    assert node["pid"] == script.pid
    assert len(served) == 2, "asked once, and once more in case the first server was stale"


@pytest.mark.parametrize(
    ("message", "fds", "reason"),
    [
        ({"streams": [1], "target": "m:f"}, [], "0 descriptors for the streams [1]"),
        ({"streams": [], "target": "module_only"}, [], "target 'module_only' is not module:function"),
        ({"streams": [], "target": "m:f"}, [], "'args'"),
        (
            {"streams": [], "target": "m:f", "args": [], "argv": [], "env": {}, "cwd": "/", "path": []},
            [],
            "'process'",
        ),
    ],
)
def test_a_malformed_request_is_refused_with_its_reason(message, fds, reason):
    with socket.socket() as link, pytest.raises((KeyError, ValueError), match=re.escape(reason)):
        fork_server._request_from(link, message, fds)


def test_the_off_switch_and_the_server_name():
    assert server_link.server_name() is not None
    env = dict(os.environ)
    try:
        os.environ[server_link.SERVER_VARIABLE] = "off"
        assert server_link.server_name() is None
        os.environ[server_link.SERVER_VARIABLE] = "mine"
        assert server_link.server_name() == "mine"
        del os.environ[server_link.SERVER_VARIABLE]
        name = server_link.server_name()
        os.environ["PYTHONPATH"] = env.get("PYTHONPATH", "") + ":/elsewhere"
        assert server_link.server_name() != name, "another workspace has a server of its own"
    finally:
        os.environ.clear()
        os.environ.update(env)


def test_the_scripts_pass_their_node_to_start_node():
    """Every node script of the package starts through the fork server, with an importable target."""
    scripts = Path(__file__).resolve().parents[3] / "scripts"
    targets = {}
    for script in sorted(scripts.iterdir()):
        text = script.read_text()
        if "start_node(" in text:
            targets[script.name] = text.split('start_node("', 1)[1].split('"', 1)[0]
    assert {"knowledgeBase", "plp_dispatchers", "plp_monitor", "sim_modules", "plp_demo"} <= targets.keys()
    for name, target in targets.items():
        module, function = target.split(":")
        assert callable(getattr(__import__(module, fromlist=[function]), function)), name


def test_a_message_that_is_not_a_json_object_is_refused_and_its_descriptors_closed():
    ours, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
    with ours, theirs:
        read_end, write_end = os.pipe()
        socket.send_fds(theirs, [b"[1, 2]"], [read_end])
        os.close(read_end)
        open_before = len(os.listdir("/proc/self/fd"))
        with pytest.raises(ValueError, match=re.escape("expected a JSON object, got b'[1, 2]'")):
            server_link.receive(ours)
        assert len(os.listdir("/proc/self/fd")) == open_before, "the descriptor it carried is closed"
        os.close(write_end)
        server_link.send(theirs, {"pid": 7})
        assert server_link.receive(ours) == ({"pid": 7}, [])
        theirs.close()
        assert server_link.receive(ours) == (None, [])


def test_the_socket_folder_is_the_users_runtime_folder_only_when_that_is_private(tmp_path, monkeypatch):
    runtime = tmp_path / "run"
    runtime.mkdir(mode=0o700)
    monkeypatch.setenv("XDG_RUNTIME_DIR", str(runtime))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    assert server_link.socket_folder_path() == str(runtime / "plp_rosplan")
    runtime.chmod(0o755)
    assert server_link.socket_folder_path() == str(tmp_path / "cache" / "plp_rosplan" / "fork_server")
    folder = server_link.open_socket_folder()
    try:
        made = os.fstat(folder)
        assert (made.st_uid, made.st_mode & 0o777) == (os.geteuid(), 0o700)
    finally:
        os.close(folder)


def test_a_long_or_unusual_server_name_still_makes_a_short_socket_address():
    plain = "plp_rosplan-fork-server-0-0123abcd"
    assert server_link.socket_file(plain) == plain
    for name in ("x" * 300, "../elsewhere", "a/b"):
        file_name = server_link.socket_file(name)
        assert "/" not in file_name and len(file_name) < 40
        assert len(server_link.address(12345, name).encode()) < 108
    assert server_link.socket_file("a/b") != server_link.socket_file("a/c")


def test_a_killed_server_loses_no_running_node_nor_its_exit_status(folder):
    script = folder.start("wait")
    node = _first_line(script)
    server = node["ppid"]  # the forked node shows the server's command line too
    assert server in _server_pids(folder.server)
    os.kill(server, signal.SIGKILL)
    _wait_until(lambda: server not in _server_pids(folder.server), "the killed server is still there")
    assert Path(f"/proc/{node['pid']}").exists(), "the node died with its server"
    script.send_signal(signal.SIGINT)
    out, _ = script.communicate(timeout=30)
    assert out.splitlines() == ["interrupted"]
    assert script.returncode == 3, "the node's own exit status reached its script"
    later = folder.run("0")[1]
    assert later["ppid"] != server
    assert later["ppid"] in _server_pids(folder.server), "the next node was forked by a fresh server"
