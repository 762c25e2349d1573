"""A headless Chromium driven over --remote-debugging-pipe (the DevTools protocol on fds 3
and 4, NUL-terminated JSON): no port, no websocket library, and the browser dies with its
process group. Used by scope_browser_test.py."""
import base64
import json
import os
import signal
import subprocess
import tempfile
import threading


class BrowserError(RuntimeError):
    pass


class Chromium:
    def __init__(self, exe, width=1400, height=1100, timeout=30.0):
        self.timeout = timeout
        self.profile = tempfile.TemporaryDirectory(prefix="obsctl_scope_chromium_")
        to_browser_r, self._to_browser = os.pipe()
        self._from_browser, from_browser_w = os.pipe()

        def child_fds():
            # The protocol's fds; setsid so the test can end the browser's whole group.
            os.dup2(to_browser_r, 3)
            os.dup2(from_browser_w, 4)
            os.setsid()

        args = [exe, "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--user-data-dir=" + self.profile.name, "--remote-debugging-pipe",
                "--window-size=%d,%d" % (width, height), "--hide-scrollbars", "--no-first-run",
                "--no-default-browser-check", "--disable-extensions", "--disable-sync",
                "--disable-background-networking", "--disable-component-update", "--mute-audio",
                "--disable-background-timer-throttling", "--disable-renderer-backgrounding",
                "--disable-backgrounding-occluded-windows", "about:blank"]
        self.log = open(os.path.join(self.profile.name, "chromium.log"), "wb")
        self.proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=self.log, stderr=self.log,
                                     preexec_fn=child_fds, pass_fds=(3, 4))
        os.close(to_browser_r)
        os.close(from_browser_w)
        self._next_id = 0
        self._replies = {}
        self._cond = threading.Condition()
        self._closed = False
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        buf = b""
        while True:
            try:
                chunk = os.read(self._from_browser, 1 << 16)
            except OSError:
                chunk = b""
            if not chunk:
                with self._cond:
                    self._closed = True
                    self._cond.notify_all()
                return
            buf += chunk
            while b"\0" in buf:
                msg, buf = buf.split(b"\0", 1)
                m = json.loads(msg)
                if "id" in m:
                    with self._cond:
                        self._replies[m["id"]] = m
                        self._cond.notify_all()

    def send(self, method, params=None, session=None):
        with self._cond:
            self._next_id += 1
            mid = self._next_id
        msg = {"id": mid, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._to_browser, json.dumps(msg).encode() + b"\0")
        with self._cond:
            ok = self._cond.wait_for(lambda: mid in self._replies or self._closed, timeout=self.timeout)
            if mid not in self._replies:
                raise BrowserError("%s: %s" % (method, "browser exited" if self._closed else "no answer"))
            reply = self._replies.pop(mid)
        if "error" in reply:
            raise BrowserError("%s: %s" % (method, reply["error"]))
        return reply["result"]

    def open(self, url):
        """A new tab at url; returns a Page."""
        target = self.send("Target.createTarget", {"url": url})["targetId"]
        session = self.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        return Page(self, target, session)

    def close(self):
        try:
            if self.proc.poll() is None:
                os.killpg(self.proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self.proc.wait()
        for fd in (self._to_browser, self._from_browser):
            try:
                os.close(fd)
            except OSError:
                pass
        self.log.close()
        self.profile.cleanup()


class Page:
    def __init__(self, browser, target, session):
        self.browser, self.target, self.session = browser, target, session

    def eval(self, expression):
        """The expression's value (awaited when a promise), as JSON; JS errors raise."""
        r = self.browser.send("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                                   "awaitPromise": True}, self.session)
        if "exceptionDetails" in r:
            raise BrowserError("%s: %s" % (expression, r["exceptionDetails"]))
        return r["result"].get("value")

    def mouse(self, kind, x, y):
        """A real mouse event (mousePressed, mouseMoved, mouseReleased) at page pixels x, y."""
        self.browser.send("Input.dispatchMouseEvent", {"type": kind, "x": x, "y": y, "button": "left",
                                                       "buttons": 0 if kind == "mouseReleased" else 1,
                                                       "clickCount": 1}, self.session)

    def screenshot(self):
        r = self.browser.send("Page.captureScreenshot", {"format": "png"}, self.session)
        return base64.b64decode(r["data"])

    def close(self):
        self.browser.send("Target.closeTarget", {"targetId": self.target})
