"""A real headless browser for the tests of `derive view`: Debian's chromium, software WebGL
(SwiftShader), driven over the Chrome DevTools Protocol (CDP) on its websocket with the `websockets`
package (a dependency of viser, so of the view extra: nothing more to install).

    with Browser() as b:
        b.open("http://127.0.0.1:8080")
        png = b.screenshot()              # PNG bytes of the page
        b.eval("document.title")          # JavaScript in the page
        b.mouse("mousePressed", x, y)     # real input events: the page cannot tell them from a user's

Offline: the browser loads only the viser server's page (127.0.0.1). ``chromium_path()`` is None when
chromium is missing (.ci/run installs it).
"""

from __future__ import annotations

import base64
import json
import shutil
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path
from typing import Any

#: Window (CSS px) of the headless browser.
WIDTH, HEIGHT = 1200, 800
FLAGS = ("--headless", "--use-gl=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox",
         "--disable-gpu-sandbox", "--no-first-run", "--no-default-browser-check", "--disable-extensions",
         "--disable-background-networking", "--disable-component-update", "--mute-audio",
         f"--window-size={WIDTH},{HEIGHT}", "--remote-debugging-port=0", "--remote-allow-origins=*")


def chromium_path() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


class Browser:
    """One headless chromium with one page, driven by CDP commands (:meth:`send`)."""

    def __init__(self, timeout_s: float = 60.0) -> None:
        self.timeout_s = timeout_s
        self._next = 0

    def __enter__(self) -> "Browser":
        from websockets.sync.client import connect

        exe = chromium_path()
        if exe is None:
            raise RuntimeError("chromium is not installed (apt-get install chromium)")
        self._dir = tempfile.TemporaryDirectory(prefix="ade_chromium_", ignore_cleanup_errors=True)
        self.proc = subprocess.Popen([exe, *FLAGS, f"--user-data-dir={self._dir.name}", "about:blank"],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = Path(self._dir.name) / "DevToolsActivePort"
        deadline = time.monotonic() + self.timeout_s
        while not (port_file.exists() and port_file.read_text().count("\n") >= 1):
            if time.monotonic() > deadline or self.proc.poll() is not None:
                self.close()
                raise RuntimeError("chromium did not start its DevTools endpoint")
            time.sleep(0.1)
        port = int(port_file.read_text().splitlines()[0])
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as r:
            page = next(t for t in json.load(r) if t["type"] == "page")
        self.ws = connect(page["webSocketDebuggerUrl"], max_size=None, open_timeout=10)
        self.send("Page.enable")
        self.send("Runtime.enable")
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        ws = getattr(self, "ws", None)
        if ws is not None:
            ws.close()
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._dir.cleanup()  # chromium has exited: its profile is complete

    def send(self, method: str, **params: Any) -> dict[str, Any]:
        """One CDP command; its result (events arriving meanwhile are dropped)."""
        self._next += 1
        mid = self._next
        self.ws.send(json.dumps({"id": mid, "method": method, "params": params}))
        deadline = time.monotonic() + self.timeout_s
        while True:
            msg = json.loads(self.ws.recv(timeout=max(0.1, deadline - time.monotonic())))
            if msg.get("id") == mid:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})

    def open(self, url: str) -> None:
        self.send("Page.navigate", url=url)

    def eval(self, expression: str) -> Any:
        """The value of a JavaScript expression in the page (promises awaited)."""
        r = self.send("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expression[:80]}: {r['exceptionDetails'].get('text')}")
        return r["result"].get("value")

    def wait_for(self, expression: str, timeout_s: float = 30.0) -> Any:
        """Poll a JavaScript expression until it is truthy; its value."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            v = self.eval(expression)
            if v:
                return v
            time.sleep(0.1)
        raise TimeoutError(f"never true: {expression}")

    def screenshot(self, path: Path | None = None) -> bytes:
        """The page as PNG bytes (also written to ``path`` when given)."""
        png = base64.b64decode(self.send("Page.captureScreenshot", format="png")["data"])
        if path is not None:
            Path(path).write_bytes(png)
        return png

    def mouse(self, kind: str, x: float, y: float, buttons: int = 1) -> None:
        """A mouse event at (x, y) CSS px: kind mousePressed, mouseMoved or mouseReleased (left button)."""
        self.send("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left", buttons=buttons, clickCount=1)

    def key(self, key: str, code: str, key_code: int) -> None:
        """A key press and release (e.g. "Enter", "Enter", 13) to the focused element."""
        for kind in ("keyDown", "keyUp"):
            self.send("Input.dispatchKeyEvent", type=kind, key=key, code=code, windowsVirtualKeyCode=key_code)

    def type_text(self, text: str) -> None:
        """Text typed into the focused element."""
        self.send("Input.insertText", text=text)


def pixels(png: bytes):  # type: ignore[no-untyped-def]
    """A PNG as an (H, W, 3) uint8 array (Matplotlib's PNG reader)."""
    import io

    import matplotlib.image as mpimg
    import numpy as np

    a = mpimg.imread(io.BytesIO(png), format="png")
    return np.round(a[..., :3] * 255).astype(np.uint8)
