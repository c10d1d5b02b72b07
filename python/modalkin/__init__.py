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

The dynamics (docs/dynamics.md), SI units::

    dyn = modalkin.prototype_dynamics(arm)           # or modalkin.Dynamics(arm, physics, tips)
    a = dyn.forward_dynamics(q, v, tau)              # q_ddot under the actuator forces tau, N
    run = modalkin.simulate(dyn, q0, duration=1.0)   # rollouts; q0 (M, n) for M at once

Arm files (docs/arm_file.md): an arm, and its physics, in a versioned JSON file that C++ reads too::

    arm = modalkin.Arm.load("my_arm.json")            # dyn = modalkin.Dynamics.load("my_arm.json")
    arm.save("copy.json")                            # the same arm to the last bit when loaded
    modalkin.PAPER_PROTOTYPE_FILE                    # the paper's prototype, as a file

From the bench (docs/sensing.md, docs/calibration.md): a tracker's frames read back as joints, and
the arm's real parameters fitted to recorded (command, frames) samples::

    est = arm.estimate_shape(frames=T_tips)          # joints, with their sigmas and a fit check
    cal = arm.calibrate(commands, frames)            # cal.arm, cal.zeros, cal.estimate, cal.standard_error
"""

from pathlib import Path as _Path


from ._modalkin import (
    ActuatorFit,
    AdaptiveTrajectory,
    ActuatorLayout,
    Arm,
    ArmFileError,
    BeyondLimitsWarning,
    BatchSolveResult,
    Calibration,
    CalibrationError,
    CalibrationStatus,
    ComputedTorque,
    Dynamics,
    Energies,
    ExtensibleBendingParameters,
    InextensibleBendingParameters,
    Integrator,
    JointFrame,
    PD,
    PoseAlgorithm,
    PositionMethod,
    SectionAccuracy,
    SectionFit,
    SectionParameters,
    SectionPhysics,
    SegmentedSectionParameters,
    SensingStatus,
    ShapeEstimate,
    ShapeFitError,
    SolveResult,
    SolveStatus,
    StaticsStatus,
    Status,
    StepStatus,
    TendonPairsParameters,
    TensionStatus,
    TipBody,
    Trajectory,
    bend_coordinates,
    bending_vector,
    bending_vector_from_curvature,
    curvature_coordinates,
    model_names,
    prototype_arm,
    prototype_dynamics,
    prototype_section_physics,
    rotation_from_zxz,
    section_configuration,
    select_order,
    simulate,
    simulate_adaptive,
    solve_aim,
    solve_orientation,
    solve_pose,
    solve_position,
    solve_position_least_effort,
    zxz_from_rotation,
)

__version__ = "0.1.0"

# The paper's prototype (arms/paper_prototype.json), installed with the package.
PAPER_PROTOTYPE_FILE = _Path(__file__).with_name("arms") / "paper_prototype.json"
# A lab tendon arm: three routed tendon-pair sections hung from a ceiling, with physics and a gripper.
TENDON_ARM_FILE = _Path(__file__).with_name("arms") / "ceiling_tendon_arm.json"

__all__ = [
    "ActuatorFit",
    "AdaptiveTrajectory",
    "ActuatorLayout",
    "Arm",
    "ArmFileError",
    "BatchSolveResult",
    "BeyondLimitsWarning",
    "Calibration",
    "CalibrationError",
    "CalibrationStatus",
    "ComputedTorque",
    "Dynamics",
    "Energies",
    "ExtensibleBendingParameters",
    "InextensibleBendingParameters",
    "Integrator",
    "JointFrame",
    "PD",
    "PoseAlgorithm",
    "PositionMethod",
    "SectionAccuracy",
    "SectionFit",
    "SectionParameters",
    "SectionPhysics",
    "SegmentedSectionParameters",
    "SensingStatus",
    "ShapeEstimate",
    "ShapeFitError",
    "SolveResult",
    "SolveStatus",
    "StaticsStatus",
    "Status",
    "StepStatus",
    "TendonPairsParameters",
    "TensionStatus",
    "TipBody",
    "Trajectory",
    "bend_coordinates",
    "bending_vector",
    "bending_vector_from_curvature",
    "curvature_coordinates",
    "model_names",
    "prototype_arm",
    "prototype_dynamics",
    "prototype_section_physics",
    "rotation_from_zxz",
    "section_configuration",
    "select_order",
    "simulate",
    "simulate_adaptive",
    "solve_aim",
    "solve_orientation",
    "solve_pose",
    "solve_position",
    "solve_position_least_effort",
    "zxz_from_rotation",
]
