"""Rigid transforms for building arms (base mounts, joint offsets) and placing trackers, in the arm
files' terms: a rotation as an axis times its angle (rad), a translation (m), a 4 x 4 homogeneous
transform::

    from modalkin.transforms import rigid
    ceiling = rigid([math.pi, 0, 0], [0.0, 0.0, 1.5])   # hung 1.5 m up, z down
"""

import math

import numpy as np

__all__ = ["axis_angle", "rigid", "rotation"]


def _vector3(value, what):
    v = np.asarray(value, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{what}: expected 3 finite numbers, got {np.asarray(value).shape} {value!r}")
    return v


def rotation(axis_angle) -> np.ndarray:
    """The (3, 3) rotation about axis_angle's direction by its norm (rad), by Rodrigues' formula."""
    v = _vector3(axis_angle, "axis_angle")
    angle = float(np.linalg.norm(v))
    if angle == 0.0:
        return np.eye(3)
    k = v / angle
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * K @ K


def rigid(axis_angle=(0.0, 0.0, 0.0), translation=(0.0, 0.0, 0.0)) -> np.ndarray:
    """The (4, 4) transform [rotation(axis_angle), translation; 0 0 0 1]: rotate, then translate (m)."""
    T = np.eye(4)
    T[:3, :3] = rotation(axis_angle)
    T[:3, 3] = _vector3(translation, "translation")
    return T


def axis_angle(R) -> np.ndarray:
    """rotation's inverse: the (3,) axis times angle of a rotation matrix R, the angle in [0, pi]."""
    R = np.asarray(R, dtype=float)
    if R.shape != (3, 3) or not np.all(np.isfinite(R)):
        raise ValueError(f"R: expected a finite (3, 3) rotation, got shape {R.shape}")
    if np.abs(R.T @ R - np.eye(3)).max() > 1e-6 or np.linalg.det(R) < 0:
        raise ValueError("R: not a rotation (R^T R != I or det R < 0)")
    cos = min(1.0, max(-1.0, (np.trace(R) - 1.0) / 2.0))
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2.0  # sin(angle) * axis
    sin = float(np.linalg.norm(w))
    angle = math.atan2(sin, cos)
    if cos >= 0.0:  # angle <= pi / 2: the skew part gives the axis (and, near 0, the vector itself)
        return w * (angle / sin) if sin > 0.0 else w
    # Beyond pi / 2 the skew part fades (sin -> 0 at pi); the symmetric part does not:
    # (R + R^T) / 2 = cos I + (1 - cos) k k^T, with 1 - cos >= 1. Its largest column gives the axis.
    B = ((R + R.T) / 2.0 - cos * np.eye(3)) / (1.0 - cos)
    i = int(np.argmax(np.diag(B)))
    k = B[:, i] / math.sqrt(B[i, i])
    return (k if np.dot(k, w) >= 0.0 else -k) * angle
