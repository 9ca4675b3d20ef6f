"""The dashboard page shows the robot and cannot change it, and text from ROS never becomes markup.

Whoever reaches the port gets the page, its script and style, the snapshot and the event stream, and
nothing else: no route writes, no other method answers, the node calls no service that changes
anything.  The page is sent with a Content-Security-Policy that runs only the page's own script,
and its script writes data only as text.  The number of pages connected and the events kept are
bounded.  (Markup in a fact or a reason staying text in a real browser: test/machines/dashboard_browser.py.)
"""

from __future__ import annotations

import ast
import http.client
import re
from functools import partial
from pathlib import Path

import pytest

from plp_rosplan.dashboard import http_server
from plp_rosplan.dashboard.event_hub import EventHub
from plp_rosplan.dashboard.http_server import CONTENT_SECURITY_POLICY, FILES, DashboardServer
from plp_rosplan.dashboard.mission import KnowledgeState, Mission

DASHBOARD = Path(http_server.__file__).resolve().parent
PATHS = [*FILES, "/state.json", "/events"]


@pytest.fixture
def served():
    hub = EventHub(Mission(), most_clients=2)
    server = DashboardServer(("127.0.0.1", 0), hub)
    server.serve_in_background()
    yield hub, server.server_address[1]
    server.stop()


def request(port: int, method: str, path: str, body: bytes | None = None) -> http.client.HTTPResponse:
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
    connection.request(method, path, body=body)
    return connection.getresponse()


@pytest.mark.parametrize("method", ["POST", "PUT", "DELETE", "PATCH", "OPTIONS"])
def test_no_method_but_reading_answers_on_any_path(served, method):
    hub, port = served
    before = hub.snapshot()
    for path in [*PATHS, "/service", "/rosplan_knowledge_base/update"]:
        reply = request(port, method, path, b'{"update_type": 0}')
        assert (reply.status, reply.getheader("Allow")) == (405, "GET, HEAD"), path
        reply.read()
    assert hub.snapshot() == before


@pytest.mark.parametrize(
    "path", ["/../setup.py", "/static/dashboard.js", "/%2e%2e/http_server.py", "//etc/passwd"]
)
def test_only_the_listed_files_are_served(served, path):
    _, port = served
    assert request(port, "GET", path).status == 404


def test_every_answer_carries_the_strict_policy(served):
    _, port = served
    for path in [p for p in PATHS if p != "/events"] + ["/missing"]:
        reply = request(port, "GET", path)
        assert reply.getheader("Content-Security-Policy") == CONTENT_SECURITY_POLICY, path
        assert reply.getheader("X-Content-Type-Options") == "nosniff"
        reply.read()
    directives = dict(d.strip().split(" ", 1) for d in CONTENT_SECURITY_POLICY.split(";"))
    assert directives["default-src"] == "'none'" and directives["script-src"] == "'self'"
    assert "unsafe" not in CONTENT_SECURITY_POLICY


def test_the_script_never_writes_data_as_markup():
    script = (DASHBOARD / "static" / "dashboard.js").read_text()
    for sink in ("innerHTML", "outerHTML", "insertAdjacentHTML", "document.write", "eval(", "Function(",
                 "setTimeout(\"", "srcdoc", "javascript:"):  # fmt: skip
        assert sink not in script, sink
    # attributes get only fixed names; class values come from lists of known states
    assert re.findall(r"setAttribute\((\w+)", script) == ["name"]
    assert "safe(a.state, STATES" in script and "safe(node.state, NODE_STATES" in script


def test_the_page_has_no_inline_script_or_handler_and_loads_nothing_from_elsewhere():
    page = (DASHBOARD / "static" / "index.html").read_text()
    assert re.findall(r"<script[^>]*>", page) == ['<script src="dashboard.js" defer>']
    assert not re.search(r"\son\w+\s*=", page) and " style=" not in page
    for name in ("index.html", "dashboard.js", "dashboard.css"):
        text = (DASHBOARD / "static" / name).read_text().replace('"http://www.w3.org/2000/svg"', "")  # a name
        assert not re.search(r"(https?:)?//[\w.-]+\.\w", text), name


def test_pages_beyond_the_limit_are_refused(served):
    _, port = served
    streams = [request(port, "GET", "/events") for _ in range(2)]
    assert [s.status for s in streams] == [200, 200]
    refused = request(port, "GET", "/events")
    assert refused.status == 503 and b"too many" in refused.read()
    for stream in streams:
        stream.close()


def test_the_event_buffer_is_bounded():
    hub = EventHub(Mission(), most_events=10)
    for n in range(100):
        hub.update(partial(Mission.attempt, line=f"attempt {n + 1}/999: again", now=float(n)))
    assert hub.buffered[0] == 10
    assert hub.events_after(0, 0.0) is None  # too old: the page starts over from a snapshot


def test_the_node_calls_only_the_knowledge_bases_reading_services():
    source = (DASHBOARD / "dashboard_node.py").read_text()
    called = {
        node.attr
        for node in ast.walk(ast.parse(source))
        if isinstance(node, ast.Attribute)
        and isinstance(node.value, ast.Attribute)
        and node.value.attr == "kb"
    }
    assert called <= {"domain_types", "instances", "propositions", "function_values", "goals", "path"}
    for writer in ("Publisher(", "ServiceProxy(", "SimpleActionClient(", "rospy.Service("):
        assert writer not in source, writer


def test_it_listens_on_this_computer_only_unless_told():
    from plp_rosplan.dashboard.dashboard_node import arguments_parser

    assert arguments_parser().parse_args([]).bind == "127.0.0.1"
    assert arguments_parser().parse_args(["--bind", "0.0.0.0"]).bind == "0.0.0.0"


def test_the_event_buffer_is_bounded_in_size_too():
    hub = EventHub(Mission(), most_events=1000, most_bytes=50_000)
    state = KnowledgeState({}, frozenset(f"(fact{i} {'x' * 40})" for i in range(500)), {}, frozenset())
    for n in range(20):
        hub.update(partial(Mission.knowledge_state, state=state, client=str(n), now=float(n)))
    events, size = hub.buffered
    assert size <= 50_000 or events == 1
    assert hub.snapshot()[1]["knowledge"]["facts"]  # the state itself is whole


def test_a_page_that_stops_reading_frees_its_place():
    assert http_server._Handler.timeout is not None and http_server._Handler.timeout <= 120
