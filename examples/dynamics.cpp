// Modal dynamics, the questions users ask first (docs/dynamics.md), each into a CSV of OUT:
//   1. the prototype released from a bent pose under gravity: tip path and energies (dynamics_release.csv),
//      and, undamped, the energy drift of RK4 and the midpoint rule over 10 s (dynamics_energy_drift.csv);
//   2. a 25 N step of one actuator's force, as the ROBIO 2011 paper shows: overshoot and settling
//      (dynamics_step.csv);
//   3. a two-section tendon arm with a 50 g payload: its sag beside the kinematic pose, and the least
//      tensions of its eight routed tendons that hold a target pose (dynamics_tendon_sag.csv);
//   4. a 1 kHz computed-torque loop tracking the paper's spiral with dynamics on (dynamics_tracking.csv).
// Usage: dynamics OUT [--short]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>
#include <cstdio>
#include <string>
#include <utility>

#include "example_support.hpp"
#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/dynamics/statics.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"
#include "modalkin/paper/prototype_dynamics.hpp"
#include "modalkin/paper/scenarios.hpp"

namespace mk = modalkin;
using Prototype = mk::Arm<double, 3, mk::Modal<11>, mk::Extensors>;

namespace {

Prototype::Joints bent_pose() {
  Prototype::Joints q;
  q << 0.0, 0.04, 0.04, 0.03, 0.0, 0.045, 0.05, 0.01, 0.03;
  return q;
}

// 1. Released from rest in a bent pose, default parameters (damping 15 N s/m), the default step.
bool release(const example::Args& args) {
  const auto dyn = mk::paper::prototype_dynamics(mk::paper::prototype_arm<double, mk::Modal<11>>());
  mk::DynamicsWorkspace<Prototype> ws(dyn);
  Prototype::Joints q = bent_pose(), v = Prototype::Joints::Zero();
  const Prototype::Joints tau = Prototype::Joints::Zero();
  example::Csv csv(args.out / "dynamics_release.csv", "t,x,y,z,kinetic,gravity,elastic");
  bool ok = true;
  const double dt = 1e-3, duration = args.short_run ? 0.5 : 3.0;
  for (int i = 0; i <= static_cast<int>(duration / dt); ++i) {
    if (i % 5 == 0) {
      mk::Energies<double> e;
      mk::try_energies(dyn, ws, q, v, e);
      const Eigen::Vector3d p = mk::tip_pose(dyn.arm(), q).translation();
      std::fprintf(csv.get(), "%.4f,%.6f,%.6f,%.6f,%.6e,%.6e,%.6e\n", i * dt, p.x(), p.y(), p.z(), e.kinetic, e.gravity,
                   e.elastic);
    }
    const mk::StepStatus s = mk::try_step(dyn, ws, q, v, tau, dt);
    if (s != mk::StepStatus::ok && ok) std::printf("  release: %s at t = %.3f s\n", mk::to_string(s), i * dt);
    ok = ok && (s == mk::StepStatus::ok);
  }
  std::printf("  release: |v| = %.2e m/s after %.1f s\n", v.norm(), duration);
  return ok && v.norm() < (args.short_run ? 1.0 : 0.05);  // it settles
}

// 1b. Undamped, no limit penalty, a bent pose held about mid-range by a constant force: the drift of
// the conserved energy over the horizon against the largest kinetic energy of the motion (the energy
// that moves, not the spring and holding potential), with RK4 at three steps and the implicit
// midpoint rule at 1 ms. Every step's status is checked.
bool energy_drift(const example::Args& args) {
  auto physics = mk::paper::prototype_section_physics<double>();
  physics.with_joint_damping(0).with_limit_stiffness(0);
  mk::ArmDynamics<Prototype>::PhysicsList list;
  list.fill(physics);
  const mk::ArmDynamics<Prototype> dyn(mk::paper::prototype_arm<double, mk::Modal<11>>(), list);
  mk::DynamicsWorkspace<Prototype> ws(dyn);
  const Prototype::Joints tau = Prototype::Joints::Constant(0.03 * mk::paper::kPrototypeActuatorStiffness);
  example::Csv csv(args.out / "dynamics_energy_drift.csv",
                   "integrator,dt,horizon,drift_per_largest_kinetic,steps_per_second_wall");
  const double horizon = args.short_run ? 0.2 : 10.0;
  bool reached = false;
  const std::pair<mk::Integrator, double> runs[] = {{mk::Integrator::rk4, 2e-4},
                                                    {mk::Integrator::rk4, 1e-4},
                                                    {mk::Integrator::rk4, 5e-5},
                                                    {mk::Integrator::implicit_midpoint, 1e-3}};
  for (const auto& [integrator, dt] : runs) {
    Prototype::Joints q, v = Prototype::Joints::Zero();
    q << 0.024, 0.034, 0.034, 0.03, 0.026, 0.034, 0.034, 0.027,
        0.03;  // a milder bend: the motion stays inside the limits
    mk::Energies<double> e;
    auto energy = [&] {
      mk::try_energies(dyn, ws, q, v, e);
      return e.total() - tau.dot(q);
    };
    const double e0 = energy();
    double drift = 0, largest_kinetic = 0;
    const auto start = std::chrono::steady_clock::now();
    const int steps = static_cast<int>(horizon / dt);
    for (int i = 1; i <= steps; ++i) {
      const mk::StepStatus status = mk::try_step(dyn, ws, q, v, tau, dt, integrator);
      if (status != mk::StepStatus::ok) {
        std::printf("  %s, dt = %.1e s: %s at t = %.4f s\n", mk::to_string(integrator), dt, mk::to_string(status),
                    i * dt);
        return false;
      }
      if (i % 20 == 0) {
        drift = std::max(drift, std::abs(energy() - e0));
        largest_kinetic = std::max(largest_kinetic, e.kinetic);
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(csv.get(), "%s,%.1e,%.1f,%.3e,%.0f\n", mk::to_string(integrator), dt, horizon, drift / largest_kinetic,
                 steps / wall);
    std::printf("  %s, dt = %.1e s: energy drift over %.1f s %.2e of the largest kinetic energy (%.3g J)\n",
                mk::to_string(integrator), dt, horizon, drift / largest_kinetic, largest_kinetic);
    reached = reached || (integrator == mk::Integrator::implicit_midpoint && drift <= 1e-3 * largest_kinetic);
  }
  return reached;
}

// 2. A step of 25 N on actuator 1 of the proximal section at t = 0.2 s (ROBIO 2011, Fig. 4b).
bool force_step(const example::Args& args) {
  const auto dyn = mk::paper::prototype_dynamics(mk::paper::prototype_arm<double, mk::Modal<11>>());
  mk::DynamicsWorkspace<Prototype> ws(dyn);
  Prototype::Joints q = Prototype::Joints::Zero(), v = Prototype::Joints::Zero(), tau = Prototype::Joints::Zero();
  mk::try_equilibrium(dyn, ws, tau, q);  // sagged at rest first
  example::Csv csv(args.out / "dynamics_step.csv", "t,l1,l2,l3,tip_x,tip_y,tip_z");
  const double dt = 1e-3, duration = args.short_run ? 1.0 : 8.0, before = q[0];
  std::vector<double> l1;
  for (int i = 0; i <= static_cast<int>(duration / dt); ++i) {
    tau[0] = i * dt >= 0.2 ? 25.0 : 0.0;
    if (i % 2 == 0) {
      const Eigen::Vector3d p = mk::tip_pose(dyn.arm(), q).translation();
      std::fprintf(csv.get(), "%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", i * dt, q[0], q[1], q[2], p.x(), p.y(), p.z());
    }
    l1.push_back(q[0]);
    const mk::StepStatus status = mk::try_step(dyn, ws, q, v, tau, dt);
    if (status != mk::StepStatus::ok) {
      std::printf("  step: %s at t = %.3f s\n", mk::to_string(status), i * dt);
      return false;
    }
  }
  Prototype::Joints settled = q;
  mk::try_equilibrium(dyn, ws, tau, settled);
  const double target = settled[0], peak = *std::max_element(l1.begin(), l1.end());
  std::size_t settling = l1.size();  // the first step after which l1 stays within 2 % of the step
  while (settling > 0 && std::abs(l1[settling - 1] - target) <= 0.02 * std::abs(target - before)) --settling;
  const std::string settle = settling < l1.size() ? example::sci(settling * dt - 0.2) + " s" : "beyond the run";
  std::printf(
      "  step: l1 %.4f -> %.4f m (statics), peak %.4f m, overshoot %.0f %%, 2 %% settling time %s; "
      "at %.1f s %.1e m from statics\n",
      before, target, peak, 100 * (peak - target) / (target - before), settle.c_str(), duration,
      std::abs(q[0] - target));
  return target > before && std::abs(q[0] - target) < (args.short_run ? 3e-2 : 1e-3);
}

// 3. Two tendon-pair sections hanging from the ceiling (base z down), a 50 g payload at the tip.
bool tendon_sag(const example::Args& args) {
  using Tendons = mk::Arm<double, 2, mk::Exact, mk::TendonPairs>;
  const auto section = mk::TendonPairsParametersd{}.with_length(0.18).with_radius(0.01).with_max_pull(0.015);
  Eigen::Isometry3d ceiling = Eigen::Isometry3d::Identity();
  ceiling.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Tendons arm({section, section}, {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()}, ceiling);
  mk::ArmDynamics<Tendons>::PhysicsList physics;
  physics.fill(mk::SectionPhysics<double, 2>{}.with_mass(0.04).with_disc_inertia(0.01).with_bending_stiffness(0.1));
  mk::ArmDynamics<Tendons>::BodyList tips;
  tips[1] = mk::TipBody<double>::point_mass(0.05);
  const mk::ArmDynamics<Tendons> dyn(arm, physics, tips);
  mk::DynamicsWorkspace<Tendons> ws(dyn);
  // The pulls a kinematic plan asks for, and where the arm really goes with only the holding force
  // those pulls need unloaded (the elastic force alone): it sags under its weight and the payload.
  Tendons::Joints plan(0.006, 0.0, 0.004, 0.003);
  Tendons::Joints elastic_only(4);
  mk::ArmDynamics<Tendons> weightless(arm, physics, tips, Eigen::Vector3d::Zero());
  mk::DynamicsWorkspace<Tendons> ws0(weightless);
  mk::try_holding_forces(weightless, ws0, plan, elastic_only);
  Tendons::Joints sagged = plan;
  const mk::StaticsStatus s = mk::try_equilibrium(dyn, ws, elastic_only, sagged);
  example::Csv csv(args.out / "dynamics_tendon_sag.csv", "label,xi,x,y,z");
  for (int m = 0; m <= 40; ++m) {
    const double xi = 2.0 * m / 40;
    const Eigen::Vector3d a = mk::pose(arm, plan, xi).translation(), b = mk::pose(arm, sagged, xi).translation();
    std::fprintf(csv.get(), "kinematic,%.3f,%.6f,%.6f,%.6f\nsagged,%.3f,%.6f,%.6f,%.6f\n", xi, a.x(), a.y(), a.z(), xi,
                 b.x(), b.y(), b.z());
  }
  const double sag = (mk::tip_pose(arm, plan).translation() - mk::tip_pose(arm, sagged).translation()).norm();
  // Inverse statics: what holds the planned pose under load, as the least tensions of four
  // independent tendons per section, section 2's routed through section 1 (dynamics/tendon_drive.hpp).
  Tendons::Joints hold, check;
  mk::try_holding_forces(dyn, ws, plan, hold);
  mk::TendonDrive<Tendons> drive(arm, std::numeric_limits<double>::infinity(), 40.0);
  mk::TendonDrive<Tendons>::Tensions tensions;
  const mk::TensionStatus held = drive.try_least_tensions(hold, tensions);
  drive.try_joint_forces(tensions, check);
  std::printf("  tendon arm: the payload sags the tip by %.1f mm; holding the plan takes (%s)\n", 1e3 * sag,
              mk::to_string(held));
  for (int i = 0; i < drive.num_tendons(); ++i) {
    std::printf("    section %d, tendon at %3d deg: %.3f N%s\n", i / 4 + 1, 90 * (i % 4), tensions[i],
                tensions[i] == 0 ? " (slack)" : "");
  }
  return s == mk::StaticsStatus::converged && sag > 1e-4 && held == mk::TensionStatus::ok &&
      (check - hold).cwiseAbs().maxCoeff() < 1e-9;
}

// 4. The spiral at 1 kHz: position IK at 101 points gives the joint path (warm-started, so it is
// continuous), a Catmull-Rom spline through them in time gives q_d, v_d and a_d, and computed torque
// tau = M (a_d + Kd (v_d - v) + Kp (q_d - q)) + h tracks it on the simulated arm.
struct Spline {
  std::vector<Prototype::Joints, Eigen::aligned_allocator<Prototype::Joints>> knots;
  double spacing;  // s between knots
  // q, v, a at time t.
  void at(double t, Prototype::Joints& q, Prototype::Joints& v, Prototype::Joints& a) const {
    const int last = static_cast<int>(knots.size()) - 1;
    const double x = std::clamp(t / spacing, 0.0, double(last));
    const int k = std::min(static_cast<int>(x), last - 1);
    const double u = x - k;
    const auto& p0 = knots[std::max(k - 1, 0)];
    const auto& p1 = knots[k];
    const auto& p2 = knots[k + 1];
    const auto& p3 = knots[std::min(k + 2, last)];
    const Prototype::Joints c1 = 0.5 * (p2 - p0), c2 = 0.5 * (2 * p0 - 5 * p1 + 4 * p2 - p3),
                            c3 = 0.5 * (-p0 + 3 * p1 - 3 * p2 + p3);
    q = p1 + u * (c1 + u * (c2 + u * c3));
    v = (c1 + u * (2 * c2 + 3 * u * c3)) / spacing;
    a = (2 * c2 + 6 * u * c3) / (spacing * spacing);
  }
};

bool computed_torque(const example::Args& args) {
  const auto dyn = mk::paper::prototype_dynamics(mk::paper::prototype_arm<double, mk::Modal<11>>());
  const Prototype& arm = dyn.arm();
  mk::DynamicsWorkspace<Prototype> ws(dyn);
  const double duration = args.short_run ? 2.0 : 10.0, dt = 1e-3;
  const int knots = 101, steps = static_cast<int>(duration / dt);
  Spline path{{}, duration / (knots - 1)};
  Prototype::Joints q_ik = arm.zero_joints();
  for (int i = 0; i < knots; ++i) {
    q_ik = mk::solve_position(arm, mk::paper::spiral_point(double(i) / (knots - 1)), q_ik).q;
    path.knots.push_back(q_ik);
  }
  Prototype::Joints q = path.knots[0], v = Prototype::Joints::Zero(), tau, qd, vd, ad;
  const double wn = 2 * M_PI * 8, kp = wn * wn, kd = 2 * wn;  // an 8 Hz loop, critically damped
  example::Csv csv(args.out / "dynamics_tracking.csv", "t,x,y,z,x_ref,y_ref,z_ref,error");
  double worst = 0, total = 0;
  int counted = 0;
  for (int i = 0; i < steps; ++i) {
    const double t = i * dt;
    path.at(t, qd, vd, ad);
    const Prototype::Joints a_ref = ad + kd * (vd - v) + kp * (qd - q);
    mk::try_inverse_dynamics(dyn, ws, q, v, a_ref, tau);  // tau = M a_ref + h
    const mk::StepStatus status = mk::try_step(dyn, ws, q, v, tau, dt);
    if (status != mk::StepStatus::ok) {
      std::printf("  computed torque: %s at t = %.3f s\n", mk::to_string(status), t);
      return false;
    }
    const Eigen::Vector3d p = mk::tip_pose(arm, q).translation(),
                          ref = mk::paper::spiral_point(std::min(1.0, (t + dt) / duration));
    const double error = (p - ref).norm();
    if (t >= 0.5) {  // after the start, from rest onto a moving path
      worst = std::max(worst, error);
      total += error;
      ++counted;
    }
    if (i % 10 == 0) {
      std::fprintf(csv.get(), "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3e\n", t + dt, p.x(), p.y(), p.z(), ref.x(),
                   ref.y(), ref.z(), error);
    }
  }
  std::printf(
      "  computed torque at 1 kHz along the spiral (%.0f s): tip error after 0.5 s mean %.2f mm, worst %.2f mm\n",
      duration, 1e3 * total / counted, 1e3 * worst);
  return worst < (args.short_run ? 0.03 : 0.01);
}

}  // namespace

int main(int argc, char** argv) {
  const example::Args args = example::parse(argc, argv);
  const bool a = release(args), b = energy_drift(args), c = force_step(args), d = tendon_sag(args),
             e = computed_torque(args);
  return example::verdict("dynamics", a && b && c && d && e,
                          std::string("release ") + (a ? "ok" : "FAILED") + ", energy drift " + (b ? "ok" : "FAILED") +
                              ", step " + (c ? "ok" : "FAILED") + ", tendon sag " + (d ? "ok" : "FAILED") +
                              ", computed torque " + (e ? "ok" : "FAILED"));
}
