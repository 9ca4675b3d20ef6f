"""The dashboard's web server: its files, the snapshot, and the event stream live and resumed."""

from __future__ import annotations

import http.client
import json
from functools import partial

import pytest

from plp_rosplan.dashboard.event_hub import EventHub
from plp_rosplan.dashboard.http_server import DashboardServer
from plp_rosplan.dashboard.mission import Mission


@pytest.fixture
def served():
    hub = EventHub(Mission(), most_events=5, most_clients=2)
    server = DashboardServer(("127.0.0.1", 0), hub)
    server.serve_in_background()
    yield hub, server.server_address[1]
    server.stop()


def get(port: int, path: str, headers: dict | None = None) -> http.client.HTTPResponse:
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
    connection.request("GET", path, headers=headers or {})
    return connection.getresponse()


def read_event(reply: http.client.HTTPResponse) -> dict:
    """The next event of a stream: its fields, data parsed as JSON; comments skipped."""
    fields: dict = {}
    while True:
        line = reply.fp.readline().decode().rstrip("\n")
        if not line:
            if fields:
                return fields
            continue
        if line.startswith(":"):
            continue
        name, _, value = line.partition(": ")
        fields[name] = json.loads(value) if name == "data" else value


def test_the_page_its_script_and_style_are_served(served):
    _, port = served
    page = get(port, "/")
    assert page.status == 200 and (page.getheader("Content-Type") or "").startswith("text/html")
    body = page.read().decode()
    assert '<script src="dashboard.js" defer></script>' in body
    script = get(port, "/dashboard.js")
    assert (script.getheader("Content-Type") or "").startswith(
        "text/javascript"
    ) and b"EventSource" in script.read()
    assert (get(port, "/dashboard.css").getheader("Content-Type") or "").startswith("text/css")


def test_the_snapshot_is_the_missions_state(served):
    hub, port = served
    hub.update(lambda mission: mission.attempt("attempt 1/3: planning", 5.0))
    snapshot = json.loads(get(port, "/state.json").read())
    assert set(snapshot) == {"plan", "graph", "knowledge", "modules", "supervisor"}
    assert snapshot["supervisor"]["attempts"] == [{"time": 0.0, "line": "attempt 1/3: planning"}]


def test_the_stream_starts_with_a_snapshot_then_pushes_each_changed_section(served):
    hub, port = served
    reply = get(port, "/events")
    assert reply.getheader("Content-Type") == "text/event-stream"
    first = read_event(reply)
    assert first["event"] == "snapshot" and first["id"] == "0"
    hub.update(lambda mission: mission.supervisor_result('{"goal_achieved": true, "attempts": 1}', 1.0))
    second = read_event(reply)
    assert (second["event"], second["id"], second["data"]["section"]) == ("section", "1", "supervisor")
    assert second["data"]["data"]["result"]["goal_achieved"] is True


def test_a_page_reconnecting_gets_what_it_missed_or_a_snapshot_when_that_is_gone(served):
    hub, port = served
    for n in range(3):
        hub.update(partial(Mission.attempt, line=f"attempt {n + 1}/9: x", now=float(n)))
    # each attempt changes two sections: events 1..6, the buffer keeps 2..6
    resumed = get(port, "/events", {"Last-Event-ID": "4"})
    assert [read_event(resumed)["id"] for _ in range(2)] == ["5", "6"]
    resumed.close()
    too_old = get(port, "/events", {"Last-Event-ID": "0"})
    event = read_event(too_old)
    assert (event["event"], event["id"]) == ("snapshot", "6")


def test_an_unknown_path_is_not_found(served):
    _, port = served
    assert get(port, "/nothing").status == 404
