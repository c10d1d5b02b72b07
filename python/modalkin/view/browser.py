"""Headless Chromium (Debian's `chromium`), WebGL in software (SwiftShader): a page's screenshot, and a
page driven through the DevTools protocol (Page). What the viewer's tests and its screenshots use."""

import os
import shutil
import signal
import subprocess
import tempfile
from pathlib import Path

# Quiet on a machine without a network or a GPU: no background connections, no first-run work.
FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu-sandbox", "--use-angle=swiftshader",
         "--enable-unsafe-swiftshader", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--disable-quic", "--no-first-run", "--hide-scrollbars", "--mute-audio"]


# Resolves once no long task (the Long Tasks API's: a main-thread task over 50 ms) has run for `quiet` ms (or at `limit` ms): {settled, waited (ms), busy (ms)}.
SETTLED = """new Promise(resolve => {
  const start = performance.now();
  let last = start, busy = 0;
  const observer = new PerformanceObserver(list => {
    for (const e of list.getEntries()) { last = Math.max(last, e.startTime + e.duration); busy += e.duration; }
  });
  observer.observe({type: 'longtask'});
  const check = () => {
    const now = performance.now();
    if (now - last >= %(quiet)f || now - start >= %(limit)f) {
      observer.disconnect();
      resolve({settled: now - last >= %(quiet)f, waited: now - start, busy: busy});
    } else setTimeout(check, 50);
  };
  check();
})"""


# The text box of the control labelled %s (a JSON string): focused with its text selected, its value
# returned; null before the page has that control.
FOCUS_BOX = """(() => {
  const label = [...document.querySelectorAll('*')].find(e => e.childElementCount == 0 && e.textContent.trim() == %s);
  let row = label;
  while (row && !row.querySelector('input:not([type=range]):not([type=hidden])')) row = row.parentElement;
  if (!row) return null;
  const box = row.querySelector('input:not([type=range]):not([type=hidden])');
  box.focus();
  box.select();
  return box.value;
})()"""


def pinned_resolution(url: str) -> str:
    """url with viser's canvas resolution pinned (its dev setting fixedDpr=1). viser lowers and raises
    the resolution when frames are slow; in software WebGL each change reallocates the drawing buffer,
    a main-thread stall of 0.2-0.4 s every few seconds on a page drawing at 30 Hz."""
    from urllib.parse import urlencode, urlsplit, urlunsplit, parse_qsl

    parts = urlsplit(url)
    query = dict(parse_qsl(parts.query))
    query.setdefault("fixedDpr", "1")
    return urlunsplit(parts._replace(query=urlencode(query)))


def chromium() -> str | None:
    """The Chromium executable, or None."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    return None


def screenshot(url: str, path, *, size=(1280, 800), wait_ms: int = 20000, timeout: float = 180.0) -> Path:
    """Loads url and writes a PNG of it to path after wait_ms of the page's (virtual) time."""
    browser = chromium()
    if browser is None:
        raise RuntimeError("no Chromium found (Debian: apt-get install chromium)")
    path = Path(path).resolve()
    with tempfile.TemporaryDirectory() as profile:
        command = [browser, *FLAGS, f"--user-data-dir={profile}", f"--window-size={size[0]},{size[1]}",
                   f"--screenshot={path}", f"--virtual-time-budget={wait_ms}", url]
        run = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    if run.returncode != 0 or not path.exists():
        raise RuntimeError(f"chromium failed ({run.returncode}): {run.stderr[-2000:]}")
    return path


class Page:
    """A page open in headless Chromium and driven through its DevTools protocol (over `websockets`,
    which viser brings): JavaScript evaluated in the page, text typed as a user types it. What the
    dynamics mode's browser test measures the page's responsiveness with. A viser page opens with its
    resolution pinned (pinned_resolution)."""

    def __init__(self, url: str, *, size=(1280, 1000), timeout: float = 60.0):
        import json
        import time
        import urllib.request

        from websockets.sync.client import connect

        browser = chromium()
        if browser is None:
            raise RuntimeError("no Chromium found (Debian: apt-get install chromium)")
        # Chromium's helper processes outlive a killed browser for a moment, writing to the profile:
        # they are killed as a group, and what they leave behind does not fail the cleanup.
        self._profile = tempfile.TemporaryDirectory(ignore_cleanup_errors=True)
        command = [browser, *FLAGS, f"--user-data-dir={self._profile.name}", f"--window-size={size[0]},{size[1]}",
                   "--remote-debugging-port=0", pinned_resolution(url)]
        self._process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                         start_new_session=True)
        port_file = Path(self._profile.name) / "DevToolsActivePort"
        deadline = time.monotonic() + timeout
        while not (port_file.exists() and port_file.read_text().count("\n") >= 1):
            if time.monotonic() > deadline or self._process.poll() is not None:
                self.close()
                raise RuntimeError("chromium did not open its DevTools port")
            time.sleep(0.05)
        port = int(port_file.read_text().split()[0])
        while True:  # the page's target appears once the tab is created
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=timeout) as listing:
                pages = [t for t in json.load(listing) if t.get("type") == "page"]
            if pages or time.monotonic() > deadline:
                break
            time.sleep(0.05)
        if not pages:
            self.close()
            raise RuntimeError("chromium opened no page")
        self._socket = connect(pages[0]["webSocketDebuggerUrl"], max_size=None, open_timeout=timeout)
        self._next = 0
        self.call("Emulation.setFocusEmulationEnabled", enabled=True)  # headless: keys reach the focus

    def call(self, method: str, **params):
        """One DevTools command; its result (events in between are skipped)."""
        import json

        self._next += 1
        self._socket.send(json.dumps({"id": self._next, "method": method, "params": params}))
        while True:
            message = json.loads(self._socket.recv(timeout=60))
            if message.get("id") == self._next:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return message["result"]

    def evaluate(self, expression: str):
        """The value of a JavaScript expression in the page (JSON-serialisable)."""
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"{expression[:80]}: {result['exceptionDetails'].get('text')}")
        return result["result"].get("value")

    def wait_until_settled(self, *, quiet: float = 1.0, limit: float = 45.0) -> tuple[bool, float, float]:
        """Waits until the page's main thread has run no task over 50 ms for `quiet` seconds,
        or `limit` seconds have passed: (settled, seconds waited, seconds of long tasks meanwhile). A
        page in software WebGL compiles its shaders at its first draws: seconds of long tasks."""
        r = self.evaluate(SETTLED % {"quiet": 1000 * quiet, "limit": 1000 * limit})
        return bool(r["settled"]), r["waited"] / 1000, r["busy"] / 1000

    def screenshot(self, path, *, showing: str, timeout: float = 120.0) -> Path:
        """A PNG of the page once its text includes `showing` (the panel's controls arrive over the
        websocket after the page loads: a picture taken at a fixed time may miss them) and its main
        thread has settled."""
        import base64
        import json
        import time

        deadline = time.monotonic() + timeout
        has_text = f"(document.body ? document.body.innerText : '').includes({json.dumps(showing)})"
        while not self.evaluate(has_text):
            if time.monotonic() > deadline:
                raise RuntimeError(f"the page did not show {showing!r} within {timeout} s")
            time.sleep(0.2)
        self.wait_until_settled()
        path = Path(path).resolve()
        path.write_bytes(base64.b64decode(self.call("Page.captureScreenshot", format="png")["data"]))
        return path

    def focus_box(self, label: str) -> str | None:
        """Focuses the text box of the control labelled `label` (a viser slider's number box), its text
        selected for type_text to replace: its value, or None before the page has that control."""
        import json

        return self.evaluate(FOCUS_BOX % json.dumps(label))

    def type_text(self, text: str, *, enter: bool = False) -> None:
        """Types text into the focused element, as a keyboard does (then Enter, if asked)."""
        self.call("Input.insertText", text=text)
        if enter:
            for kind in ("keyDown", "keyUp"):
                self.call("Input.dispatchKeyEvent", type=kind, key="Enter", code="Enter", windowsVirtualKeyCode=13)

    def close(self) -> None:
        socket = getattr(self, "_socket", None)
        if socket is not None:
            socket.close()
        try:
            os.killpg(self._process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self._process.wait()
        self._profile.cleanup()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
