"""modalkin.view: an interactive 3D viewer of modalkin arms in the browser (viser).

    python -m modalkin.view                 # the prototype, on http://127.0.0.1:8080
    python -m modalkin.view --port 0        # any free port (printed)

From a script or a notebook::

    from modalkin.view import view
    viewer = view()            # returns at once; open viewer.url
    viewer.set_joint(1, 0.05)  # what the panel's slider does
    viewer.move_target([0.1, 0.05, 0.4])
    viewer.stop()
"""

from .viewer import ARMS, MODES, Solve, Viewer, view

__all__ = ["ARMS", "MODES", "Solve", "Viewer", "view"]
