"""The arm's backbone as a swept tube: a ring of vertices in each backbone frame's x-y plane (the viewer's
meshes and modalkin.plot's surfaces)."""

import numpy as np
import numpy.typing as npt


def ring_faces(rings: int, sides: int) -> npt.NDArray[np.uint32]:
    """Triangles joining consecutive rings of `sides` vertices (two per quad), (2 sides (rings - 1), 3)."""
    k = np.arange(rings - 1)[:, None] * sides
    j = np.arange(sides)[None, :]
    a, b = k + j, k + (j + 1) % sides
    c, d = a + sides, b + sides
    return np.concatenate([np.stack([a, b, d], -1), np.stack([a, d, c], -1)], axis=1).reshape(-1, 3).astype(np.uint32)


def tube_vertices(frames: npt.NDArray[np.float64], radius: float, sides: int) -> npt.NDArray[np.float32]:
    """frames (count, 4, 4) along the backbone -> vertices (count sides, 3): circles of `radius` (m) about
    each frame's origin in its x-y plane (the section's cross-section, normal to the backbone's z)."""
    angle = np.linspace(0.0, 2.0 * np.pi, sides, endpoint=False)
    circle = np.stack([np.cos(angle), np.sin(angle)], axis=1) * radius  # (sides, 2)
    x, y, p = frames[:, None, :3, 0], frames[:, None, :3, 1], frames[:, None, :3, 3]
    return (p + circle[None, :, :1] * x + circle[None, :, 1:] * y).reshape(-1, 3).astype(np.float32)
