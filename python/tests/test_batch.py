"""Batch calls: each row is the single call's result, at any strides, on any number of threads, and
from two Python threads at once."""

import threading

import numpy as np
import pytest

import modalkin as mk

from conftest import kind_arms, random_joints


def rows_of(arm, method, Q, xi):
    return np.array([method(q, x) for q, x in zip(Q, np.broadcast_to(xi, len(Q)))])


@pytest.mark.filterwarnings("ignore::UserWarning")  # msf4 on the prototype warns: it is here to differ
@pytest.mark.parametrize("model", ["msf11", "exact", "cp", "msf38", "msf4"])
def test_batch_pose_is_the_single_pose_per_row(model):
    arm = mk.prototype_arm(model=model)
    Q = random_joints(arm, 101, seed=5)  # not a multiple of any lane count
    Q[0] = np.tile([0.01, 0.03, 0.05], 3)
    xi = np.linspace(0.0, 3.0, len(Q))
    for x in (xi, 3.0, 1.0, None):
        batch = arm.pose(Q, x)
        assert batch.shape == (len(Q), 4, 4) and batch.flags.c_contiguous
        single = rows_of(arm, arm.pose, Q, 3.0 if x is None else x)
        # SIMD lanes contract a*b+c differently from the scalar path: 1e-15 of the scale (C++ contract).
        np.testing.assert_allclose(batch, single, rtol=0, atol=1e-15)


@pytest.mark.parametrize("kind", ["extensible_bending", "inextensible_bending", "tendon_pairs"])
def test_batch_jacobian_of_every_kind(kind):
    arm = kind_arms("msf11")[kind]
    Q = random_joints(arm, 37, seed=6)
    xi = np.linspace(0.0, arm.num_sections, len(Q))
    J, T = arm.jacobian(Q, xi, with_pose=True)
    assert J.shape == (37, 6, arm.num_joints) and T.shape == (37, 4, 4)
    single = rows_of(arm, arm.jacobian, Q, xi)
    np.testing.assert_allclose(J, single, rtol=0, atol=1e-15 * np.abs(single).max())  # 1e-15 of the scale
    np.testing.assert_allclose(T, rows_of(arm, arm.pose, Q, xi), rtol=0, atol=1e-15)


def test_batch_backbone(prototype):
    Q = random_joints(prototype, 4, seed=7)
    frames = prototype.backbone(Q, 9)
    assert frames.shape == (4, 9, 4, 4)
    for q, f in zip(Q, frames):
        np.testing.assert_array_equal(f, prototype.backbone(q, 9))


def test_any_strides_give_the_same_rows(prototype):
    Q = random_joints(prototype, 64, seed=8)
    expected = prototype.pose(Q)
    fortran = np.asfortranarray(Q)
    wide = np.zeros((64, 20))
    wide[:, 3:12] = Q  # rows with a stride of 20 elements
    doubled = np.repeat(Q, 2, axis=0)[::2]  # every other row of a larger array
    reversed_rows = Q[::-1].copy()[::-1]  # negative row stride
    views = (fortran, wide[:, 3:12], doubled, reversed_rows, Q.T.copy().T)
    assert not any(v.flags.c_contiguous for v in views) and reversed_rows.strides[0] < 0
    for view in views:
        np.testing.assert_array_equal(prototype.pose(view), expected)
    # A single configuration at a stride.
    np.testing.assert_array_equal(prototype.pose(wide[5, 3:12]), prototype.pose(Q[5]))
    np.testing.assert_array_equal(prototype.pose(np.repeat(Q[5], 3)[::3]), prototype.pose(Q[5]))


def test_threads_give_identical_results(prototype):
    Q = random_joints(prototype, 5000, seed=9)
    one = prototype.jacobian(Q)
    for threads in (0, 2, 3):
        np.testing.assert_array_equal(prototype.jacobian(Q, threads=threads), one)
        np.testing.assert_array_equal(prototype.pose(Q, threads=threads), prototype.pose(Q))


def test_empty_batch(prototype):
    assert prototype.pose(np.zeros((0, 9))).shape == (0, 4, 4)
    assert prototype.jacobian(np.zeros((0, 9))).shape == (0, 6, 9)
    assert len(mk.solve_position(prototype, np.zeros((0, 3)))) == 0


def test_bad_rows_raise_or_become_nan(prototype):
    Q = random_joints(prototype, 10, seed=10)
    Q[3, 4] = np.nan
    with pytest.raises(ValueError, match=r"pose: row 3: q\[4\] \(section 2, actuator 2\) = nan"):
        prototype.pose(Q)
    P = prototype.pose(Q, invalid="nan")
    assert np.isnan(P[3]).all() and np.isfinite(np.delete(P, 3, axis=0)).all()
    np.testing.assert_array_equal(np.delete(P, 3, axis=0), prototype.pose(np.delete(Q, 3, axis=0)))
    xi = np.full(10, 3.0)
    xi[6] = 3.5
    Q[3, 4] = 0.01
    with pytest.raises(ValueError, match=r"jacobian: row 6: xi = 3.5 is outside \[0, 3\]"):
        prototype.jacobian(Q, xi)
    J = prototype.jacobian(Q, xi, invalid="nan")
    assert np.isnan(J[6]).all() and np.isfinite(np.delete(J, 6, axis=0)).all()


def test_two_python_threads_at_once(prototype):
    """The batch calls release the GIL: two threads run them together, each getting its own rows."""
    Q = [random_joints(prototype, 20000, seed=s) for s in (11, 12)]
    expected = [(prototype.pose(q), prototype.jacobian(q[:2000])) for q in Q]
    results, errors = [None, None], []

    def work(i):
        try:
            for _ in range(5):
                P = prototype.pose(Q[i], threads=1 + i)
                J = prototype.jacobian(Q[i][:2000])
                S = mk.solve_position(prototype, P[:50, :3, 3], threads=1 + i)
                assert S.ok.all()
            results[i] = (P, J)
        except Exception as e:  # reported in the main thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for (P, J), (P0, J0) in zip(results, expected):
        np.testing.assert_array_equal(P, P0)
        np.testing.assert_array_equal(J, J0)
