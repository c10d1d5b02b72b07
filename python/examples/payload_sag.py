"""How far does my arm sag with a 50 g payload? The prototype, hanging from the ceiling, holding a bent pose against gravity,
unloaded and with 50 g at its tip: the statics answer (modalkin.Dynamics.equilibrium) for the same
actuator forces, the tip's sag, and the backbones drawn.

    python payload_sag.py out.png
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
q = np.array([0.01, 0.04, 0.02, 0.03, 0.03, 0.0, 0.05, 0.02, 0.02])  # the pose to hold, m
unloaded = mk.prototype_dynamics(arm)
tau = unloaded.holding_forces(q)  # N per actuator: what holds q without the payload
loaded = mk.Dynamics(arm, unloaded.physics, [mk.TipBody(), mk.TipBody(), mk.TipBody(0.05)])
sagged, status, _, residual = loaded.equilibrium(tau, q)
sag = arm.tip_pose(sagged)[:3, 3] - arm.tip_pose(q)[:3, 3]
print(f"equilibrium {status.name} (force residual {residual:.1e} N): with 50 g the tip moves "
      f"{np.linalg.norm(sag) * 1e3:.1f} mm ({sag[2] * 1e3:+.1f} mm in z); holding q again takes "
      f"{np.abs(loaded.holding_forces(q) - tau).max():.2f} N more on the busiest actuator")

fig = plt.figure(figsize=(6, 6))
ax = fig.add_subplot(projection="3d")
for joints, label, style in [(q, "unloaded", "-"), (sagged, "50 g at the tip, same forces", "--")]:
    p = arm.backbone(joints, 64)[:, :3, 3]
    ax.plot(p[:, 0], p[:, 1], p[:, 2], style, lw=2, label=label)
ax.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m)", title=f"Sag under a 50 g payload: {np.linalg.norm(sag) * 1e3:.1f} mm")
ax.legend()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "payload_sag.png", dpi=120)
