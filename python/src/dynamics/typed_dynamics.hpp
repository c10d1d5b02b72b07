#pragma once
// AnyDynamics (dynamics_interface.hpp) for one compiled arm type: every call forwards to the C++
// library's own function, so the Python results are the C++ results.

#include <algorithm>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "dynamics/dynamics_interface.hpp"
#include "core/model_list.hpp"
#include "modalkin/arm/arm.hpp"
#include "modalkin/arm/feasible_set.hpp"
#include "modalkin/dynamics/dynamics.hpp"

namespace modalkin::python {

template <class Chain>
class TypedDynamics final : public AnyDynamics {
 public:
  using Dynamics = ArmDynamics<Chain>;
  using Joints = typename Chain::Joints;
  static constexpr int kDof = Chain::kDof;
  static constexpr bool kTendons = std::is_same_v<typename Chain::Kind, TendonPairs>;

  TypedDynamics(const Chain& arm, const char* kind, const DynamicsSpec& spec)
      : dyn_(make(arm, spec)), ws_(dyn_), kind_(kind) {
    for (Eigen::VectorXd* v : {&q_, &v_, &x_, &out_}) v->setZero(dyn_.num_joints());
    M_.setZero(dyn_.num_joints(), dyn_.num_joints());
    if constexpr (kTendons) {
      try {
        drive_.emplace(arm);
        tensions_.setZero(drive_->num_tendons());
      } catch (const std::invalid_argument& e) {
        tension_support_ = e.what();
      }
    } else {
      tension_support_ = std::string("least_tensions: tendon_pairs arms only, not ") + kind;
    }
  }

  const char* kind() const noexcept override { return kind_; }
  std::string model() const override { return model_name<typename Chain::Model>(); }
  int num_sections() const noexcept override { return dyn_.num_sections(); }
  int num_joints() const noexcept override { return dyn_.num_joints(); }
  int num_nodes() const noexcept override { return dyn_.num_nodes(); }
  Eigen::VectorXd lower_limits() const override { return dyn_.lower_limits(); }
  Eigen::VectorXd upper_limits() const override { return dyn_.upper_limits(); }
  Eigen::VectorXd rest_arc_lengths() const override {
    Eigen::VectorXd s(dyn_.num_sections());
    for (int k = 0; k < s.size(); ++k) s[k] = dyn_.rest_arc_length(k);
    return s;
  }

  bool within_limits(const Eigen::VectorXd& q) const noexcept override {
    return modalkin::within_limits(dyn_.arm(), q);
  }

  Eigen::VectorXd& scratch(int which) const noexcept override { return which == 0 ? q_ : which == 1 ? v_ : x_; }

  Status mass_matrix(const Eigen::VectorXd& q, double* out) const noexcept override {
    const Status s = try_mass_matrix(dyn_, ws_, q, M_);
    if (s == Status::ok) write_rows(M_, out);
    return s;
  }
  Status coriolis_matrix(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double* out) const noexcept override {
    const Status s = try_coriolis_matrix(dyn_, ws_, q, v, M_);
    if (s == Status::ok) write_rows(M_, out);
    return s;
  }
  Status bias_forces(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double* out) const noexcept override {
    return written(try_bias_forces(dyn_, ws_, q, v, out_), out);
  }
  Status inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a,
                          double* out) const noexcept override {
    return written(try_inverse_dynamics(dyn_, ws_, q, v, a, out_), out);
  }
  Status forward_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& tau,
                          double* out) const noexcept override {
    return written(try_forward_dynamics(dyn_, ws_, q, v, tau, out_), out);
  }
  Status energies(const Eigen::VectorXd& q, const Eigen::VectorXd& v, Energies<double>& e) const noexcept override {
    return try_energies(dyn_, ws_, q, v, e);
  }
  Status holding_forces(const Eigen::VectorXd& q, double* out) const noexcept override {
    return written(try_holding_forces(dyn_, ws_, q, out_), out);
  }
  StaticsStatus equilibrium(const Eigen::VectorXd& tau, Eigen::VectorXd& q, const StaticsOptions& options,
                            StaticsReport& report) const noexcept override {
    return try_equilibrium(dyn_, ws_, tau, q, options, &report);
  }
  Status static_stability(const Eigen::VectorXd& q, StaticStability& out) const noexcept override {
    return try_static_stability(dyn_, ws_, q, out);
  }
  StepStatus step(Eigen::VectorXd& q, Eigen::VectorXd& v, const Eigen::VectorXd& tau, double dt,
                  Integrator integrator) const noexcept override {
    return try_step(dyn_, ws_, q, v, tau, dt, integrator);
  }

  std::string tension_support() const override { return tension_support_; }
  TensionStatus least_tensions(const Eigen::VectorXd& tau, double pretension, double max_tension,
                               double* out) const noexcept override {
    if constexpr (kTendons) {
      if (!drive_) return TensionStatus::invalid_input;
      const TensionStatus s = drive_->try_least_tensions(tau, tensions_, pretension);
      if (s == TensionStatus::invalid_input) return s;
      std::copy(tensions_.data(), tensions_.data() + tensions_.size(), out);
      return tensions_.maxCoeff() > max_tension ? TensionStatus::above_max_tension : TensionStatus::ok;
    } else {
      (void)tau, (void)pretension, (void)max_tension, (void)out;
      return TensionStatus::invalid_input;
    }
  }

  Status joint_forces(const Eigen::VectorXd& tensions, double* out) const noexcept override {
    if constexpr (kTendons) {
      if (!drive_) return Status::invalid_input;
      return written(drive_->try_joint_forces(tensions, out_), out);
    } else {
      (void)tensions, (void)out;
      return Status::invalid_input;
    }
  }
  Status tensions(const Eigen::VectorXd& motors, const Eigen::VectorXd& q, double stiffness,
                  double* out) const override {
    if constexpr (kTendons) {
      if (!drive_) return Status::invalid_input;
      const TendonDrive<Chain> elastic(dyn_.arm(), stiffness);  // throws for a stiffness not > 0
      const Status s = elastic.try_tensions(motors, q, tensions_);
      if (s == Status::ok) std::copy(tensions_.data(), tensions_.data() + tensions_.size(), out);
      return s;
    } else {
      (void)motors, (void)q, (void)stiffness, (void)out;
      return Status::invalid_input;
    }
  }

  SolveResult<Eigen::VectorXd, double> solve_position_least_effort(const Eigen::Vector3d& target,
                                                                   const Eigen::VectorXd& q0,
                                                                   const LeastEffortOptions& options, bool routed,
                                                                   RoutedLimits limits) const noexcept override {
    if constexpr (kTendons) {
      if (routed) {
        SolveResult<Eigen::VectorXd, double> refused;
        refused.q = q0;
        if (!drive_) {
          refused.detail = "least-effort IK: a routing through offsets that tilt the backbone is not modelled";
          return refused;
        }
        if (limits == RoutedLimits::motor_travel) {
          return modalkin::solve_position_least_effort(dyn_, drive_->routing(), target, q0, options);
        }
        try {
          const RoutedArm<Chain> within_section_pulls(dyn_.arm(), limits);
          return modalkin::solve_position_least_effort(dyn_, within_section_pulls, target, q0, options);
        } catch (...) {  // out of memory copying the chain
          refused.detail = "least-effort IK: out of memory";
          return refused;
        }
      }
    }
    return modalkin::solve_position_least_effort(dyn_, dyn_.arm(), target, q0, options);
  }

  void rollouts(Workers* workers, std::size_t M, const AnyDynamics* const* models, BatchArray<const double> q0,
                BatchArray<const double> v0, const ForceSpec& force, int steps, double dt, Integrator integrator,
                int record_every, const RolloutOutputs& out) const noexcept override {
    auto task = [&](std::size_t begin, std::size_t end) noexcept {
      for (std::size_t r = begin; r < end; ++r) {
        const Dynamics& dyn = models != nullptr ? static_cast<const TypedDynamics*>(models[r])->dyn_ : dyn_;
        out.reports[r] = rollout(dyn, r, q0, v0, force, steps, dt, integrator, record_every, out);
      }
    };
    if (workers != nullptr && force.type != ForceSpec::Type::callback) {
      workers->run(M, 1, task);
    } else {
      task(0, M);
    }
  }

  AdaptiveReport simulate_adaptive(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, double duration,
                                   const ForceSpec& force, const AdaptiveOptions& options, std::vector<double>& t,
                                   std::vector<double>& dt, std::vector<double>& q,
                                   std::vector<double>& v) const override {
    const int n = dyn_.num_joints();
    AdaptiveWorkspace<Chain> ws(dyn_);
    Joints qs = q0, vs = v0;
    bool out_of_memory = false;
    auto record = [&](double at, const Joints& qj, const Joints& vj, double step) noexcept {
      try {
        t.push_back(at);
        dt.push_back(step);
        q.insert(q.end(), qj.data(), qj.data() + n);
        v.insert(v.end(), vj.data(), vj.data() + n);
      } catch (...) {
        out_of_memory = true;
      }
    };
    auto from_array = [&](double, const Joints&, const Joints&, Joints& tau) noexcept {
      for (int j = 0; j < n; ++j) tau[j] = force.data[static_cast<std::ptrdiff_t>(j) * force.joint_stride];
    };
    auto from_callback = [&](double at, const Joints& qj, const Joints& vj, Joints& tau) {
      return force.callback(static_cast<int>(t.size()) - 1, at, qj, vj, tau);
    };
    AdaptiveReport report;
    auto run = [&](auto&& f) { report = try_adaptive_rollout(dyn_, ws, qs, vs, duration, f, record, options); };
    switch (force.type) {
      case ForceSpec::Type::constant: run(from_array); break;
      case ForceSpec::Type::pd: {
        Joints target(n);
        for (int j = 0; j < n; ++j) target[j] = force.data[static_cast<std::ptrdiff_t>(j) * force.joint_stride];
        run(JointPD<Chain>(dyn_, target, force.kp, force.kd, force.hold_against_gravity));
        break;
      }
      case ForceSpec::Type::callback: run(from_callback); break;
      default: run([](double, const Joints&, const Joints&, Joints& tau) noexcept { tau.setZero(); }); break;
    }
    if (out_of_memory) throw std::bad_alloc();
    return report;
  }

 private:
  static Dynamics make(const Chain& arm, const DynamicsSpec& spec) {
    typename Dynamics::PhysicsList physics;
    for (std::size_t k = 0; k < spec.physics.size(); ++k) physics.push_back(spec.physics[k].template for_kind<kDof>(k));
    typename Dynamics::BodyList tips(spec.tips.begin(), spec.tips.end());
    return Dynamics(arm, physics, tips, spec.gravity,
                    spec.nodes > 0 ? spec.nodes : quadrature_nodes<typename Chain::Model>());
  }

  Status written(Status s, double* out) const noexcept {
    if (s == Status::ok) std::copy(out_.data(), out_.data() + out_.size(), out);
    return s;
  }

  template <class Matrix>
  static void write_rows(const Matrix& A, double* out) noexcept {
    for (Eigen::Index i = 0; i < A.rows(); ++i)
      for (Eigen::Index j = 0; j < A.cols(); ++j) out[i * A.cols() + j] = A(i, j);
  }

  // One rollout, row r of every array: the library's try_rollout with the force the spec names.
  static RolloutReport rollout(const Dynamics& dyn, std::size_t r, BatchArray<const double> q0,
                               BatchArray<const double> v0, const ForceSpec& force, int steps, double dt,
                               Integrator integrator, int record_every, const RolloutOutputs& out) noexcept {
    const int n = dyn.num_joints();
    const std::size_t un = static_cast<std::size_t>(n);
    const std::size_t frames = static_cast<std::size_t>(recorded_states(steps, record_every));
    double* q_rows = out.q + r * frames * un;
    double* v_rows = out.v + r * frames * un;
    std::fill(q_rows, q_rows + frames * un, std::numeric_limits<double>::quiet_NaN());
    std::fill(v_rows, v_rows + frames * un, std::numeric_limits<double>::quiet_NaN());
    RolloutReport failed;
    failed.status = StepStatus::invalid_input;
    try {  // the set-up allocates: out of memory is this rollout's invalid_input
      DynamicsWorkspace<Chain> ws(dyn);
      Joints q(n), v(n), tau = Joints::Zero(n);
      for (std::size_t j = 0; j < un; ++j) {
        q[static_cast<Eigen::Index>(j)] = q0(r, j);
        v[static_cast<Eigen::Index>(j)] = v0(r, j);
      }
      auto record = [&](int at, const Joints& qj, const Joints& vj) noexcept {
        for (std::size_t j = 0; j < un; ++j) {
          q_rows[static_cast<std::size_t>(at) * un + j] = qj[static_cast<Eigen::Index>(j)];
          v_rows[static_cast<std::size_t>(at) * un + j] = vj[static_cast<Eigen::Index>(j)];
        }
      };
      auto row_of = [&](int i) noexcept {
        return force.data + static_cast<std::ptrdiff_t>(r) * force.rollout_stride +
            static_cast<std::ptrdiff_t>(i) * force.step_stride;
      };
      auto from_array = [&](int i, double, const Joints&, const Joints&, Joints& t) noexcept {
        const double* row = row_of(i);
        for (int j = 0; j < n; ++j) t[j] = row[static_cast<std::ptrdiff_t>(j) * force.joint_stride];
      };
      RolloutReport report;
      auto run = [&](auto&& f) {
        report = try_rollout(dyn, ws, q, v, tau, steps, dt, f, record, integrator, record_every);
      };
      switch (force.type) {
        case ForceSpec::Type::zero: run([](double, const Joints&, const Joints&, Joints&) noexcept {}); break;
        case ForceSpec::Type::constant:
        case ForceSpec::Type::schedule: run(from_array); break;
        case ForceSpec::Type::pd: {
          Joints target(n);
          for (int j = 0; j < n; ++j) target[j] = row_of(0)[static_cast<std::ptrdiff_t>(j) * force.joint_stride];
          run(JointPD<Chain>(dyn, target, force.kp, force.kd, force.hold_against_gravity));
          break;
        }
        case ForceSpec::Type::computed_torque: {
          const Dynamics& model =
              force.controller_model != nullptr ? static_cast<const TypedDynamics*>(force.controller_model)->dyn_ : dyn;
          run(ComputedTorque<Chain>(model, force.path_q, force.path_v, force.path_a, force.path_rows, force.kp,
                                    force.kd));
          break;
        }
        case ForceSpec::Type::callback: run(force.callback); break;
      }
      for (std::size_t j = 0; j < un; ++j) {
        out.q_final[r * un + j] = q[static_cast<Eigen::Index>(j)];
        out.v_final[r * un + j] = v[static_cast<Eigen::Index>(j)];
      }
      return report;
    } catch (...) {
      std::fill(out.q_final + r * un, out.q_final + (r + 1) * un, std::numeric_limits<double>::quiet_NaN());
      std::fill(out.v_final + r * un, out.v_final + (r + 1) * un, std::numeric_limits<double>::quiet_NaN());
      return failed;
    }
  }

  Dynamics dyn_;
  mutable DynamicsWorkspace<Chain> ws_;
  mutable Eigen::VectorXd q_, v_, x_, out_;
  mutable Eigen::MatrixXd M_;
  struct NoDrive {};
  mutable std::conditional_t<kTendons, std::optional<TendonDrive<Chain>>, NoDrive> drive_;
  mutable Eigen::VectorXd tensions_;
  std::string tension_support_;
  const char* kind_;
};

template <class Chain>
AnyDynamics* new_dynamics(const Chain& arm, const char* kind, const DynamicsSpec& spec) {
  return new TypedDynamics<Chain>(arm, kind, spec);
}

}  // namespace modalkin::python
