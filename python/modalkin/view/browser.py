"""A screenshot of a page in headless Chromium (Debian's `chromium`), WebGL in software (SwiftShader):
what the viewer's test and the README's screenshot use."""

import shutil
import subprocess
import tempfile
from pathlib import Path

# Quiet on a machine without a network or a GPU: no background connections, no first-run work.
FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu-sandbox", "--use-angle=swiftshader",
         "--enable-unsafe-swiftshader", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--disable-quic", "--no-first-run", "--hide-scrollbars", "--mute-audio"]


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
