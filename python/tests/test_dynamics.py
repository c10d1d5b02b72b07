"""modalkin.Dynamics against the C++ library and against itself: the C++ results of python_reference
--dynamics (arms of every kind with every energy term, tip bodies, tilted gravity), batch rollouts
against single ones and across thread counts, controllers, statics, pickling and bad input.

The module is built for this CPU (FMA) and the reference portably, so values differ in their last
bits: M, h, tau, the energies and the holding forces agree within 1e-14 of their scale (measured:
2.3e-15 at worst); forward dynamics, M^-1 (tau - h), within that times the mass matrix's condition
number and the cancellation in tau - h; rollouts, which add up each step's rounding, within 1e-13."""

import json
import math
import os
import pickle
import subprocess

import numpy as np
import pytest

import modalkin as mk

PARAMETERS = {
    "extensors": mk.SectionParameters,
    "extensible_bending": mk.ExtensibleBendingParameters,
    "inextensible_bending": mk.InextensibleBendingParameters,
    "tendon_pairs": mk.TendonPairsParameters,
    "segmented_extensors": mk.SegmentedSectionParameters,
}


def relative(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300)


@pytest.fixture(scope="module")
def cases():
    program = os.environ.get("MODALKIN_CPP_REFERENCE")
    if not program:
        pytest.skip("MODALKIN_CPP_REFERENCE is not set (ctest sets it to the python_reference program)")
    out = subprocess.run([program, "--dynamics"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def dynamics_of(case):
    arm = mk.Arm(
        [PARAMETERS[case["kind"]](**fields) for fields in case["sections"]],
        np.array(case["joint_offsets"], dtype=float).reshape(-1, 4, 4),
        np.array(case["base"], dtype=float).reshape(4, 4),
        model=case["model"],
    )
    physics = [mk.SectionPhysics(**p) for p in case["physics"]]
    tips = [
        mk.TipBody(t["mass"], np.array(t["center"], dtype=float), np.array(t["inertia"], dtype=float).reshape(3, 3))
        for t in case["tips"]
    ]
    return mk.Dynamics(arm, physics, tips, case["gravity"], case["nodes"])


def test_every_kind_and_both_models_are_covered(cases):
    assert {c["kind"] for c in cases} == set(PARAMETERS)
    assert {c["model"] for c in cases} == {"exact", "msf11"}


def test_equations_of_motion_are_the_cpp_ones(cases):
    for case in cases:
        dyn = dynamics_of(case)
        assert dyn.kind == case["kind"] and dyn.model == case["model"] and dyn.num_nodes == case["nodes"]
        for s in case["states"]:
            M = dyn.mass_matrix(s["q"])
            assert relative(M.ravel(), s["M"]) < 1e-14, case["kind"]
            assert relative(dyn.bias_forces(s["q"], s["v"]), s["h"]) < 1e-14, case["kind"]
            assert relative(dyn.inverse_dynamics(s["q"], s["v"], s["a"]), s["tau"]) < 1e-14, case["kind"]
            assert relative(dyn.holding_forces(s["q"]), s["holding"]) < 1e-14, case["kind"]
            # M^-1 (tau - h): the difference's own rounding, amplified by M's condition number.
            amplified = np.linalg.cond(M) * np.max(np.abs(s["tau"]) + np.abs(s["h"])) / np.max(
                np.abs(np.subtract(s["tau"], s["h"])))
            assert relative(dyn.forward_dynamics(s["q"], s["v"], s["tau"]), s["forward"]) < 1e-14 * amplified
            e = dyn.energies(s["q"], s["v"])
            assert relative([e.kinetic, e.gravity, e.elastic], s["energies"]) < 1e-14, case["kind"]
            assert e.total == pytest.approx(sum(s["energies"]), rel=1e-13)
            if "tensions" in s:
                t, status = dyn.least_tensions(s["tau"], 0.5)
                assert status == mk.TensionStatus.ok
                assert relative(t, s["tensions"]) < 1e-14
                assert relative(dyn.joint_forces(s["tensions"]), s["joint_forces"]) < 1e-14
                np.testing.assert_array_equal(dyn.tensions(s["motors"], s["q"], 2000.0), s["elastic_tensions"])


def test_statics_and_rollouts_are_the_cpp_ones(cases):
    for case in cases:
        dyn = dynamics_of(case)
        eq = case["equilibrium"]
        q, status, iterations, residual = dyn.equilibrium(None, eq["q0"])
        assert status.name == eq["status"], case["kind"]
        assert relative(q, eq["q"]) < 1e-12, case["kind"]
        for r in case["rollouts"]:
            run = mk.simulate(
                dyn,
                r["q0"],
                forces=r["force"],
                duration=r["duration"],
                dt=r["dt"],
                integrator=getattr(mk.Integrator, r["integrator"]),
                record_every=r["record_every"],
            )
            assert run.status.name == r["status"], (case["kind"], r["integrator"])
            np.testing.assert_array_equal(run.t, r["t"])
            assert relative(run.q, r["q"]) < 1e-13, (case["kind"], r["integrator"])
            np.testing.assert_array_equal(run.q_final, run.q[-1])


@pytest.fixture(scope="module")
def prototype():
    return mk.prototype_dynamics(mk.prototype_arm("msf11"))


def starts(dyn, M, seed=3):
    rng = np.random.default_rng(seed)
    lo, hi = dyn.lower_limits, dyn.upper_limits
    return lo + (hi - lo) * rng.uniform(0.2, 0.8, size=(M, dyn.num_joints))


def test_batch_rollouts_equal_single_ones_bit_for_bit_on_any_thread_count(prototype):
    Q0 = starts(prototype, 6)
    V0 = 0.1 * (Q0 - Q0.mean(axis=0))
    forces = np.linspace(0.0, 2.0, prototype.num_joints)
    runs = {threads: mk.simulate(prototype, Q0, V0, forces, duration=0.2, record_every=20, threads=threads)
            for threads in (1, 2, 0)}
    assert runs[1].q.shape == (6, 11, 9) and runs[1].ok
    for threads in (2, 0):
        np.testing.assert_array_equal(runs[threads].q, runs[1].q)
        np.testing.assert_array_equal(runs[threads].v, runs[1].v)
    for r in range(6):
        one = mk.simulate(prototype, Q0[r], V0[r], forces, duration=0.2, record_every=20)
        np.testing.assert_array_equal(one.q, runs[1].q[r])
        np.testing.assert_array_equal(one.q_final, runs[1].q_final[r])
        assert one.status == runs[1].status[r]


def test_a_rollout_is_the_loop_of_steps(prototype):
    q, v = starts(prototype, 1)[0], np.zeros(9)
    tau = np.full(9, 1.5)
    run = mk.simulate(prototype, q, v, tau, duration=0.01, dt=1e-3)
    for i in range(10):
        q, v, status = prototype.step(q, v, tau, 1e-3)
        assert status == mk.StepStatus.ok
        np.testing.assert_array_equal(run.q[i + 1], q)
        np.testing.assert_array_equal(run.v[i + 1], v)


def test_per_step_and_per_rollout_forces_broadcast_as_numpy_does(prototype):
    Q0 = starts(prototype, 3)
    steps = 50
    schedule = np.sin(np.linspace(0, 3, steps))[:, None] * np.ones(9)
    per_rollout = np.stack([schedule * (1 + r) for r in range(3)])
    batch = mk.simulate(prototype, Q0, None, per_rollout, duration=0.05, record_every=10, threads=2)
    shared = mk.simulate(prototype, Q0, None, schedule, duration=0.05, record_every=10, threads=2)
    for r in range(3):
        one = mk.simulate(prototype, Q0[r], None, per_rollout[r], duration=0.05, record_every=10)
        np.testing.assert_array_equal(batch.q[r], one.q)
        one = mk.simulate(prototype, Q0[r], None, schedule, duration=0.05, record_every=10)
        np.testing.assert_array_equal(shared.q[r], one.q)
    constant = mk.simulate(prototype, Q0, None, np.full((3, 1, 9), 2.0), duration=0.05)
    np.testing.assert_array_equal(constant.q, mk.simulate(prototype, Q0, None, np.full(9, 2.0), duration=0.05).q)


def test_domain_randomisation_simulates_each_rollout_with_its_own_parameters():
    arm = mk.prototype_arm("msf11")
    rng = np.random.default_rng(5)
    models = []
    for _ in range(4):
        physics = [mk.prototype_section_physics() for _ in range(3)]
        for p in physics:
            p.mass *= rng.uniform(0.8, 1.2)
        models.append(mk.Dynamics(arm, physics, [mk.TipBody(rng.uniform(0, 0.05)) for _ in range(3)]))
    q0 = np.full(9, 0.03)
    batch = mk.simulate(models, q0, duration=0.1, record_every=10, threads=2)
    assert batch.q.shape == (4, 11, 9)
    for r, dyn in enumerate(models):
        np.testing.assert_array_equal(batch.q[r], mk.simulate(dyn, q0, duration=0.1, record_every=10).q)
    assert not np.array_equal(batch.q[0], batch.q[1])


def test_a_diverging_rollout_gets_its_status_and_the_others_are_unaffected(prototype):
    Q0 = starts(prototype, 3)
    forces = np.zeros((3, 1, 9))
    forces[1] = 1e300  # overflows the first step
    run = mk.simulate(prototype, Q0, None, forces, duration=0.05, threads=2)
    assert run.status[0] == mk.StepStatus.ok and run.status[2] == mk.StepStatus.ok
    stopped = run.failed_step[1]
    assert run.status[1] == mk.StepStatus.diverged and 0 <= stopped < 3
    assert np.isnan(run.q[1, stopped + 1:]).all() and np.isfinite(run.q[1, : stopped + 1]).all()
    np.testing.assert_array_equal(run.q_final[1], run.q[1, stopped])  # the last finite state
    for r in (0, 2):
        np.testing.assert_array_equal(run.q[r], mk.simulate(prototype, Q0[r], duration=0.05).q)


def test_pd_holds_its_target_and_computed_torque_follows_a_path(prototype):
    target = np.full(9, 0.03)
    # The PD is explicit: kd dt / (M's least eigenvalue, 1.7e-3 kg) must stay below 2.
    run = mk.simulate(prototype, np.full(9, 0.02), forces=mk.PD(target, 300.0, 1.0), duration=4.0, record_every=100)
    assert run.ok
    np.testing.assert_allclose(run.q_final, target, atol=1e-6)
    # Computed torque with the exact model along a 10 mm, 2 Hz wave: the force is held over each step
    # while the stiff elastic and damping forces change, so the tracking error is first order in dt.
    errors = []
    for dt in (1e-3, 1e-4):
        t = np.arange(round(0.4 / dt)) * dt
        phase = np.array([0, 1, 2] * 3) * 2 * np.pi / 3
        w = 2 * np.pi * 2
        path_q = 0.03 + 0.01 * np.sin(w * t)[:, None] * np.cos(phase)
        path_v = 0.01 * w * np.cos(w * t)[:, None] * np.cos(phase)
        path_a = -0.01 * w * w * np.sin(w * t)[:, None] * np.cos(phase)
        tracked = mk.simulate(prototype, path_q[0], path_v[0], mk.ComputedTorque(path_q, path_v, path_a, 400.0, 40.0),
                              duration=len(t) * dt, dt=dt)
        assert tracked.ok
        errors.append(np.max(np.abs(tracked.q[1:] - path_q)))
    assert errors[1] < 3e-4 and 5 < errors[0] / errors[1] < 20, errors


def test_equilibrium_balances_the_force_asked(prototype):
    tau = np.full(9, 25.0)
    tau[:3] += 3.0
    q, status, iterations, residual = prototype.equilibrium(tau)
    assert status == mk.StaticsStatus.converged and residual < 1e-9
    np.testing.assert_allclose(prototype.holding_forces(q), tau, atol=1e-9)
    # The unloaded arm sags under its own weight: with gravity off it stays at the rest pose.
    weightless = mk.Dynamics(prototype.arm, prototype.physics, gravity=[0, 0, 0])
    q0, status, _, _ = weightless.equilibrium()
    assert status == mk.StaticsStatus.converged and np.max(np.abs(q0)) < 1e-12


def test_one_section_moves_as_its_hand_derived_model_says():
    # One inextensible section with a disc inertia and a tip mass, gravity off: at the straight pose
    # M = m L^2 / 20 + m r^2 / 12 + m_b L^2 / 4 per bending direction (each slice's sideways motion and
    # tilt, and the tip's), the elastic energy EI |b|^2 / (2 L) at any b, so small oscillations have
    # the period 2 pi sqrt(M L / EI). A numpy model of the arm, against the binding.
    length, mass, radius, stiffness, tip = 0.2, 0.1, 0.01, 0.01, 0.05
    arm = mk.Arm([mk.InextensibleBendingParameters(length=length, max_bend=3.0)], model="exact")
    physics = [mk.SectionPhysics(mass, disc_radius=radius, bending_stiffness=stiffness)]
    dyn = mk.Dynamics(arm, physics, tips=[mk.TipBody(tip)], gravity=[0, 0, 0])
    inertia = mass * length**2 / 20 + mass * radius**2 / 12 + tip * length**2 / 4
    np.testing.assert_allclose(dyn.mass_matrix(np.zeros(2)), inertia * np.eye(2), rtol=0, atol=1e-13 * inertia)
    b = np.array([0.3, -0.4])
    assert abs(dyn.energies(b).elastic - stiffness * b @ b / (2 * length)) < 1e-14
    assert abs(dyn.energies(np.zeros(2), np.array([0.5, 0.2])).kinetic - inertia * 0.29 / 2) < 1e-14 * inertia
    run = mk.simulate(dyn, np.array([1e-3, 0.0]), forces=np.zeros(2), duration=3.0, dt=1e-3,
                      integrator=mk.Integrator.implicit_midpoint)
    assert run.status == mk.StepStatus.ok
    x = run.q[:, 0]
    up = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    crossings = run.t[up] + (run.t[up + 1] - run.t[up]) * (-x[up] / (x[up + 1] - x[up]))
    period = np.mean(np.diff(crossings))
    want = 2 * math.pi * math.sqrt(inertia * length / stiffness)
    assert len(crossings) >= 3 and abs(period / want - 1) < 1e-4, (period, want)


def test_adaptive_steps_follow_a_damped_mode_to_their_tolerance():
    """The section above with joint damping d, from (b0, 0) at rest: b(t) = b0 e^(-s t) (cos w t +
    s / w sin w t), s = d / 2M, w = sqrt(K / M - s^2), K = EI / L. The adaptive run meets it to its
    tolerance's order, and a callable force (a step in the other bend) is evaluated at each stage."""
    length, mass, radius, stiffness, tip = 0.2, 0.1, 0.01, 0.01, 0.05
    inertia = mass * length**2 / 20 + mass * radius**2 / 12 + tip * length**2 / 4
    K = stiffness / length
    d = 0.2 * math.sqrt(K * inertia)  # 10 % of critical
    arm = mk.Arm([mk.InextensibleBendingParameters(length=length, max_bend=3.0)], model="exact")
    physics = [mk.SectionPhysics(mass, disc_radius=radius, bending_stiffness=stiffness, joint_damping=d)]
    dyn = mk.Dynamics(arm, physics, tips=[mk.TipBody(tip)], gravity=[0, 0, 0])
    s = d / (2 * inertia)
    w = math.sqrt(K / inertia - s * s)
    b0 = 1e-5
    errors = []
    for tolerance in (1e-6, 1e-9):
        run = dyn.simulate_adaptive([b0, 0.0], duration=10 * 2 * math.pi / w, relative_tolerance=tolerance,
                                    absolute_tolerance=tolerance * b0)
        assert run.ok and run.t[-1] == 10 * 2 * math.pi / w and run.q.shape == (len(run.t), 2)
        np.testing.assert_allclose(np.cumsum(run.dt), run.t, rtol=0, atol=1e-12)
        exact = b0 * np.exp(-s * run.t) * (np.cos(w * run.t) + s / w * np.sin(w * run.t))
        errors.append(np.abs(run.q[:, 0] - exact).max() / b0)
        assert errors[-1] < 20 * tolerance, (tolerance, errors[-1])
    assert errors[1] < errors[0] / 100
    # A force switched on at t = 1 s in the other bend: after it the run settles at b = tau / K.
    calls = []

    def force(t, q, v):
        calls.append(t)
        return np.array([0.0, 1e-4 if t >= 1.0 else 0.0])

    run = mk.simulate_adaptive(dyn, [0.0, 0.0], forces=force, duration=30.0, relative_tolerance=1e-8,
                               absolute_tolerance=1e-12)
    assert run.ok and len(calls) >= 6 * run.steps
    assert abs(run.q[-1, 1] - 1e-4 / K) < 1e-3 * 1e-4 / K and abs(run.q[-1, 0]) < 1e-15
    with pytest.raises(ValueError, match="min_step"):
        dyn.simulate_adaptive([0.0, 0.0], min_step=0)
    with pytest.raises(ValueError, match="per step"):
        dyn.simulate_adaptive([0.0, 0.0], forces=np.zeros((5, 2)))
    with pytest.raises(ValueError, match="q0"):
        dyn.simulate_adaptive([0.0, np.nan])


def test_an_upright_section_buckles_where_its_hand_derived_curvature_says():
    # Heights L sin(b xi) / b along the arc: V = EI b^2 / (2 L) + m g L (1 - cos b) / b^2
    # + m_b g L sin(b) / b, whose curvature at b = 0 is EI / L - g L (m / 12 + m_b / 3).
    length, mass, tip, g = 0.2, 0.1, 0.05, 9.81
    arm = mk.Arm([mk.InextensibleBendingParameters(length=length, max_bend=3.0)], model="exact")
    for stiffness in (0.02, 0.005):
        physics = [mk.SectionPhysics(mass, disc_radius=0.01, bending_stiffness=stiffness)]
        dyn = mk.Dynamics(arm, physics, tips=[mk.TipBody(tip)], gravity=[0, 0, -g])
        want = stiffness / length - g * length * (mass / 12 + tip / 3)
        curvature, stable = dyn.static_stability(np.zeros(2))
        assert abs(curvature - want) < 1e-7 * stiffness / length and stable == (want > 0)
        # The same by numpy: second differences of the energies the binding reports.
        h = 1e-4

        def static_energy(q):
            e = dyn.energies(np.asarray(q, dtype=float))
            return e.gravity + e.elastic

        second = (static_energy([h, 0]) - 2 * static_energy([0, 0]) + static_energy([-h, 0])) / h**2
        assert abs(second - want) < 1e-5 * stiffness / length
        q, status, _, _ = dyn.equilibrium(None, np.zeros(2))
        assert status == (mk.StaticsStatus.converged if want > 0 else mk.StaticsStatus.unstable)
        q, status, _, _ = dyn.equilibrium(None, np.array([0.01, 0.0]))
        assert status == mk.StaticsStatus.converged and dyn.static_stability(q)[1]
        assert (np.linalg.norm(q) > 0.1) == (want < 0)
    with pytest.raises(ValueError, match="q"):
        dyn.static_stability(np.array([np.nan, 0.0]))


def test_a_callable_force_is_called_per_step_and_its_errors_raise(prototype):
    calls = []

    def push(t, q, v):
        calls.append(t)
        return np.full(9, 2.0)

    run = mk.simulate(prototype, np.full(9, 0.02), forces=push, duration=0.01)
    assert len(calls) == 10 and calls[3] == pytest.approx(3e-3)
    np.testing.assert_array_equal(run.q, mk.simulate(prototype, np.full(9, 0.02), forces=np.full(9, 2.0),
                                                     duration=0.01).q)

    def broken(t, q, v):
        raise RuntimeError("sensor lost")

    with pytest.raises(RuntimeError, match="sensor lost"):
        mk.simulate(prototype, np.full(9, 0.02), forces=broken, duration=0.01)
    with pytest.raises(ValueError, match=r"returned shape \(3,\), expected \(9,\)"):
        mk.simulate(prototype, np.full(9, 0.02), forces=lambda t, q, v: np.zeros(3), duration=0.01)
    with pytest.raises(ValueError, match="must be finite"):
        mk.simulate(prototype, np.full(9, 0.02), forces=lambda t, q, v: np.full(9, np.nan), duration=0.01)


def test_bad_input_raises_a_clear_error(prototype):
    q = np.full(9, 0.02)
    with pytest.raises(ValueError, match=r"forward_dynamics: q\[4\] = nan: must be finite"):
        prototype.forward_dynamics(np.where(np.arange(9) == 4, np.nan, q), q, q)
    with pytest.raises(ValueError, match=r"q: expected shape \(9,\), got \(8,\)"):
        prototype.mass_matrix(np.zeros(8))
    with pytest.raises(TypeError, match="int64"):
        prototype.bias_forces(np.zeros(9, dtype=np.int64), q)
    Q = np.tile(q, (2, 1))
    Q[1, 2] = np.inf
    with pytest.raises(ValueError, match=r"q0\[1\]\[2\] = inf"):
        mk.simulate(prototype, Q, duration=0.01)
    with pytest.raises(ValueError, match="dt must be finite and > 0"):
        mk.simulate(prototype, q, dt=0.0)
    with pytest.raises(ValueError, match=r"forces has shape \(7, 9\)"):
        mk.simulate(prototype, q, forces=np.zeros((7, 9)), duration=0.01)
    with pytest.raises(ValueError, match="section 2: mass must be finite and > 0"):
        physics = [mk.prototype_section_physics() for _ in range(3)]
        physics[1].mass = -0.1
        mk.Dynamics(prototype.arm, physics)
    with pytest.raises(ValueError, match="slice_inertia.*not set"):
        mk.Dynamics(prototype.arm, [mk.SectionPhysics(0.05)] * 3)
    with pytest.raises(ValueError, match="section 1: joint_stiffness has 2 values"):
        mk.Dynamics(prototype.arm, [mk.SectionPhysics(0.05, disc_radius=0.01, joint_stiffness=[1.0, 2.0])] * 3)
    with pytest.raises(ValueError, match="2 SectionPhysics for 3 sections"):
        mk.Dynamics(prototype.arm, [mk.prototype_section_physics()] * 2)
    with pytest.raises(ValueError, match="tendon_pairs arms only"):
        prototype.least_tensions(q)
    with pytest.warns(UserWarning):
        truncated = mk.prototype_arm("msf4")
    with pytest.raises(ValueError, match="'exact' and 'msf11', not 'msf4'"):
        mk.prototype_dynamics(truncated)
    other = mk.Dynamics(mk.prototype_arm("exact"), prototype.physics)
    with pytest.raises(ValueError, match="another kind, model or size"):
        mk.simulate([prototype, other], q, duration=0.01)


def test_dynamics_pickle_and_give_the_same_numbers(prototype):
    tips = [mk.TipBody(0.01), mk.TipBody(0.0), mk.TipBody(0.05, [0, 0, 0.01], np.diag([1e-6, 1e-6, 2e-6]))]
    dyn = mk.Dynamics(prototype.arm, prototype.physics, tips, [0.5, 0, -9.81], 16)
    back = pickle.loads(pickle.dumps(dyn))
    assert repr(back) == repr(dyn)
    q, v = np.full(9, 0.02), np.linspace(-0.1, 0.1, 9)
    np.testing.assert_array_equal(back.forward_dynamics(q, v, np.ones(9)), dyn.forward_dynamics(q, v, np.ones(9)))
    for p, r in zip(back.physics, dyn.physics):
        assert repr(p) == repr(r)
    run = mk.simulate(dyn, q, duration=0.02)
    again = pickle.loads(pickle.dumps(run))
    np.testing.assert_array_equal(again.q, run.q)
    assert again.status == run.status
    pd = pickle.loads(pickle.dumps(mk.PD(np.full(9, 0.03), 300.0, 1.0)))
    assert pd.kp == 300.0


def test_tendon_tensions_give_the_joint_forces():
    arm = mk.Arm([mk.TendonPairsParameters(0.2, 0.01, 0.012)] * 2, routed=True)
    physics = [mk.SectionPhysics(0.04, disc_radius=0.01, bending_stiffness=0.01, joint_damping=0.01)] * 2
    dyn = mk.Dynamics(arm, physics, [mk.TipBody(0.0), mk.TipBody(0.05)])
    q = np.array([0.008, -0.005, 0.011, 0.002])  # motors, within their box
    tau = dyn.holding_forces(arm.section_joints(q))
    t, status = dyn.least_tensions(tau)
    assert status == mk.TensionStatus.ok and (t >= 0).all() and t.shape == (8,)
    # Opposite tendons: one of each pair slack, as the least tensions have it.
    assert np.all(np.minimum(t[[0, 1, 4, 5]], t[[2, 3, 6, 7]]) == 0)
    _, status = dyn.least_tensions(tau, max_tension=1e-6)
    assert status == mk.TensionStatus.above_max_tension
    assert math.isfinite(dyn.energies(q).total)


def rigid_prototype(restitution):
    physics = [mk.SectionPhysics(p.mass, p.slice_inertia, p.bending_stiffness, joint_stiffness=p.joint_stiffness,
                                 limit_stiffness=p.limit_stiffness, limit_restitution=restitution)
               for p in mk.prototype_dynamics(mk.prototype_arm("msf11")).physics]
    return mk.Dynamics(mk.prototype_arm("msf11"), physics)


def test_rigid_limits_stop_a_fast_approach_and_bounce_as_newtons_law_says():
    """The first section's actuators sent together at 13 m/s towards their lower limits, undamped: no
    step ends past a limit, and across the step of the impact the energy changes as numpy's impulse law
    says, with M from the mass matrix and the velocity v- of a step that stops short of the limits: the
    three limits' outward normals N, lambda = (N^T M^-1 N)^-1 (1 + e) N^T v- (all positive: every limit
    is hit), v+ = v- - M^-1 N lambda; the loss 1/2 (v-^T M v- - v+^T M v+) within 1 % of the kinetic
    energy (the approach slows a little between v- and the contact)."""
    for e in (1.0, 0.5):
        dyn = rigid_prototype(e)
        lo, hi = dyn.lower_limits, dyn.upper_limits
        q, v = 0.5 * (lo + hi), np.zeros(9)
        v[:3] = -13.0
        tau = np.zeros(9)
        dt = 1e-4
        while q[0] - 1.5 * abs(v[0]) * dt > lo[0]:  # steps short of the contact
            q, v, status = dyn.step(q, v, tau, dt, mk.Integrator.implicit_midpoint)
            assert status == mk.StepStatus.ok
        before = dyn.energies(q, v)
        M = dyn.mass_matrix(q)
        N = np.zeros((9, 3))
        N[[0, 1, 2], [0, 1, 2]] = -1.0
        W = np.linalg.solve(M, N)
        lam = np.linalg.solve(N.T @ W, (1 + e) * (N.T @ v))
        assert np.all(lam > 0)
        v_after = v - W @ lam
        expected_loss = 0.5 * (v @ M @ v - v_after @ M @ v_after)
        q1, v1, status = dyn.step(q, v, tau, 1.5 * dt, mk.Integrator.implicit_midpoint)
        assert status == mk.StepStatus.ok
        assert np.all(v1[:3] > 0), "it bounced"
        assert np.all(q1 >= lo - 1e-12 * (hi - lo)) and np.all(q1 <= hi + 1e-12 * (hi - lo))
        loss = before.total - dyn.energies(q1, v1).total
        assert abs(loss - expected_loss) < 0.01 * before.kinetic, (e, loss, expected_loss)
    with pytest.raises(ValueError, match="limit_restitution"):
        rigid_prototype(1.5)
    p = mk.SectionPhysics(0.05, disc_radius=0.01, limit_restitution=0.25)
    assert p.limit_restitution == 0.25
    assert "limit_restitution=0.25" in repr(p)
    assert pickle.loads(pickle.dumps(p)).limit_restitution == 0.25
    assert mk.SectionPhysics(0.05, disc_radius=0.01).limit_restitution is None
