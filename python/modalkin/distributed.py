"""Rollouts beyond one machine: modalkin.simulate fanned out over a Ray cluster.

Ray is optional (python/requirements-ray.txt). A batch is cut into chunks of rollouts; each chunk is one
Ray task that makes one modalkin.simulate call, which runs its rollouts on the task's threads without the
GIL. Each rollout is computed alone, so the gathered result equals the single-process one bit for bit,
whatever the chunking and the cluster. The arm, its dynamics and the controllers travel as they pickle.

    import ray, modalkin as mk
    from modalkin.distributed import simulate_on_ray
    ray.init()                      # or ray.init(address="auto") on a cluster's node
    run = simulate_on_ray(models, q0, forces=tau, duration=0.5, chunk_size=500)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ._modalkin import Dynamics, Integrator, Trajectory, simulate


def _ray():
    try:
        import ray
    except ImportError as error:  # the optional dependency, named with its pin
        raise ImportError(
            "modalkin.distributed needs Ray: pip install -r python/requirements-ray.txt (ray)"
        ) from error
    return ray


def _simulate_chunk(dynamics, q0, v0, forces, options):
    return simulate(dynamics, q0, v0, forces, **options)


def _rows(value, start, stop, count):
    """Rows start:stop of a per-rollout argument (leading axis of length count); shared ones pass whole."""
    if isinstance(value, np.ndarray) and value.ndim >= 2 and value.shape[0] == count:
        return value[start:stop]
    return value


def _gather(parts: list[Trajectory]) -> Trajectory:
    """One batch Trajectory from the chunks' (its state is the pickled one: t, q, v, q_final, v_final,
    status, failed_step, batch)."""
    states = [part.__getstate__() for part in parts]
    joined = (
        states[0][0],
        np.concatenate([s[1] for s in states]),
        np.concatenate([s[2] for s in states]),
        np.concatenate([s[3] for s in states]),
        np.concatenate([s[4] for s in states]),
        [status for s in states for status in s[5]],
        np.concatenate([s[6] for s in states]),
        True,
    )
    trajectory = Trajectory.__new__(Trajectory)
    trajectory.__setstate__(joined)
    return trajectory


def simulate_on_ray(
    dynamics: Dynamics | Sequence[Dynamics],
    q0,
    v0=None,
    forces=None,
    *,
    duration: float = 1.0,
    dt: float = 1e-3,
    integrator: Integrator = Integrator.semi_implicit_euler,
    record_every: int = 1,
    chunk_size: int = 256,
    threads_per_task: int = 1,
) -> Trajectory:
    """modalkin.simulate of a batch, its rollouts in chunks of chunk_size as Ray tasks.

    Takes modalkin.simulate's arguments (q0 (M, n); v0 (M, n) or (n,); dynamics one or M; forces
    (n,), (steps, n), (M, steps or 1, n), a controller or a callable) and returns its batch
    Trajectory, equal bit for bit. Each task asks Ray for threads_per_task CPUs and runs that many
    threads. ray.init() must have been called (a local cluster, or a real one's address). Inputs are
    checked as simulate checks them: a misshapen one raises ValueError from the chunk that meets it.
    """
    ray = _ray()
    if not ray.is_initialized():
        raise RuntimeError("simulate_on_ray: call ray.init() first (locally, or with a cluster's address)")
    if chunk_size < 1 or threads_per_task < 1:
        raise ValueError("simulate_on_ray: chunk_size and threads_per_task must be >= 1")
    q0 = np.asarray(q0, dtype=float)
    if q0.ndim != 2:
        raise ValueError(f"simulate_on_ray: q0 must be (M, n) rollouts, got shape {q0.shape}")
    count = q0.shape[0]
    if not isinstance(dynamics, Dynamics):
        dynamics = list(dynamics)
        if len(dynamics) != count:
            raise ValueError(f"simulate_on_ray: {len(dynamics)} dynamics for {count} rollouts")
    if v0 is not None:
        v0 = np.asarray(v0, dtype=float)
    if isinstance(forces, (list, tuple)):
        forces = np.asarray(forces, dtype=float)
    # Only (M, steps or 1, n) forces are per rollout; (n,), (steps, n), controllers and callables are shared.
    per_rollout_forces = isinstance(forces, np.ndarray) and forces.ndim == 3
    options = dict(duration=duration, dt=dt, integrator=integrator, record_every=record_every,
                   threads=threads_per_task)

    task = ray.remote(_simulate_chunk).options(num_cpus=threads_per_task)
    # What every chunk shares goes to the object store once, not once per task.
    shared_dynamics = ray.put(dynamics) if isinstance(dynamics, Dynamics) else None
    shared_force = None if per_rollout_forces else ray.put(forces)
    futures = []
    for start in range(0, count, chunk_size):
        stop = min(start + chunk_size, count)
        chunk_dynamics = shared_dynamics if shared_dynamics is not None else dynamics[start:stop]
        chunk_forces = forces[start:stop] if per_rollout_forces else shared_force
        chunk_v0 = None if v0 is None else _rows(v0, start, stop, count)
        futures.append(task.remote(chunk_dynamics, q0[start:stop], chunk_v0, chunk_forces, options))
    return _gather(ray.get(futures))
