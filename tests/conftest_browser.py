"""Headless Chromium driven over the DevTools protocol (no playwright, no
browser download): Debian's /usr/bin/chromium, installed by
.ci/install_browser.sh.  Used by tests/acausal/test_viz.py.

WebGL renders headless through ANGLE on SwiftShader (CPU), which Chromium
picks by itself even with --disable-gpu; the two flags in GL_FLAGS make that
explicit.  (--use-gl=swiftshader, the old spelling, disables WebGL on current
Chromium.)
"""

from __future__ import annotations

import base64
import io
import itertools
import json
import os
import shutil
import subprocess
import tempfile
import time
import urllib.request

CHROMIUM = "/usr/bin/chromium"

BASE_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
)
GL_FLAGS = ("--use-angle=swiftshader", "--enable-unsafe-swiftshader")


def have_chromium() -> bool:
    return os.path.exists(CHROMIUM) and os.access(CHROMIUM, os.X_OK)


class Chromium:
    """One headless Chromium with one page, controlled over CDP."""

    def __init__(self, width: int = 1000, height: int = 700, timeout: float = 20.0):
        import websockets.sync.client as wsc  # a dependency of viser

        self.dir = tempfile.mkdtemp(prefix="acausal-chromium-")
        self._log = open(os.path.join(self.dir, "stderr.log"), "wb")
        args = [
            CHROMIUM,
            *BASE_FLAGS,
            *GL_FLAGS,
            f"--user-data-dir={self.dir}",
            "--remote-debugging-address=127.0.0.1",
            "--remote-debugging-port=0",
            f"--window-size={width},{height}",
            "about:blank",
        ]
        self.proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=self._log)
        self.ws = None
        try:
            port_file = os.path.join(self.dir, "DevToolsActivePort")
            end = time.monotonic() + timeout
            port = None
            while time.monotonic() < end:
                if self.proc.poll() is not None:
                    raise RuntimeError(f"chromium exited with {self.proc.returncode}: {self.stderr()}")
                try:
                    with open(port_file) as f:
                        lines = f.read().split()
                    if len(lines) >= 2:
                        port = int(lines[0])
                        break
                except OSError:
                    pass
                time.sleep(0.05)
            if port is None:
                raise RuntimeError(f"chromium did not open its DevTools port: {self.stderr()}")
            page = None
            while time.monotonic() < end and page is None:
                try:
                    with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=5) as r:
                        targets = json.load(r)
                    page = next((t for t in targets if t.get("type") == "page"), None)
                except OSError:
                    pass
                if page is None:
                    time.sleep(0.05)
            if page is None:
                raise RuntimeError("chromium has no page target")
            self.ws = wsc.connect(page["webSocketDebuggerUrl"], max_size=2**28, open_timeout=timeout)
            self._ids = itertools.count(1)
            self.events: list[dict] = []
            self.cmd("Page.enable")
            self.cmd("Runtime.enable")
            self.cmd(
                "Emulation.setDeviceMetricsOverride",
                width=width,
                height=height,
                deviceScaleFactor=1,
                mobile=False,
            )
        except BaseException:
            self.close()
            raise

    def stderr(self) -> str:
        try:
            with open(os.path.join(self.dir, "stderr.log"), "rb") as f:
                return f.read()[-2000:].decode(errors="replace")
        except OSError:
            return ""

    def cmd(self, method: str, timeout: float = 30.0, **params):
        i = next(self._ids)
        self.ws.send(json.dumps({"id": i, "method": method, "params": params}))
        end = time.monotonic() + timeout
        while True:
            left = end - time.monotonic()
            if left <= 0:
                raise TimeoutError(f"CDP {method} got no answer in {timeout} s")
            msg = json.loads(self.ws.recv(timeout=left))
            if msg.get("id") == i:
                if "error" in msg:
                    raise RuntimeError(f"CDP {method}: {msg['error']}")
                return msg.get("result", {})
            self.events.append(msg)

    def navigate(self, url: str) -> None:
        self.cmd("Page.navigate", url=url)

    def eval(self, expr: str, timeout: float = 30.0):
        r = self.cmd("Runtime.evaluate", timeout=timeout, expression=expr, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"JS error in {expr!r}: {r['exceptionDetails']}")
        return r.get("result", {}).get("value")

    def wait_for(self, expr: str, timeout: float = 30.0, poll: float = 0.2):
        """Poll a JS expression until it is truthy; return its value."""
        end = time.monotonic() + timeout
        while True:
            v = self.eval(expr)
            if v:
                return v
            if time.monotonic() > end:
                raise TimeoutError(f"timed out waiting for {expr!r}")
            time.sleep(poll)

    def click(self, x: float, y: float) -> None:
        for typ in ("mouseMoved", "mousePressed", "mouseReleased"):
            self.cmd("Input.dispatchMouseEvent", type=typ, x=x, y=y, button="left", clickCount=1)

    def rect(self, selector: str, index: int = 0):
        """(x, y, w, h) of the index-th element matching a CSS selector."""
        return self.wait_for(
            f"(() => {{ const e = document.querySelectorAll({json.dumps(selector)})[{index}];"
            " if (!e) return null; const r = e.getBoundingClientRect();"
            " return r.width > 0 ? [r.x, r.y, r.width, r.height] : null; })()"
        )

    def click_text(self, selector: str, text: str) -> None:
        """Click the middle of the first element matching selector whose text is `text`."""
        x, y, w, h = self.wait_for(
            f"(() => {{ const e = [...document.querySelectorAll({json.dumps(selector)})]"
            f".find(e => e.innerText.trim() === {json.dumps(text)});"
            " if (!e) return null; const r = e.getBoundingClientRect();"
            " return r.width > 0 ? [r.x, r.y, r.width, r.height] : null; })()"
        )
        self.click(x + w / 2, y + h / 2)

    def hide_notifications(self) -> None:
        """Hide Mantine toasts (e.g. viser's 'Software WebGL rendering detected')."""
        self.eval(
            "(() => { const s = document.createElement('style');"
            " s.textContent = '.mantine-Notifications-root{display:none !important}';"
            " document.head.appendChild(s); return 1; })()"
        )

    def screenshot(self, path: str | None = None):
        """Screenshot as an RGB numpy array (H, W, 3)."""
        import numpy as np
        from PIL import Image  # pillow comes with viser (through imageio)

        data = base64.b64decode(self.cmd("Page.captureScreenshot", format="png")["data"])
        if path:
            with open(path, "wb") as f:
                f.write(data)
        return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))

    def close(self) -> None:
        if self.ws is not None:
            try:
                self.ws.close()
            except Exception:
                pass
            self.ws = None
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(10)
        self._log.close()
        shutil.rmtree(self.dir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
