#pragma once
// The Python module's dynamics (modalkin.Dynamics): an arm's ArmDynamics behind virtual calls, as
// AnyArm is for the kinematics; compiled for the models of dynamics_factory.hpp, every kind.
//
// Arrays cross as raw row-major storage: M as n x n, M(i, j) at n i + j.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "modalkin/arm/routed_arm.hpp"
#include "modalkin/core/status.hpp"
#include "modalkin/dynamics/adaptive.hpp"
#include "modalkin/dynamics/energy.hpp"
#include "modalkin/dynamics/physical_parameters.hpp"
#include "modalkin/dynamics/simulate.hpp"
#include "modalkin/dynamics/statics.hpp"
#include "modalkin/dynamics/tendon_drive.hpp"
#include "modalkin/effort/least_effort.hpp"
#include "modalkin/batch/array.hpp"
#include "modalkin/batch/workers.hpp"
#include "dynamics/dynamics_factory.hpp"

namespace modalkin::python {

// A section's physical parameters whatever its kind's joint count, and what makes a dynamics of an
// arm: the library's own (io/arm_description.hpp), which an arm file holds.
using PhysicsSpec = io::SectionPhysicsOfAnyKind;

// Where a rollout's generalised force comes from. Arrays are read where they lie: element j of
// rollout r at step i at data[r * rollout_stride + i * step_stride + j * joint_stride].
struct ForceSpec {
  enum class Type { zero, constant, schedule, pd, computed_torque, callback };
  Type type = Type::zero;
  const double* data = nullptr;  // constant or schedule forces, or the PD targets (as constant)
  std::ptrdiff_t rollout_stride = 0, step_stride = 0, joint_stride = 1;
  Eigen::VectorXd kp, kd;
  bool hold_against_gravity = true;                                      // PD
  const double *path_q = nullptr, *path_v = nullptr, *path_a = nullptr;  // computed torque: C order, steps x n
  std::size_t path_rows = 0;
  const AnyDynamics* controller_model = nullptr;  // computed torque: null for each rollout's own
  // Runs with the GIL on the calling thread: false stops the rollout (the caller keeps the error).
  std::function<bool(int step, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd& tau)>
      callback;
};

// A batch of rollouts' outputs, C order: q and v (M, recorded, n), the final states (M, n).
struct RolloutOutputs {
  double *q = nullptr, *v = nullptr, *q_final = nullptr, *v_final = nullptr;
  RolloutReport* reports = nullptr;
};

class AnyDynamics {
 public:
  virtual ~AnyDynamics() = default;
  virtual const char* kind() const noexcept = 0;
  virtual std::string model() const = 0;
  virtual int num_sections() const noexcept = 0;
  virtual int num_joints() const noexcept = 0;
  virtual int num_nodes() const noexcept = 0;
  virtual Eigen::VectorXd lower_limits() const = 0;
  virtual Eigen::VectorXd upper_limits() const = 0;
  virtual Eigen::VectorXd rest_arc_lengths() const = 0;
  // Whether q (the sections' own joints) is in the arm's feasible set: holding forces outside it are
  // the model's extrapolation, flagged to the caller.
  virtual bool within_limits(const Eigen::VectorXd& q) const noexcept = 0;

  // Scratch of the arm's size for the single calls, which hold the GIL.
  virtual Eigen::VectorXd& scratch(int which) const noexcept = 0;  // which: 0, 1, 2
  virtual Status mass_matrix(const Eigen::VectorXd& q, double* M) const noexcept = 0;
  virtual Status coriolis_matrix(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double* C) const noexcept = 0;
  virtual Status bias_forces(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double* h) const noexcept = 0;
  virtual Status inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a,
                                  double* tau) const noexcept = 0;
  virtual Status forward_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& tau,
                                  double* a) const noexcept = 0;
  virtual Status energies(const Eigen::VectorXd& q, const Eigen::VectorXd& v, Energies<double>& e) const noexcept = 0;
  virtual Status holding_forces(const Eigen::VectorXd& q, double* tau) const noexcept = 0;
  virtual StaticsStatus equilibrium(const Eigen::VectorXd& tau, Eigen::VectorXd& q, const StaticsOptions& options,
                                    StaticsReport& report) const noexcept = 0;
  virtual Status static_stability(const Eigen::VectorXd& q, StaticStability& out) const noexcept = 0;
  virtual StepStatus step(Eigen::VectorXd& q, Eigen::VectorXd& v, const Eigen::VectorXd& tau, double dt,
                          Integrator integrator) const noexcept = 0;
  // Tendon pairs only (empty otherwise): why least_tensions cannot be had, or "".
  virtual std::string tension_support() const = 0;
  virtual TensionStatus least_tensions(const Eigen::VectorXd& tau, double pretension, double max_tension,
                                       double* t) const noexcept = 0;
  // TendonDrive's try_joint_forces (tau of 4N tensions) and try_tensions (4N tensions of elastic tendons
  // of `stiffness` N/m at motor positions `motors` and joints q); invalid_input as theirs.
  virtual Status joint_forces(const Eigen::VectorXd& tensions, double* tau) const noexcept = 0;
  virtual Status tensions(const Eigen::VectorXd& motors, const Eigen::VectorXd& q, double stiffness,
                          double* t) const = 0;

  // Position IK with the least holding effort (effort/least_effort.hpp) over this chain, or over its
  // RoutedArm (`routed`: q0 and the answer in motor pulls, within `limits`), in the chain's model.
  virtual SolveResult<Eigen::VectorXd, double> solve_position_least_effort(const Eigen::Vector3d& target,
                                                                           const Eigen::VectorXd& q0,
                                                                           const LeastEffortOptions& options,
                                                                           bool routed,
                                                                           RoutedLimits limits) const noexcept = 0;

  // M rollouts from rows of q0 and v0; models: M dynamics of this one's type (domain randomisation),
  // or null for this one. A callback force runs them one after another on this thread.
  virtual void rollouts(Workers* workers, std::size_t M, const AnyDynamics* const* models, BatchArray<const double> q0,
                        BatchArray<const double> v0, const ForceSpec& force, int steps, double dt,
                        Integrator integrator, int record_every, const RolloutOutputs& out) const noexcept = 0;

  // An adaptive run (dynamics/adaptive.hpp) from q0, v0 for `duration` under a zero, constant, PD or
  // callback force: every accepted state appended to t, dt (the step that ended there) and, a row
  // each, q and v. Throws std::bad_alloc where the record could not grow.
  virtual AdaptiveReport simulate_adaptive(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, double duration,
                                           const ForceSpec& force, const AdaptiveOptions& options,
                                           std::vector<double>& t, std::vector<double>& dt, std::vector<double>& q,
                                           std::vector<double>& v) const = 0;
};

}  // namespace modalkin::python
