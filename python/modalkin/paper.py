"""The paper's scenarios (sections 5.3-5.4), in its base frame {O}: metres, ZXZ angles in radians.

The formulas of include/modalkin/paper/scenarios.hpp, which the C++ tests, benchmarks and examples
use; python/tests/test_cpp_reference.py checks these against the C++ ones point by point.
"""

import numpy as np
import numpy.typing as npt

__all__ = ["samples", "spiral", "arc", "line", "line_orientations", "sweep_position", "sweep_orientations"]


def samples(n: int = 100) -> npt.NDArray[np.float64]:
    """n parameters t = 0 .. 1, evenly spaced."""
    if n < 1:
        raise ValueError(f"n = {n}: expected 1 or more points")
    return np.linspace(0.0, 1.0, n) if n > 1 else np.zeros(1)


def spiral(n: int = 100) -> npt.NDArray[np.float64]:
    """(n, 3): the spiral of section 5.3 (Figure 17); it ends in the all-l_max straight pose (0, 0, 0.63)."""
    t = samples(n)
    r = 0.35 * np.sin(np.pi * t)
    return np.stack([r * np.cos(5 * t), r * np.sin(5 * t), 0.83 * t - 0.2], axis=1)


def arc(n: int = 100) -> npt.NDArray[np.float64]:
    """(n, 3): the arc of section 5.3."""
    t = samples(n)
    return np.stack([0.25 * np.sin(np.pi * t), np.zeros_like(t), -0.2 + 0.83 * t], axis=1)


def line(n: int = 100) -> npt.NDArray[np.float64]:
    """(n, 3): the line of section 5.4, tracked at each of line_orientations() (Figure 19)."""
    t = samples(n)
    return np.stack([0.3 - 0.2 * t, np.full_like(t, 0.1), 0.2 + 0.25 * t], axis=1)


def line_orientations() -> npt.NDArray[np.float64]:
    """(3, 3): the three ZXZ orientations (rad) of Figure 19's lines, one per row."""
    return np.array([[-np.pi / 3, -np.pi / 6, np.pi / 3], [-np.pi / 2, np.pi / 3, 0.0], [0.0, -np.pi / 3, np.pi / 3]])


def sweep_position() -> npt.NDArray[np.float64]:
    """(3,): the point of section 5.4's orientation sweep."""
    return np.array([0.0, -0.2, 0.3])


def sweep_orientations(n: int = 100) -> npt.NDArray[np.float64]:
    """(n, 3): the ZXZ angles (rad) swept at sweep_position()."""
    t = samples(n)
    return np.stack([np.pi / 2 * (2 - t), np.zeros_like(t), np.zeros_like(t)], axis=1)
