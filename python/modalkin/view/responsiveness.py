"""The dynamics panel driven in a browser page (browser.Page) and timed against the simulation: a force
typed into a slider's number box, until the simulation applies it. What the viewer's test and
bench_viewer.py measure the page's responsiveness with."""

import time

from .live import force_label


def wait_until_ready(page, viewer, *, timeout: float = 60.0) -> tuple[float, float]:
    """Waits until the page shows the force sliders of viewer's live simulation, then until the page has
    settled (Page.wait_until_settled): (seconds it took to settle, seconds of long tasks meanwhile).
    Raises RuntimeError when either does not happen."""
    label = force_label(viewer.live.arm.joint_names[0])
    deadline = time.perf_counter() + timeout
    while page.focus_box(label) is None:
        if time.perf_counter() > deadline:
            raise RuntimeError(f"the page built no force sliders within {timeout:g} s")
        time.sleep(0.1)
    settled, waited, busy = page.wait_until_settled()
    if not settled:
        raise RuntimeError(f"the page was still busy after {waited:.1f} s ({busy:.1f} s of long tasks)")
    return waited, busy


def type_force(page, viewer, j: int, value: float, *, timeout: float = 15.0) -> float:
    """Types value (N or N m) into force j's box in the page, then Enter: the seconds until the
    simulation's applied forces have it. Raises RuntimeError after timeout seconds."""
    live = viewer.live
    if page.focus_box(force_label(live.arm.joint_names[j])) is None:
        raise RuntimeError(f"the page has no slider for force {j}")
    typed = time.perf_counter()
    page.type_text(f"{value:g}", enter=True)
    while abs(live.applied_tau[j] - value) > viewer._force_sliders[j].step:
        if time.perf_counter() - typed > timeout:
            raise RuntimeError(f"force {j} typed as {value:g} in the page: not applied after {timeout:g} s")
        time.sleep(0.0005)
    return time.perf_counter() - typed
