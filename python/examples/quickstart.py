"""modalkin from Python in a minute: an arm, its pose and Jacobian, a batch, and the solvers.

    .venv/bin/python3 python/examples/quickstart.py
"""

import numpy as np

import modalkin as mk

arm = mk.prototype_arm(model="msf11")  # the paper's 3-section arm, the paper's 11th-order MSFs
print(arm)

q = np.full(arm.num_joints, 0.02)  # every actuator extended by 2 cm
q[[1, 4, 7]] = 0.05  # and one per section further: the arm bends
T = arm.pose(q)  # (4, 4) at the tip (xi = 3), m
J = arm.jacobian(q, xi=1.5)  # (6, 9) at the middle of section 2: linear velocity on top
print("tip at", T[:3, 3].round(4), "m; |J(xi = 1.5)| =", np.linalg.norm(J).round(3))

# A leading axis makes a batch, computed in C++ without the GIL.
Q = np.random.default_rng(0).uniform(arm.lower_limits, arm.upper_limits, size=(10_000, arm.num_joints))
tips = arm.pose(Q, threads=0)[:, :3, 3]  # (10000, 3), on every core
print("10000 tips span z in", tips[:, 2].min().round(3), "..", tips[:, 2].max().round(3), "m")

# Position IK within the actuator limits, and pose IK (NLopt).
r = mk.solve_position(arm, [0.1, 0.05, 0.4])
print(r)
target = arm.pose(Q[0])
r = mk.solve_pose(arm, target, q0=r.q)
print(r, "within limits:", arm.within_limits(r.q))

# Other kinds: a configuration-space arm in the bending vector b (rad) and arc length s (m).
cs = mk.Arm([mk.ExtensibleBendingParameters(max_bend=2.0, min_length=0.1, max_length=0.2)] * 2, model="exact")
b = mk.bending_vector_from_curvature(kappa=5.0, phi=0.3, ell=0.15)
print(cs, "tip at", cs.pose([*b, 0.15, 0.0, 0.0, 0.15])[:3, 3].round(4))
