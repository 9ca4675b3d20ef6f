"""The dashboard's web server (standard library only): one page, its script and style, a JSON snapshot
and the server-sent event stream.  Nothing else answers; every route only reads, so whoever reaches
the port can watch the robot but not change it.  Responses carry a strict Content-Security-Policy (no
inline script, nothing from elsewhere) so that text from ROS can never run as code in the page.
"""

from __future__ import annotations

import json
import threading
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

from plp_rosplan.dashboard.event_hub import EventHub

DEFAULT_PORT = 8765
STATIC = Path(__file__).resolve().parent / "static"
FILES = {
    "/": ("index.html", "text/html; charset=utf-8"),
    "/index.html": ("index.html", "text/html; charset=utf-8"),
    "/dashboard.js": ("dashboard.js", "text/javascript; charset=utf-8"),
    "/dashboard.css": ("dashboard.css", "text/css; charset=utf-8"),
}
CONTENT_SECURITY_POLICY = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self'; connect-src 'self'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)
STALLED_PAGE = 60.0  # s
KEEPALIVE = 15.0  # s between comments on an idle event stream, so that a gone page is noticed


class DashboardServer(ThreadingHTTPServer):
    daemon_threads = True
    allow_reuse_address = True

    def __init__(self, address: tuple[str, int], hub: EventHub):
        self.hub = hub
        self.files = {path: ((STATIC / name).read_bytes(), kind) for path, (name, kind) in FILES.items()}
        super().__init__(address, _Handler)

    @property
    def url(self) -> str:
        host, port = str(self.server_address[0]), self.server_address[1]
        return f"http://{host}:{port}/"

    def serve_in_background(self) -> threading.Thread:
        thread = threading.Thread(target=self.serve_forever, name="dashboard-http", daemon=True)
        thread.start()
        return thread

    def stop(self) -> None:
        self.hub.close()
        self.shutdown()
        self.server_close()


class _Handler(BaseHTTPRequestHandler):
    server: DashboardServer
    protocol_version = "HTTP/1.1"
    timeout = STALLED_PAGE  # a page that stops reading is dropped after this long, freeing its place

    def log_message(self, format: str, *args: object) -> None:
        """Requests are not logged: a page's event stream would fill the node's log."""

    def _headers(self, status: HTTPStatus, kind: str, length: int | None) -> None:
        self.send_response(status)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Security-Policy", CONTENT_SECURITY_POLICY)
        self.send_header("X-Content-Type-Options", "nosniff")
        self.send_header("Referrer-Policy", "no-referrer")
        self.send_header("Cache-Control", "no-store")
        if length is not None:
            self.send_header("Content-Length", str(length))
        self.end_headers()

    def _send(self, status: HTTPStatus, kind: str, body: bytes) -> None:
        self._headers(status, kind, len(body))
        if self.command != "HEAD":
            self.wfile.write(body)

    def _refuse(self) -> None:
        self.send_response(HTTPStatus.METHOD_NOT_ALLOWED)
        self.send_header("Allow", "GET, HEAD")
        self.send_header("Content-Length", "0")
        self.end_headers()

    do_POST = do_PUT = do_DELETE = do_PATCH = do_OPTIONS = _refuse

    def do_HEAD(self) -> None:
        self.do_GET()

    def do_GET(self) -> None:
        path = self.path.split("?", 1)[0]
        if path in self.server.files:
            body, kind = self.server.files[path]
            self._send(HTTPStatus.OK, kind, body)
        elif path == "/state.json":
            _, snapshot = self.server.hub.snapshot()
            self._send(HTTPStatus.OK, "application/json", json.dumps(snapshot).encode())
        elif path == "/events":
            self._stream()
        else:
            self._send(HTTPStatus.NOT_FOUND, "text/plain; charset=utf-8", b"not found\n")

    def _last_event_id(self) -> int | None:
        value = self.headers.get("Last-Event-ID", "")
        return int(value) if value.isdigit() else None

    def _stream(self) -> None:
        hub = self.server.hub
        if not hub.join():
            self._send(
                HTTPStatus.SERVICE_UNAVAILABLE,
                "text/plain; charset=utf-8",
                b"too many dashboard pages open\n",
            )
            return
        try:
            self.close_connection = True
            self._headers(HTTPStatus.OK, "text/event-stream", None)
            if self.command == "HEAD":
                return
            last = self._last_event_id()
            while True:
                if last is None:
                    last, text = hub.snapshot_event()
                    self.wfile.write(b"retry: 1000\n" + text.encode())
                    self.wfile.flush()
                news = hub.events_after(last, KEEPALIVE)
                if news is None:
                    if hub.closed:
                        return
                    last = None
                    continue
                last, texts = news
                self.wfile.write("".join(texts).encode() if texts else b": idle\n\n")
                self.wfile.flush()
        except (BrokenPipeError, ConnectionResetError):
            return
        finally:
            hub.leave()
