"""The fork server against other local users and against bad requests: only its own user reaches
it, through a private socket folder, and is served; the script uses only its own user's server and
signals only the node that server forked; a malformed or silent request harms no other; a killed
server leaves its nodes' statuses reported and its name usable.

Each test runs real node scripts (``start_node``) against a fork server of its own name, in a socket
folder of its own (``XDG_CACHE_HOME``).  The other-user tests create the system user
:data:`OTHER_USER` when running as root and run its side through ``setpriv``."""

from __future__ import annotations

import json
import os
import pwd
import shutil
import signal
import socket
import stat
import subprocess
import sys
import tempfile
import textwrap
import time
import uuid
from pathlib import Path

import pytest

from plp_rosplan.node_start import fork_server, process_settings, server_link

OTHER_USER = "plp-sec-test"

NODE = """
import json, os, sys, time


def main(*args):
    print(json.dumps({"pid": os.getpid(), "ppid": os.getppid()}), flush=True)
    if args and args[0] == "wait":
        time.sleep(60)
    if args and args[0] == "until":
        while not os.path.exists(args[1]):
            time.sleep(0.02)
        if args[2] == "kill_self":
            os.kill(os.getpid(), 9)
        sys.exit(int(args[2]))
    if args and args[0].isdigit():
        sys.exit(int(args[0]))
"""

SCRIPT = """
import sys
from plp_rosplan.node_start.starter import start_node

start_node("security_node:main", *sys.argv[1:])
"""

# A client of the fork server written with the standard library only, run as another user: it asks
# for ``os:system`` with the command it is given, and prints what came back.
ATTACKER = r"""
import json, os, resource, socket, sys

address, command = sys.argv[1], sys.argv[2]
if address.startswith("@"):  # an abstract address, which a command line cannot carry
    address = "\0" + address[1:]
request = {
    "target": "os:system", "args": [command], "argv": ["x"], "env": {}, "cwd": "/", "path": sys.path,
    "streams": [],
    "process": {"umask": 0, "nice": 0, "affinity": sorted(os.sched_getaffinity(0)),
                "policy": [0, 0], "limits": {}},
}
link = socket.socket(socket.AF_UNIX, socket.SOCK_SEQPACKET)
try:
    link.connect(address)
except OSError as error:
    print(json.dumps({"connect": type(error).__name__}))
    sys.exit(0)
replies = []
try:
    link.sendall(json.dumps(request).encode())
    while True:
        data = link.recv(1 << 16)
        if not data:
            break
        replies.append(json.loads(data))
except OSError:
    pass  # the server closed the connection
print(json.dumps({"connect": "ok", "replies": replies}))
"""


@pytest.fixture
def other_user() -> pwd.struct_passwd:
    if os.geteuid() != 0:
        pytest.skip("needs root, to create and act as a second local user")
    if shutil.which("setpriv") is None or shutil.which("useradd") is None:
        pytest.skip("needs setpriv and useradd, to act as a second local user")
    try:
        return pwd.getpwnam(OTHER_USER)
    except KeyError:
        subprocess.run(["useradd", "--system", "--no-create-home", OTHER_USER], check=True)
        return pwd.getpwnam(OTHER_USER)


def _as_user(user: pwd.struct_passwd, *command: str) -> subprocess.CompletedProcess[str]:
    prefix = ["setpriv", f"--reuid={user.pw_uid}", f"--regid={user.pw_gid}", "--clear-groups"]
    return subprocess.run([*prefix, *command], capture_output=True, text=True, timeout=60, cwd="/")


class Scripts:
    """Node scripts of a test: the node module, the script, the server name and socket folder."""

    def __init__(self, path: Path, cache: Path, server: str) -> None:
        self.path = path
        self.cache = cache
        self.server = server
        (path / "script.py").write_text(SCRIPT)
        (path / "security_node.py").write_text(NODE)
        pythonpath = os.pathsep.join([str(path), os.environ.get("PYTHONPATH", "")])
        self.env = {**os.environ, "PYTHONPATH": pythonpath, server_link.SERVER_VARIABLE: server}
        self.env["XDG_CACHE_HOME"] = str(cache)
        self.env.pop("XDG_RUNTIME_DIR", None)

    def start(self, *args: str) -> subprocess.Popen[str]:
        return subprocess.Popen(
            [sys.executable, str(self.path / "script.py"), *args],
            cwd=self.path,
            env=self.env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )

    def run(self, *args: str) -> tuple[int, dict, str]:
        script = self.start(*args)
        out, err = script.communicate(timeout=40)
        return script.returncode, json.loads(out.splitlines()[0]) if out else {}, err

    def server_pids(self) -> list[int]:
        pids = []
        for entry in Path("/proc").iterdir():
            if entry.name.isdigit():
                try:
                    command = (entry / "cmdline").read_bytes().split(b"\0")
                except OSError:
                    continue
                if self.server.encode() in command and b"plp_rosplan.node_start.fork_server" in command:
                    pids.append(int(entry.name))
        return pids

    def only_server(self) -> int:
        """The server's pid (its forked nodes, which show its command line too, are its children)."""
        pids = self.server_pids()
        (pid,) = [pid for pid in pids if _parent(pid) not in pids]
        return pid

    def connect(self) -> socket.socket:
        """A connection to the server, as a script makes it (by the checked folder)."""
        folder = server_link.open_socket_folder()
        try:
            link = server_link.new_socket()
            link.connect(server_link.address(folder, self.server))
        finally:
            os.close(folder)
        return link


@pytest.fixture
def scripts(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    # A short folder of its own, so that the socket address fits whatever the test's name.
    cache = Path(tempfile.mkdtemp(prefix="plp-sec-"))
    cache.chmod(0o755)  # the other user may come this far: only the socket folder keeps them out
    monkeypatch.setenv("XDG_CACHE_HOME", str(cache))
    monkeypatch.delenv("XDG_RUNTIME_DIR", raising=False)
    made = Scripts(tmp_path, cache, f"plp-rosplan-sec-{uuid.uuid4().hex[:12]}")
    yield made
    for pid in made.server_pids():
        os.kill(pid, signal.SIGKILL)
    shutil.rmtree(cache, ignore_errors=True)


def _marker_command(marker: Path) -> str:
    return f"id -u > {marker}"


def test_another_user_cannot_have_the_server_run_anything(scripts, other_user):
    """The other user's client asks for os:system; the command would write the marker as root."""
    assert scripts.run("0")[0] == 0
    scripts.only_server()
    socket_path = server_link.socket_path(scripts.server)
    marker = scripts.cache / "marker"
    attacker = scripts.cache / "attacker.py"
    attacker.write_text(ATTACKER)
    attacker.chmod(0o644)
    for where in (socket_path, "@" + scripts.server):
        tried = _as_user(other_user, "/usr/bin/python3", str(attacker), where, _marker_command(marker))
        assert tried.returncode == 0, tried.stderr
        assert json.loads(tried.stdout)["connect"] != "ok", f"the other user reached the server at {where!r}"
    assert not marker.exists()
    assert os.path.exists(socket_path), "the server's socket is where the other user was refused"
    folder = os.lstat(os.path.dirname(socket_path))
    assert stat.S_ISDIR(folder.st_mode) and stat.S_IMODE(folder.st_mode) == 0o700
    assert folder.st_uid == os.geteuid()
    planted = _as_user(other_user, "touch", os.path.join(os.path.dirname(socket_path), "planted"))
    assert planted.returncode != 0, "the other user can create files in the socket folder"


def test_the_server_reads_nothing_from_another_users_connection(scripts, other_user):
    """Even reachable (here on an abstract socket), the server serves only its own user."""
    name = f"plp-rosplan-sec-{uuid.uuid4().hex[:12]}"
    server_code = textwrap.dedent(
        """
        import socket, sys
        from plp_rosplan.node_start import fork_server

        listener = socket.socket(socket.AF_UNIX, socket.SOCK_SEQPACKET)
        listener.bind("\\0" + sys.argv[1])
        listener.listen(8)
        print("listening", flush=True)
        request = fork_server.ForkServer(listener, {}).serve()
        if request is not None:
            fork_server.become_node(request)
        """
    )
    server = subprocess.Popen(
        [sys.executable, "-c", server_code, name], stdout=subprocess.PIPE, text=True, env=scripts.env
    )
    try:
        assert server.stdout is not None and server.stdout.readline() == "listening\n"
        marker = scripts.cache / "marker"
        attacker = scripts.cache / "attacker.py"
        attacker.write_text(ATTACKER)
        attacker.chmod(0o644)
        tried = _as_user(other_user, "/usr/bin/python3", str(attacker), "@" + name, _marker_command(marker))
        assert tried.returncode == 0, tried.stderr
        assert json.loads(tried.stdout) == {"connect": "ok", "replies": []}, "closed unanswered"
        assert not marker.exists()
        # the server's own user is served, so the refusal above is the user check's
        mine = subprocess.run(
            [sys.executable, str(attacker), "@" + name, _marker_command(marker)],
            capture_output=True,
            text=True,
            timeout=60,
        )
        replies = json.loads(mine.stdout)["replies"]
        assert [sorted(r) for r in replies] == [["pid"], ["exit"]]
        assert marker.read_text().strip() == str(os.geteuid())
    finally:
        server.kill()
        server.wait()


@pytest.mark.parametrize("unsafe", ["group_writable", "symlink", "other_owner"])
def test_an_unsafe_socket_folder_makes_the_script_run_the_node_itself(scripts, unsafe):
    folder = Path(server_link.socket_folder_path())
    folder.parent.mkdir(parents=True, exist_ok=True)
    if unsafe == "group_writable":
        folder.mkdir(mode=0o700)
        folder.chmod(0o770)
    elif unsafe == "symlink":
        target = scripts.cache / "elsewhere"
        target.mkdir(mode=0o700)
        folder.symlink_to(target)
    else:
        if os.geteuid() != 0:
            pytest.skip("needs root, to give the folder to another user")
        folder.mkdir(mode=0o700)
        os.chown(folder, 1, 1)
    status, node, err = scripts.run("0")
    assert status == 0
    assert node["ppid"] == os.getpid(), "the script ran the node itself"
    said = [line for line in err.splitlines() if line.startswith("fork server:")]
    assert len(said) == 1 and str(folder) in said[0] and said[0].endswith("starting the node in this process")
    assert scripts.server_pids() == []


def test_a_socket_of_another_user_at_the_servers_path_is_not_used(scripts, other_user):
    """The other user's listener, put where the server's socket goes, hears nothing from the script."""
    theirs = Path(tempfile.mkdtemp(prefix="plp-sec-other-"))
    theirs.chmod(0o777)
    heard = theirs / "heard"
    listener_code = textwrap.dedent(
        """
        import socket, sys

        listener = socket.socket(socket.AF_UNIX, socket.SOCK_SEQPACKET)
        listener.bind(sys.argv[1] + "/server")
        listener.listen(8)
        print("listening", flush=True)
        while True:
            link, _ = listener.accept()
            data = link.recv(1 << 20)
            with open(sys.argv[1] + "/heard", "a") as heard:
                heard.write(f"{len(data)}\\n")
            if data == b"end":
                break
        """
    )
    prefix = ["setpriv", f"--reuid={other_user.pw_uid}", f"--regid={other_user.pw_gid}", "--clear-groups"]
    listener = subprocess.Popen(
        [*prefix, "/usr/bin/python3", "-c", listener_code, str(theirs)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert listener.stdout is not None and listener.stdout.readline() == "listening\n"
        os.close(server_link.open_socket_folder())
        os.rename(theirs / "server", server_link.socket_path(scripts.server))
        status, node, err = scripts.run("0")
        assert status == 0
        assert node["ppid"] == os.getpid(), "the script ran the node itself"
        assert f"is served by uid {other_user.pw_uid}, not this user" in err
        with scripts.connect() as link:
            link.sendall(b"end")
        listener.wait(timeout=30)
        lengths = heard.read_text().split()
        assert lengths[-1] == "3" and set(lengths[:-1]) <= {"0"}, "the script sent the other user nothing"
    finally:
        listener.kill()
        listener.wait()
        shutil.rmtree(theirs, ignore_errors=True)


def test_the_script_never_signals_a_process_the_server_did_not_fork(scripts):
    """A server of this user that reports another process's pid: that process is never signalled."""
    victim = subprocess.run(
        ["sh", "-c", "sleep 120 >/dev/null 2>&1 & echo $!"], capture_output=True, text=True, check=True
    )
    victim_pid = int(victim.stdout)
    server_code = textwrap.dedent(
        """
        import sys
        from plp_rosplan.node_start import server_link

        folder = server_link.open_socket_folder()
        listener = server_link.new_socket()
        listener.bind(server_link.address(folder, sys.argv[1]))
        listener.listen(8)
        print("listening", flush=True)
        link, _ = listener.accept()
        server_link.receive(link)
        server_link.send(link, {"pid": int(sys.argv[2])})
        link.recv(16)
        """
    )
    liar = subprocess.Popen(
        [sys.executable, "-c", server_code, scripts.server, str(victim_pid)],
        stdout=subprocess.PIPE,
        text=True,
        env=scripts.env,
    )
    try:
        assert liar.stdout is not None and liar.stdout.readline() == "listening\n"
        script = scripts.start("wait")
        assert script.stdout is not None
        node = json.loads(script.stdout.readline())
        script.send_signal(signal.SIGTERM)
        _, err = script.communicate(timeout=30)
        assert node["pid"] == script.pid, "the script ran the node itself"
        assert script.returncode == -signal.SIGTERM
        assert f"said it forked process {victim_pid}, which is not its child" in err
        assert Path(f"/proc/{victim_pid}").exists(), "the script signalled a process it had not checked"
    finally:
        liar.kill()
        liar.wait()
        os.kill(victim_pid, signal.SIGKILL)


def _request(streams: list[int]) -> dict:
    return {
        "target": "security_node:main",
        "args": ["0"],
        "argv": ["script.py"],
        "env": {},
        "cwd": "/",
        "path": sys.path,
        "process": process_settings.read(),
        "streams": streams,
    }


def _open_fds(pid: int) -> int:
    return len(os.listdir(f"/proc/{pid}/fd"))


_BAD_UMASK = {**_request([]), "process": {**process_settings.read(), "umask": "a"}}
BAD_REQUESTS = [
    (b"\xff\xfe not json at all", 0, "expected a JSON object"),
    (b"[1, 2]", 1, "expected a JSON object"),
    (b"[" * 100_000, 0, "expected a JSON object"),
    (b"x" * 150_000, 0, "expected a JSON object"),
    (json.dumps({**_request([]), "streams": "x"}).encode(), 0, "'streams'"),
    (json.dumps({**_request([]), "env": 5}).encode(), 0, "'env'"),
    (json.dumps({**_request([]), "args": 5}).encode(), 0, "'args'"),
    (json.dumps(_BAD_UMASK).encode(), 0, "'umask'"),
    (json.dumps({**_request([]), "process": 5}).encode(), 0, "'process'"),
    (json.dumps(_request([1, 1])).encode(), 2, "at most once"),
    (json.dumps(_request([0, 1, 2])).encode(), 5, "more than 3 file descriptors"),
    (json.dumps(_request([1])).encode(), 0, "0 descriptors for the streams [1]"),
]


def test_malformed_requests_are_answered_and_the_server_goes_on(scripts):
    first = scripts.run("0")[1]
    server = scripts.only_server()
    assert first["ppid"] == server
    open_before = _open_fds(server)
    read_end, write_end = os.pipe()
    try:
        for data, fds, reason in BAD_REQUESTS:
            with scripts.connect() as link:
                if fds:
                    socket.send_fds(link, [data], [read_end] * fds)
                else:
                    link.sendall(data)
                link.settimeout(30)
                reply = json.loads(link.recv(1 << 16))
                assert link.recv(16) == b"", "the server closes the connection once it answered"
            assert list(reply) == ["error"] and reason in reply["error"], (data[:60], reply)
    finally:
        os.close(read_end)
        os.close(write_end)
    assert scripts.server_pids() == [server], "the server is still up"
    assert _open_fds(server) == open_before, "every descriptor received is closed"
    status, node, _ = scripts.run("4")
    assert (status, node["ppid"]) == (4, server), "and it still forks nodes"


def test_idle_connections_delay_no_node(scripts):
    scripts.run("0")
    server = scripts.only_server()
    idle = [scripts.connect() for _ in range(12)]
    try:
        status, node, _ = scripts.run("0")
    finally:
        for link in idle:
            link.close()
    assert (status, node["ppid"]) == (0, server), "forked by the server despite a dozen silent connections"


def test_a_server_that_never_answers_leaves_the_node_to_the_script(scripts):
    folder = server_link.open_socket_folder()
    silent = server_link.new_socket()
    silent.bind(server_link.address(folder, scripts.server))
    os.close(folder)
    silent.listen(8)
    script = scripts.start("0")
    try:
        script.wait(timeout=40)
    finally:
        silent.close()  # the script's streams it holds, unread, go with it
    out, err = script.communicate(timeout=30)
    status, node = script.returncode, json.loads(out.splitlines()[0])
    assert (status, node["ppid"]) == (0, os.getpid()), "the script ran the node itself"
    said = [line for line in err.splitlines() if line.startswith("fork server:")]
    assert len(said) == 1 and "did not answer" in said[0]


def test_nodes_report_their_status_when_the_server_is_killed(scripts, tmp_path):
    go = tmp_path / "go"
    ending = scripts.start("until", str(go), "7")
    dying = scripts.start("until", str(go), "kill_self")
    assert ending.stdout is not None and dying.stdout is not None
    nodes = [json.loads(ending.stdout.readline()), json.loads(dying.stdout.readline())]
    server = scripts.only_server()
    assert [node["ppid"] for node in nodes] == [server, server]
    os.kill(server, signal.SIGKILL)
    _wait_until(lambda: not Path(f"/proc/{server}").exists() or _is_zombie(server))
    go.touch()
    _, err = ending.communicate(timeout=30)
    assert ending.returncode == 7, err
    _, err = dying.communicate(timeout=30)
    assert dying.returncode == 1
    assert f"node {nodes[1]['pid']} ended without reporting its status" in err
    assert "the fork server that would have is gone" in err
    # its socket file is left behind; the next script still gets a forked node
    status, node, _ = scripts.run("0")
    assert status == 0 and node["ppid"] == scripts.only_server() != server


def _parent(pid: int) -> int:
    try:
        return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1])
    except OSError:
        return 0


def _is_zombie(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] == "Z"
    except OSError:
        return True


def _wait_until(condition, limit: float = 20.0) -> None:
    deadline = time.monotonic() + limit
    while not condition():
        assert time.monotonic() < deadline
        time.sleep(0.02)


def test_a_request_field_of_the_wrong_type_is_refused_before_forking():
    with socket.socket() as link:
        with pytest.raises(ValueError, match="'umask': expected an integer"):
            fork_server._request_from(link, {**_request([]), "process": {"umask": "a"}}, [])
        with pytest.raises(ValueError, match="at most once"):
            fork_server._request_from(link, _request([1, 1]), [5, 6])
