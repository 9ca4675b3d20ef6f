"""Headless Chromium driven through the DevTools protocol over a pipe (``--remote-debugging-pipe``:
no websocket client needed), for the dashboard's screenshot and its browser test."""

from __future__ import annotations

import base64
import json
import os
import shutil
import signal
import subprocess
import tempfile
import time
from pathlib import Path


def chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


class Browser:
    """Headless Chromium, spoken to in DevTools protocol messages (JSON, NUL-terminated) on fds 3/4."""

    def __init__(self, profile: Path):
        """``profile``: a fresh folder, Chromium's user data for this run only."""
        executable = chromium()
        if executable is None:
            raise FileNotFoundError("chromium is not installed")
        to_browser, self._commands = os.pipe()
        self._replies, from_browser = os.pipe()

        def descriptors() -> None:
            os.dup2(to_browser, 3)
            os.dup2(from_browser, 4)

        command = [
            executable, "--headless=new", "--remote-debugging-pipe", f"--user-data-dir={profile}",
            "--no-first-run", "--disable-gpu", "--disable-extensions", "--window-size=1400,2000",
            "about:blank",
        ]  # fmt: skip
        if os.geteuid() == 0:
            command.insert(1, "--no-sandbox")  # Chromium refuses to run as root inside its sandbox
        self.process = subprocess.Popen(
            command,
            preexec_fn=descriptors,
            close_fds=False,
            stdout=subprocess.DEVNULL,
            stderr=open(profile / "chromium.log", "w"),  # noqa: SIM115  (closed with the process's end)
            start_new_session=True,
        )
        os.close(to_browser)
        os.close(from_browser)
        self._buffer = b""
        self._next_id = 0
        self.session = ""

    def call(self, method: str, params: dict | None = None, timeout: float = 30.0) -> dict:
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params or {}}
        if self.session:
            message["sessionId"] = self.session
        os.write(self._commands, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            while b"\0" in self._buffer:
                raw, self._buffer = self._buffer.split(b"\0", 1)
                reply = json.loads(raw)
                if reply.get("id") == self._next_id:
                    if "error" in reply:
                        raise RuntimeError(f"{method}: {reply['error']}")
                    return reply.get("result", {})
            chunk = os.read(self._replies, 1 << 20)
            if not chunk:
                raise RuntimeError(f"{method}: chromium closed the pipe")
            self._buffer += chunk
        raise TimeoutError(method)

    def open(self, url: str) -> None:
        target = self.call("Target.createTarget", {"url": url})["targetId"]
        self.session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        self.call("Page.enable")
        self.call("Runtime.enable")

    def evaluate(self, expression: str):
        reply = self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True})
        if "exceptionDetails" in reply:
            raise RuntimeError(f"page script failed: {reply['exceptionDetails']}")
        return reply["result"].get("value")

    def screenshot(self, path: Path) -> None:
        data = self.call("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True})["data"]
        path.write_bytes(base64.b64decode(data))

    def stop(self) -> None:
        if self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGTERM)
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGKILL)
                self.process.wait()


# true once the page has loaded and its event stream is open (before, the tab may still be blank)
PAGE_CONNECTED = "(document.getElementById('connection') || {dataset: {}}).dataset.connected === 'true'"


def wait_until_connected(browser: Browser, url: str, budget: float) -> None:
    deadline = time.monotonic() + budget
    while not browser.evaluate(PAGE_CONNECTED):
        if time.monotonic() > deadline:
            raise RuntimeError(f"{url} did not connect within {budget:.0f} s")
        time.sleep(0.2)


def screenshot(url: str, path: Path, budget: float = 30.0) -> None:
    """A PNG of the page at ``url`` once it is connected and drawn; OSError or RuntimeError saying
    why not."""
    with tempfile.TemporaryDirectory(prefix="plp_dashboard_chromium_") as profile:
        browser = Browser(Path(profile))
        try:
            browser.open(url)
            wait_until_connected(browser, url, budget)
            time.sleep(0.5)  # the snapshot drawn
            browser.screenshot(path)
        finally:
            browser.stop()
