"""10^4 rollouts with randomised masses in one call: the hanging prototype's section masses and a payload
drawn per rollout, each rollout its own modalkin.Dynamics, simulated in one modalkin.simulate call
on every core without the GIL; the spread of the tip's sag drawn.

    python randomised_rollouts.py out.png [rollouts]
"""

import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import modalkin as mk

count = int(sys.argv[2]) if len(sys.argv) > 2 else 10_000
# The prototype hanging from the ceiling (its base turned over: gravity along its backbone).
# Standing up, its published parameters buckle under its own weight (docs/python.md).
upright = mk.prototype_arm("msf11")
arm = mk.Arm(upright.sections, upright.joint_offsets, np.diag([1.0, -1.0, -1.0, 1.0]), model="msf11")
nominal = mk.prototype_dynamics(arm)
rng = np.random.default_rng(0)
models = []
for _ in range(count):
    physics = nominal.physics
    for p in physics:
        p.mass *= rng.uniform(0.8, 1.2)
    models.append(mk.Dynamics(arm, physics, [mk.TipBody(), mk.TipBody(), mk.TipBody(rng.uniform(0, 0.05))]))
q0 = np.full(9, 0.03)
tau = nominal.holding_forces(q0)
start = time.perf_counter()
run = mk.simulate(models, q0, forces=tau, duration=0.5, dt=1e-3, record_every=500, threads=0)
seconds = time.perf_counter() - start
assert run.ok, run.status
sag = (arm.pose(run.q_final)[:, 2, 3] - arm.tip_pose(q0)[2, 3]) * 1e3
print(f"{count} rollouts of 0.5 s in {seconds:.1f} s; tip sag {sag.mean():.2f} mm, from {sag.min():.2f} "
      f"to {sag.max():.2f} mm")

fig, ax = plt.subplots(figsize=(7, 4))
ax.hist(sag, bins=60)
ax.set(xlabel="tip height after 0.5 s, from the nominal pose (mm)", ylabel="rollouts",
       title=f"{count} rollouts, masses +-20 % and a 0-50 g payload")
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "randomised_rollouts.png", dpi=120)
