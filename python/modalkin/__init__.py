"""modalkin: modal kinematics for multisection continuum arms (Godage et al. 2015).

The C++ library's arms, kinematics and solvers with numpy arrays in and out::

    import numpy as np, modalkin
    arm = modalkin.prototype_arm(model="msf11")       # the paper's 3-section arm
    T = arm.pose(np.full(9, 0.02))                   # (4, 4) tip pose, m
    J = arm.jacobian(np.full(9, 0.02), xi=1.5)       # (6, 9) at the middle of section 2
    r = modalkin.solve_position(arm, [0.1, 0.05, 0.4])
    print(r.status, r.position_error, r.q)

Units: metres and radians. Arrays: float64 numpy arrays at any strides (sequences of numbers are
converted; other dtypes raise TypeError). A leading axis makes a batch: q of shape (M, n) gives M
poses (M, 4, 4), computed by the C++ batch functions without the GIL.
"""

from ._modalkin import (
    ActuatorFit,
    ActuatorLayout,
    Arm,
    BatchSolveResult,
    ExtensibleBendingParameters,
    InextensibleBendingParameters,
    JointFrame,
    PoseAlgorithm,
    PositionMethod,
    SectionAccuracy,
    SectionFit,
    SectionParameters,
    SegmentedSectionParameters,
    SolveResult,
    SolveStatus,
    Status,
    TendonPairsParameters,
    bend_coordinates,
    bending_vector,
    bending_vector_from_curvature,
    curvature_coordinates,
    model_names,
    prototype_arm,
    rotation_from_zxz,
    section_configuration,
    select_order,
    solve_aim,
    solve_orientation,
    solve_pose,
    solve_position,
    zxz_from_rotation,
)

__version__ = "0.1.0"

__all__ = [
    "ActuatorFit",
    "ActuatorLayout",
    "Arm",
    "BatchSolveResult",
    "ExtensibleBendingParameters",
    "InextensibleBendingParameters",
    "JointFrame",
    "PoseAlgorithm",
    "PositionMethod",
    "SectionAccuracy",
    "SectionFit",
    "SectionParameters",
    "SegmentedSectionParameters",
    "SolveResult",
    "SolveStatus",
    "Status",
    "TendonPairsParameters",
    "bend_coordinates",
    "bending_vector",
    "bending_vector_from_curvature",
    "curvature_coordinates",
    "model_names",
    "prototype_arm",
    "rotation_from_zxz",
    "section_configuration",
    "select_order",
    "solve_aim",
    "solve_orientation",
    "solve_pose",
    "solve_position",
    "zxz_from_rotation",
]
