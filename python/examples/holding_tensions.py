"""What tensions hold this pose? A routed two-section tendon arm hanging from the ceiling: the joint
forces that hold a bent pose against gravity (holding_forces), and the least tendon tensions that
give them (least_tensions, four tendons per section, a 0.5 N pretension), drawn per tendon.

    python holding_tensions.py out.png
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import modalkin as mk

ceiling = np.diag([1.0, -1.0, -1.0, 1.0])  # the base upside down: the arm hangs along -z
arm = mk.Arm([mk.TendonPairsParameters(0.18, 0.008, 0.012)] * 2, base=ceiling, model="exact", routed=True)
physics = [mk.SectionPhysics(0.06, disc_radius=0.012, bending_stiffness=0.02, joint_damping=0.001)] * 2
dyn = mk.Dynamics(arm, physics, [mk.TipBody(0.01), mk.TipBody(0.03)])
q = np.array([0.006, -0.003, 0.009, 0.004])  # each section's tendon pulls (m), the chain's joints
tau = dyn.holding_forces(q)
tensions, status = dyn.least_tensions(tau, pretension=0.5, max_tension=30.0)
print(f"joint forces {np.round(tau, 3)} N; tensions {np.round(tensions, 3)} N ({status.name})")

fig, ax = plt.subplots(figsize=(7, 4))
names = [f"s{k + 1} {angle}°" for k in range(2) for angle in (0, 90, 180, 270)]
ax.bar(names, tensions, color=["C0"] * 4 + ["C1"] * 4)
ax.axhline(0.5, color="k", ls=":", label="pretension")
ax.set(ylabel="tension (N)", title="The least tensions that hold the pose")
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "holding_tensions.png", dpi=120)
