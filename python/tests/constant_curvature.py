"""An independent numpy implementation of the constant-curvature arm, for the tests.

Written from the textbook transform (Webster and Jones 2010) and the kinds' maps as the C++ headers
document them, not from modalkin's code: a section with bending vector b = theta (cos phi, sin phi)
and arc length s has

    R = Rz(phi) Ry(theta) Rz(-phi),   p = (s / theta) ((1 - cos theta) cos phi, (1 - cos theta) sin phi, sin theta),

and the first fraction x of it is the section with b x and s x. The arm at xi is the product of the
whole sections before ceil(xi), the fraction of section ceil(xi), each followed by its joint offset
(after_offset at an integer xi), on the base mount.
"""

import math

import numpy as np


def section_transform(bx, by, s):
    theta = math.hypot(bx, by)
    T = np.eye(4)
    if theta < 1e-300:
        T[2, 3] = s
        return T
    phi = math.atan2(by, bx)
    c, sn, C, S = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    Rz = np.array([[c, -sn, 0], [sn, c, 0], [0, 0, 1]])
    Ry = np.array([[C, 0, S], [0, 1, 0], [-S, 0, C]])
    T[:3, :3] = Rz @ Ry @ Rz.T
    r = s / theta
    T[:3, 3] = [r * (1 - C) * c, r * (1 - C) * sn, r * S]
    return T


def extensor_configuration(section, q):
    """The paper's three extensors at 0, 120, 240 degrees (appendix A)."""
    l1, l2, l3 = q
    r = section.radius
    return ((l2 + l3 - 2 * l1) / (3 * r), math.sqrt(3) * (l3 - l2) / (3 * r),
            section.rest_length + (l1 + l2 + l3) / 3)


def extensible_configuration(section, q):
    return q[0], q[1], q[2]


def inextensible_configuration(section, q):
    return q[0], q[1], section.length


def tendon_configuration(section, q):
    return q[0] / section.radius, q[1] / section.radius, section.length


def arm_pose(configurations, offsets, xi, base=None):
    """configurations: [(bx, by, s)] per section; offsets: (N, 4, 4); xi in [0, N]."""
    N = len(configurations)
    T = np.eye(4) if base is None else np.array(base, dtype=float)
    for k, (bx, by, s) in enumerate(configurations):
        if xi <= k:
            break
        x = min(1.0, xi - k)
        T = T @ section_transform(bx * x, by * x, s * x)
        if x == 1.0:
            T = T @ offsets[k]
    return T


def pose_of(design, q, xi, configuration):
    """design: the values the test built the arm from (conftest.Design), never read back from the arm."""
    dof = design.dof
    configs = [configuration(section, q[dof * k:dof * (k + 1)]) for k, section in enumerate(design.sections)]
    return arm_pose(configs, design.offsets, xi, design.base)


def rz(angle):
    T = np.eye(4)
    c, s = math.cos(angle), math.sin(angle)
    T[:2, :2] = [[c, -s], [s, c]]
    return T


def rigid(rx, ry, rz_angle, p):
    """A rigid transform: rotations about x, y, z (rad) in that order, then the translation p (m)."""
    cx, sx, cy, sy = math.cos(rx), math.sin(rx), math.cos(ry), math.sin(ry)
    Rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    Ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    T = rz(rz_angle)
    T[:3, :3] = T[:3, :3] @ Ry @ Rx
    T[:3, 3] = p
    return T
