"""Shared arms for the tests. Run with the set-up's .venv: .venv/bin/python3 -m pytest python/tests"""

import math

import numpy as np
import pytest

import modalkin as mk

from constant_curvature import rigid


def pytest_report_header(config):
    return f"modalkin {mk.__version__} from {mk.__file__}"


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


# One arm per section kind, with offsets that tilt and translate and a base mount.
def kind_arms(model):
    offsets3, offsets2 = tilted_offsets(3), tilted_offsets(2)
    return {
        "extensors": mk.Arm([mk.SectionParameters(0.15, 0.0125, -0.01, 0.06)] * 3, offsets3, base_mount(), model=model),
        "extensible_bending": mk.Arm([mk.ExtensibleBendingParameters(2.5, 0.1, 0.2)] * 3, offsets3, base_mount(),
                                     model=model),
        "inextensible_bending": mk.Arm([mk.InextensibleBendingParameters(0.12, math.pi)] * 2, offsets2, model=model),
        "tendon_pairs": mk.Arm([mk.TendonPairsParameters(0.2, 0.01, 0.012)] * 2, offsets2, base_mount(), model=model),
    }
