"""How does the tip ring after a step? The prototype, hanging from the ceiling, at rest under its holding forces, then a 2 N
step on one actuator of the last section: the tip's motion over 1.5 s (modalkin.simulate, 1 ms
semi-implicit steps), against the statics answer it settles to.

    python step_ringing.py out.png
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import modalkin as mk

# The prototype hanging from the ceiling (its base turned over: gravity along its backbone).
# Standing up, its published parameters buckle under its own weight (docs/python.md).
upright = mk.prototype_arm("msf11")
arm = mk.Arm(upright.sections, upright.joint_offsets, np.diag([1.0, -1.0, -1.0, 1.0]), model="msf11")
dyn = mk.prototype_dynamics(arm)
q0 = np.full(9, 0.03)
tau = dyn.holding_forces(q0)
tau[6] += 2.0  # the step, N
run = mk.simulate(dyn, q0, forces=tau, duration=1.5, dt=1e-3)
settled, status, _, _ = dyn.equilibrium(tau, q0)
tips = arm.pose(run.q)[:, :3, 3] * 1e3
final = arm.tip_pose(settled)[:3, 3] * 1e3
print(f"{run.status.name}: the tip moves {np.linalg.norm(final - tips[0]):.1f} mm; after 1.5 s it is "
      f"{np.linalg.norm(tips[-1] - final) * 1e3:.0f} um from the statics answer ({status.name})")

fig, ax = plt.subplots(figsize=(7, 4))
for axis, name in enumerate("xyz"):
    ax.plot(run.t, tips[:, axis] - tips[0, axis], label=name)
    ax.axhline(final[axis] - tips[0, axis], color=f"C{axis}", ls=":")
ax.set(xlabel="t (s)", ylabel="tip displacement (mm)", title="After a 2 N step (dotted: the statics answer)")
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "step_ringing.png", dpi=120)
