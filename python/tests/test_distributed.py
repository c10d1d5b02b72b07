"""modalkin.distributed on a local Ray cluster of two worker CPUs: the gathered rollouts equal the
single-process call bit for bit, whatever the chunking, with per-rollout dynamics and forces, a shared
controller and a diverging rollout among them; the example runs and draws. Skipped where Ray is absent."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import modalkin as mk

ray = pytest.importorskip("ray", reason="Ray is optional (python/requirements-ray.txt) and not installed")
from modalkin.distributed import simulate_on_ray  # noqa: E402

FIELDS = ("t", "q", "v", "q_final", "v_final", "failed_step")


@pytest.fixture(scope="module")
def cluster():
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False, logging_level="warning")
    yield
    ray.shutdown()


@pytest.fixture(scope="module")
def hanging():
    upright = mk.prototype_arm("msf11")
    arm = mk.Arm(upright.sections, upright.joint_offsets, np.diag([1.0, -1.0, -1.0, 1.0]), model="msf11")
    return arm, mk.prototype_dynamics(arm)


def assert_same(run, reference):
    for field in FIELDS:
        assert np.array_equal(getattr(run, field), getattr(reference, field), equal_nan=True), field
    assert run.status == reference.status


def test_chunks_equal_single_process(cluster, hanging):
    arm, nominal = hanging
    rng = np.random.default_rng(3)
    count = 37  # not a multiple of the chunk sizes: a short last chunk
    models = []
    for _ in range(count):
        physics = nominal.physics
        for p in physics:
            p.mass *= rng.uniform(0.8, 1.2)
        models.append(mk.Dynamics(arm, physics))
    q0 = 0.03 + rng.uniform(-2e-3, 2e-3, (count, 9))
    v0 = rng.uniform(-0.01, 0.01, (count, 9))
    steps = 40
    forces = nominal.holding_forces(np.full(9, 0.03)) + rng.uniform(-0.5, 0.5, (count, steps, 9))
    q0[5, 0] = 1.0  # far beyond the joint limits: this rollout diverges, the others must not notice
    options = dict(duration=steps * 1e-3, dt=1e-3, record_every=7)
    reference = mk.simulate(models, q0, v0, forces, **options)
    assert reference.status[5] != mk.StepStatus.ok and reference.status[4] == mk.StepStatus.ok
    for chunk in (1, 8, 64):
        assert_same(simulate_on_ray(models, q0, v0, forces, **options, chunk_size=chunk), reference)
    # One shared dynamics, a shared controller, shared v0: each goes to the object store once.
    pd = mk.PD(np.full(9, 0.031), kp=20.0, kd=0.05)
    reference = mk.simulate(nominal, q0[:9], np.zeros(9), pd, **options)
    assert_same(simulate_on_ray(nominal, q0[:9], np.zeros(9), pd, **options, chunk_size=4,
                                threads_per_task=2), reference)


def test_bad_input_raises(cluster, hanging):
    _, nominal = hanging
    with pytest.raises(ValueError, match=r"\(M, n\)"):
        simulate_on_ray(nominal, np.zeros(9))
    with pytest.raises(ValueError, match="2 dynamics for 3 rollouts"):
        simulate_on_ray([nominal, nominal], np.zeros((3, 9)))
    with pytest.raises(ValueError, match="chunk_size"):
        simulate_on_ray(nominal, np.zeros((3, 9)), chunk_size=0)
    with pytest.raises(ValueError):  # raised in a task, re-raised here by Ray as the same type
        simulate_on_ray(nominal, np.full((3, 9), np.nan), chunk_size=2)


def test_example_runs_and_draws(tmp_path):
    pytest.importorskip("matplotlib")
    png = tmp_path / "ray_rollouts.png"
    script = Path(__file__).resolve().parent.parent / "examples" / "ray_rollouts.py"
    out = subprocess.run([sys.executable, script, png, "60", "16"], capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "equal bit for bit" in out.stdout
    assert png.stat().st_size > 15_000
