#pragma once
// AnyArm (arm_interface.hpp) for one compiled arm type: modalkin::Arm<double, Dynamic, Model, Kind>, or a
// RoutedArm of one. Every call forwards to the C++ library's own function: the Python results are
// the C++ results.

#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "arm/arm_interface.hpp"
#include "core/model_list.hpp"
#include "modalkin/arm/arm.hpp"
#include "modalkin/arm/feasible_set.hpp"
#include "modalkin/arm/routed_arm.hpp"
#include "modalkin/kinematics/kinematics.hpp"
#include "modalkin/sensing/shape_sensing.hpp"

namespace modalkin::python {

template <class T>
struct IsRouted : std::false_type {};
template <class A>
struct IsRouted<RoutedArm<A>> : std::true_type {};

template <class ArmType>
class TypedArm final : public AnyArm {
 public:
  using Model = typename ArmType::Model;
  using Kind = typename ArmType::Kind;
  static_assert(std::is_same_v<typename ArmType::Joints, Vector>, "TypedArm: an arm with a runtime section count");

  TypedArm(ArmType arm, const char* kind)
      : arm_(std::move(arm)),
        workspace_(arm_),
        sensing_(arm_),
        jacobian_(6, arm_.num_joints()),
        joints_(arm_.num_joints()),
        kind_(kind) {}

  const char* kind() const noexcept override { return kind_; }
  std::string model() const override { return model_name<Model>(); }
  int num_sections() const noexcept override { return arm_.num_sections(); }
  int num_joints() const noexcept override { return arm_.num_joints(); }
  int dof() const noexcept override { return ArmType::kDof; }
  bool box_limits() const noexcept override { return modalkin::box_limits(arm_); }
  std::string joint_name(int j) const override {
    const std::string section = "section " + std::to_string(j / ArmType::kDof + 1);
    if constexpr (IsRouted<ArmType>::value) {
      return section + " motor " + std::to_string(j % ArmType::kDof + 1);
    } else {
      return section + " " + Kind::joint_name(j % ArmType::kDof);
    }
  }
  std::vector<SectionAccuracy> model_accuracy(int grid) const override { return modalkin::model_accuracy(arm_, grid); }
  int select_order(double max_error_percent, int grid) const override {
    return modalkin::select_order(arm_, max_error_percent, grid);
  }
  Vector lower_limits() const override { return modalkin::lower_limits(arm_); }
  Vector upper_limits() const override { return modalkin::upper_limits(arm_); }
  bool within_limits(const Vector& q) const noexcept override { return modalkin::within_limits(arm_, q); }
  void project_to_limits(Vector& q) const noexcept override { modalkin::project_to_limits(arm_, q); }
  std::string diagnose(const Vector& q, double xi) const override { return modalkin::diagnose(arm_, q, xi); }
  Eigen::Isometry3d joint_offset(int k) const override { return chain_of(arm_).joint_offset(k); }
  Eigen::Isometry3d base() const override { return chain_of(arm_).base(); }
  Eigen::MatrixXd motor_map() const override {
    if constexpr (kMapsJoints<ArmType>) {
      return arm_.motor_map();
    } else {
      return Eigen::MatrixXd::Identity(arm_.num_joints(), arm_.num_joints());
    }
  }
  Eigen::MatrixXd chain_joint_map() const override {
    if constexpr (kMapsJoints<ArmType>) {
      return arm_.chain_joint_map();
    } else {
      return Eigen::MatrixXd::Identity(arm_.num_joints(), arm_.num_joints());
    }
  }

  Vector& joints_scratch() const noexcept override { return joints_; }

  Status pose(const Vector& q, double xi, JointFrame frame, double* out) const noexcept override {
    typename ArmType::Transform T;
    const Status s = modalkin::try_pose(arm_, workspace_, q, xi, T, frame);
    if (s == Status::ok) write_rows(T.matrix(), out);
    return s;
  }

  Status jacobian(const Vector& q, double xi, JointFrame frame, double* out, double* pose) const noexcept override {
    typename ArmType::Transform T;
    const Status s = modalkin::try_jacobian(arm_, workspace_, q, xi, jacobian_, &T, frame);
    if (s != Status::ok) return s;
    write_rows(jacobian_, out);
    if (pose != nullptr) write_rows(T.matrix(), pose);
    return s;
  }

  Status backbone(const Vector& q, int count, double* out) const noexcept override {
    typename ArmType::Frames frames;
    try {
      frames.resize(static_cast<std::size_t>(count < 2 ? 2 : count));
    } catch (...) {  // std::bad_alloc: a count the caller checked, so this is out of memory
      return Status::invalid_input;
    }
    const Status s = modalkin::try_backbone(arm_, q, frames.data(), count);  // batches call it without the GIL
    if (s != Status::ok) return s;
    for (int i = 0; i < count; ++i) write_rows(frames[static_cast<std::size_t>(i)].matrix(), out + 16 * i);
    return s;
  }

  std::size_t batch_pose(Workers* workers, BatchArray<const double> Q, std::size_t M, BatchXi xi, JointFrame frame,
                         double* poses, Status* status) const noexcept override {
    const BatchArray<double> out = BatchArray<double>::rows(poses, 16);
    if (workers != nullptr) return modalkin::batch_pose(*workers, arm_, Q, M, xi, out, status, frame);
    return modalkin::batch_pose(arm_, Q, M, xi, out, status, frame);
  }

  std::size_t batch_jacobian(Workers* workers, BatchArray<const double> Q, std::size_t M, BatchXi xi, JointFrame frame,
                             double* jacobians, double* poses, Status* status) const noexcept override {
    const BatchArray<double> J = BatchArray<double>::rows(jacobians, 6 * static_cast<std::size_t>(arm_.num_joints()));
    const BatchArray<double> P = BatchArray<double>::rows(poses, 16);
    const BatchArray<double>* with_poses = poses != nullptr ? &P : nullptr;
    if (workers != nullptr) return modalkin::batch_jacobian(*workers, arm_, Q, M, xi, J, status, with_poses, frame);
    return modalkin::batch_jacobian(arm_, Q, M, xi, J, status, with_poses, frame);
  }

  Result solve_position(const Eigen::Vector3d& target, const Vector& q0,
                        const PositionOptions& options) const noexcept override {
    return modalkin::solve_position(arm_, target, q0, options);
  }

  std::size_t batch_solve_position(Workers* workers, BatchArray<const double> targets, std::size_t M,
                                   BatchArray<const double> q0, double* Q, BatchSolution* solutions,
                                   const PositionOptions& options) const noexcept override {
    const BatchArray<double> out = BatchArray<double>::rows(Q, static_cast<std::size_t>(arm_.num_joints()));
    if (workers != nullptr) {
      return modalkin::batch_solve_position(*workers, arm_, targets, M, q0, out, solutions, options);
    }
    return modalkin::batch_solve_position(arm_, targets, M, q0, out, solutions, options);
  }

  Result solve_pose(PoseTask task, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation, const Vector& q0,
                    const PoseOptions& options) const noexcept override {
    switch (task) {
      case PoseTask::orientation: return modalkin::solve_orientation(arm_, rotation, q0, options);
      case PoseTask::aim: return modalkin::solve_aim(arm_, position, Eigen::Vector3d(rotation.col(2)), q0, options);
      case PoseTask::pose: break;
    }
    return modalkin::solve_pose(arm_, position, rotation, q0, options);
  }

  std::size_t batch_solve_pose(Workers* workers, PoseTask task, BatchArray<const double> positions,
                               BatchArray<const double> rotations, std::size_t M, BatchArray<const double> q0,
                               double* Q, BatchSolution* solutions,
                               const PoseOptions& options) const noexcept override {
    const BatchArray<double> out = BatchArray<double>::rows(Q, static_cast<std::size_t>(arm_.num_joints()));
    if (workers != nullptr) {
      return modalkin::batch_solve_pose(*workers, arm_, task, positions, rotations, M, q0, out, solutions, options);
    }
    return modalkin::batch_solve_pose(arm_, task, positions, rotations, M, q0, out, solutions, options);
  }

  AnyDynamics* new_dynamics(const DynamicsSpec& spec) const override {
    if constexpr (kHasDynamics<Model>) {
      if constexpr (IsRouted<ArmType>::value) {
        return python::new_dynamics(arm_.chain(), kind_, spec);
      } else {
        return python::new_dynamics(arm_, kind_, spec);
      }
    } else {
      (void)spec;
      throw std::invalid_argument(std::string("modalkin: Dynamics: the module has dynamics for the models ") +
                                  kDynamicsModels + ", not '" + model() + "': build the arm with one of them");
    }
  }

  SensingStatus estimate_shape(const Observations<double>& observations, const Vector* previous,
                               const SensingOptions<double>& options,
                               ShapeEstimate<double, Eigen::Dynamic>& out) const noexcept override {
    return modalkin::try_estimate_shape(arm_, sensing_, observations, previous, out, options);
  }

 private:
  template <class Matrix>
  static void write_rows(const Matrix& A, double* out) noexcept {
    for (Eigen::Index i = 0; i < A.rows(); ++i)
      for (Eigen::Index j = 0; j < A.cols(); ++j) out[i * A.cols() + j] = A(i, j);
  }

  ArmType arm_;
  // Scratch of the single-configuration calls, which hold the GIL (the batch calls, which release it,
  // use none of it): sized once, so pose and jacobian allocate nothing.
  mutable Workspace<ArmType> workspace_;
  mutable SensingWorkspace<ArmType> sensing_;
  mutable typename ArmType::Jacobian jacobian_;
  mutable Vector joints_;
  const char* kind_;
};

// The arm of kind Kind with the model of that name, from sections and offsets (arm_interface.hpp's factories).
template <class Kind, bool Routed = false, class Parameters>
std::unique_ptr<AnyArm> make_arm(const char* kind, const std::string& model, const std::vector<Parameters>& sections,
                                 const ArmSpec& spec) {
  std::unique_ptr<AnyArm> made;
  const bool known = with_model(model, [&](auto m) {
    using Plain = Arm<double, Eigen::Dynamic, decltype(m), Kind>;
    typename Plain::OffsetList offsets(spec.joint_offsets.begin(), spec.joint_offsets.end());
    Plain arm(sections, offsets, spec.base);
    if constexpr (Routed) {
      made = std::make_unique<TypedArm<RoutedArm<Plain>>>(RoutedArm<Plain>(std::move(arm), spec.routed_limits), kind);
    } else {
      made = std::make_unique<TypedArm<Plain>>(std::move(arm), kind);
    }
  });
  if (!known) throw std::invalid_argument("modalkin: unknown model '" + model + "'");
  return made;
}

}  // namespace modalkin::python
