"""Randomised rollouts on a Ray cluster: the hanging prototype with its section masses and payload drawn
per rollout, fanned out by modalkin.distributed.simulate_on_ray as Ray tasks (each a chunk, one GIL-free
modalkin.simulate call), gathered, and checked bit for bit against the single-process call. It starts a
local cluster twice, with one worker CPU and with two, times each (worker start-up excluded), and draws
the throughputs. On a real cluster, ray.init(address="auto") instead (docs/python.md).

    python ray_rollouts.py out.png [rollouts] [chunk]
"""

import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import ray

import modalkin as mk
from modalkin.distributed import simulate_on_ray

count = int(sys.argv[2]) if len(sys.argv) > 2 else 2000
chunk = int(sys.argv[3]) if len(sys.argv) > 3 else 100
upright = mk.prototype_arm("msf11")
arm = mk.Arm(upright.sections, upright.joint_offsets, np.diag([1.0, -1.0, -1.0, 1.0]), model="msf11")
nominal = mk.prototype_dynamics(arm)
rng = np.random.default_rng(1)
models = []
for _ in range(count):
    physics = nominal.physics
    for p in physics:
        p.mass *= rng.uniform(0.8, 1.2)
    models.append(mk.Dynamics(arm, physics, [mk.TipBody(), mk.TipBody(), mk.TipBody(rng.uniform(0, 0.05))]))
q0 = 0.03 + rng.uniform(-2e-3, 2e-3, (count, 9))
tau = nominal.holding_forces(np.full(9, 0.03))
options = dict(forces=tau, duration=0.25, dt=1e-3, record_every=50)

start = time.perf_counter()
reference = mk.simulate(models, q0, **options, threads=1)
seconds = {"one process, 1 thread": time.perf_counter() - start}
assert reference.ok, reference.status
start = time.perf_counter()
threaded = mk.simulate(models, q0, **options, threads=2)
seconds["one process, 2 threads"] = time.perf_counter() - start
assert np.array_equal(threaded.q, reference.q)

for workers in (1, 2):
    ray.init(address="local", num_cpus=workers, include_dashboard=False, log_to_driver=False, logging_level="warning")
    # Each worker process starts and imports modalkin once, before the timing.
    ray.get([ray.remote(lambda: mk.__name__).remote() for _ in range(4 * workers)])
    start = time.perf_counter()
    run = simulate_on_ray(models, q0, **options, chunk_size=chunk)
    seconds[f"Ray, {workers} worker{'s' if workers > 1 else ''}"] = time.perf_counter() - start
    ray.shutdown()
    same = all(np.array_equal(getattr(run, f), getattr(reference, f), equal_nan=True)
               for f in ("t", "q", "v", "q_final", "v_final", "failed_step")) and run.status == reference.status
    if not same:
        sys.exit(f"Ray with {workers} worker(s) differs from the single-process result")

for name, s in seconds.items():
    print(f"{name}: {count} rollouts of {options['duration']} s in {s:.2f} s, {count / s:.0f} rollouts/s")
scaling = seconds["Ray, 1 worker"] / seconds["Ray, 2 workers"]
print(f"equal bit for bit to the single-process result on 1 and 2 workers; 2 workers / 1: {scaling:.2f} x")

fig, ax = plt.subplots(figsize=(7, 3.5))
names = list(seconds)
ax.barh(names, [count / seconds[n] for n in names])
ax.invert_yaxis()
ax.set(xlabel="rollouts per second", title=f"{count} randomised rollouts in chunks of {chunk}: "
       f"2 Ray workers / 1 = {scaling:.2f} x")
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "ray_rollouts.png", dpi=120)
