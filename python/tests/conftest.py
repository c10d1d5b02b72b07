"""Shared arms for the tests. Run with the set-up's .venv: .venv/bin/python3 -m pytest python/tests"""

import math
import os
from typing import NamedTuple

import numpy as np
import pytest

import modalkin as mk

from constant_curvature import rigid


def pytest_report_header(config):
    return f"modalkin {mk.__version__} from {mk.__file__}"


def pytest_sessionfinish(session, exitstatus):
    """In CI (CI=true) a skipped test fails the run: a skip there means something is missing."""
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    skipped = reporter.stats.get("skipped", []) if reporter is not None else []
    if skipped and os.environ.get("CI") == "true" and exitstatus == 0:
        print(f"\nFAILED: {len(skipped)} skipped in CI, which allows no skip (see the short summary above)")
        session.exitstatus = 1


def tilted_offsets(n):
    """Offsets that rotate about every axis and translate: what the prototype's Rz offsets never test."""
    return np.array([rigid(0.1 * (k + 1), -0.07 * k, 0.3 + k, [0.002 * k, -0.001, 0.003]) for k in range(n)])


def base_mount():
    return rigid(0.2, -0.1, 0.5, [0.1, -0.2, 0.3])


@pytest.fixture(scope="session")
def prototype():
    return mk.prototype_arm()


def random_joints(arm, count, seed=0):
    """Configurations inside the feasible set (the box, then projected onto a disk where there is one)."""
    rng = np.random.default_rng(seed)
    lower, upper = arm.lower_limits, arm.upper_limits
    Q = lower + (upper - lower) * rng.random((count, arm.num_joints))
    return arm.project_to_limits(Q)


class Design(NamedTuple):
    """What a test builds an arm from: the numpy reference reads these, never the arm's own data."""
    sections: list
    offsets: np.ndarray
    base: np.ndarray
    dof: int


# One arm per section kind, with offsets that tilt and translate and a base mount (none for one kind).
def kind_designs():
    offsets3, offsets2 = tilted_offsets(3), tilted_offsets(2)
    return {
        "extensors": Design([mk.SectionParameters(0.15, 0.0125, -0.01, 0.06)] * 3, offsets3, base_mount(), 3),
        "extensible_bending": Design([mk.ExtensibleBendingParameters(2.5, 0.1, 0.2)] * 3, offsets3, base_mount(), 3),
        "inextensible_bending": Design([mk.InextensibleBendingParameters(0.12, math.pi)] * 2, offsets2, np.eye(4), 2),
        "tendon_pairs": Design([mk.TendonPairsParameters(0.2, 0.01, 0.012)] * 2, offsets2, base_mount(), 2),
    }


def kind_arms(model):
    return {kind: mk.Arm(d.sections, d.offsets, d.base, model=model) for kind, d in kind_designs().items()}


def prototype_design():
    """The paper's prototype as the paper describes it: three extensor sections, Rz(pi/3) offsets."""
    rz = np.eye(4)
    rz[:2, :2] = [[math.cos(math.pi / 3), -math.sin(math.pi / 3)], [math.sin(math.pi / 3), math.cos(math.pi / 3)]]
    return Design([mk.SectionParameters(0.15, 0.0125, 0.0, 0.06)] * 3, np.array([rz] * 3), np.eye(4), 3)


def rotation_angle(A, B):
    """The angle between two rotations from the chord |A - B|_F = 2 sqrt(2) sin(angle / 2), each first taken
    to its nearest rotation (U V^T of its SVD: a truncated model's R is orthonormal only to its order),
    apart from the library's log map."""
    def nearest(R):
        U, _, Vt = np.linalg.svd(np.asarray(R, dtype=float))
        return U @ Vt
    chord = np.linalg.norm(nearest(A) - nearest(B))
    return 2.0 * np.arcsin(min(1.0, chord / (2.0 * np.sqrt(2.0))))
