// Cold-start inverse kinematics on seeded reachable targets, default options: for every section kind
// with 2 and 3 sections, the routed tendon arm and the paper's prototype, 1000 targets each (the pose
// of a random q inside the feasible set), pose IK and position IK from the zero joints. Prints, per
// suite, how many were reached (1e-6 m and 1e-5 rad for a pose, 1e-6 m for a position, judged by the
// forward kinematics at the returned q), the statuses of the rest, and the mean, median, 99th
// percentile and worst time per solve, also as multiples of one curve-parametric section transform
// (section_htm/cp) timed in the same run. Then position IK's time budget: 10^4 targets in the
// prototype's reach (most of them outside its workspace, the slow case), with and without
// options.max_time = 50 us. Exits non-zero unless every suite's targets are all reached.
//
//   build/release/bench/ik_suites [--targets N] [--csv out/ik_suites.csv] [--untimed] [--no-budget]
//
// --untimed lifts the pose solver's default 50 ms budget, so that the counts do not depend on the
// machine's load (the ctest ik_suites runs so); the options are otherwise the defaults.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "bench_inputs.hpp"
#include "modalkin/ik/pose.hpp"
#include "modalkin/ik/position.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;

namespace {

constexpr double kPi = 3.14159265358979323846;
using Clock = std::chrono::steady_clock;

double microseconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

// One section transform of the curve-parametric baseline: the unit the paper's timings are given in.
double section_htm_cp_us() {
  const auto section = mk::paper::prototype_section<double>();
  const auto& inputs = mk::bench::section_inputs();
  mk::ElementVector<double> e;
  double sink = 0, best = INFINITY;
  for (int round = 0; round < 7; ++round) {
    const auto start = Clock::now();
    for (int i = 0; i < 1 << 20; ++i) {
      mk::evaluate_extensor_section<mk::CurveParametric>(section, inputs[i & (mk::bench::kInputs - 1)], 1.0, e);
      sink += e[0];
    }
    best = std::min(best, microseconds(start, Clock::now()) / double(1 << 20));
  }
  if (sink == 42.0) std::puts("");  // keeps the loop
  return best;
}

struct Times {
  std::vector<double> us;
  void add(double t) { us.push_back(t); }
  double quantile(double p) {
    std::sort(us.begin(), us.end());
    return us[std::min(us.size() - 1, static_cast<std::size_t>(p * double(us.size())))];
  }
  double mean() const {
    double s = 0;
    for (double t : us) s += t;
    return s / double(us.size());
  }
};

struct SuiteResult {
  std::string name;
  int targets = 0, pose_reached = 0, position_reached = 0, false_unreachable = 0;
  Times pose, position;
  std::map<std::string, int> pose_misses, position_misses;  // status of each target not reached
};

template <class Arm>
typename Arm::Joints random_feasible(const Arm& arm, std::mt19937_64& rng) {
  const typename Arm::Joints lo = mk::lower_limits(arm), hi = mk::upper_limits(arm);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  typename Arm::Joints q(arm.num_joints());
  do {
    for (int j = 0; j < arm.num_joints(); ++j) q[j] = lo[j] + u(rng) * (hi[j] - lo[j]);
  } while (!mk::within_limits(arm, q));
  return q;
}

mk::PoseOptions g_pose_options;

template <class Arm>
SuiteResult run_suite(const std::string& name, const Arm& arm, int targets, unsigned seed) {
  SuiteResult out;
  out.name = name;
  out.targets = targets;
  std::mt19937_64 rng(seed);
  const typename Arm::Joints start = arm.zero_joints();
  for (int n = 0; n < targets; ++n) {
    const auto target = mk::tip_pose(arm, random_feasible(arm, rng));
    const Eigen::Vector3d p = target.translation();
    const Eigen::Matrix3d R = target.linear();
    const auto t0 = Clock::now();
    const auto pose = mk::solve_pose(arm, target, start, g_pose_options);
    const auto t1 = Clock::now();
    const auto position = mk::solve_position(arm, p, start);
    const auto t2 = Clock::now();
    out.pose.add(microseconds(t0, t1));
    out.position.add(microseconds(t1, t2));
    const auto at_pose = mk::tip_pose(arm, pose.q);
    const bool pose_ok =
        (at_pose.translation() - p).norm() <= 1e-6 && mk::rotation_angle_between<double>(R, at_pose.linear()) <= 1e-5;
    const bool position_ok = (mk::tip_pose(arm, position.q).translation() - p).norm() <= 1e-6;
    out.pose_reached += pose_ok;
    out.position_reached += position_ok;
    if (!pose_ok) ++out.pose_misses[mk::to_string(pose.status)];
    if (!position_ok) ++out.position_misses[mk::to_string(position.status)];
    // Reachable by construction: a solver that says otherwise is wrong.
    if (pose.status == mk::SolveStatus::unreachable || position.status == mk::SolveStatus::unreachable) {
      ++out.false_unreachable;
    }
  }
  return out;
}

template <class Kind>
typename Kind::template Parameters<double> kind_section();
template <>
mk::SectionParametersd kind_section<mk::Extensors>() {
  return mk::paper::prototype_section<double>();
}
template <>
mk::ExtensibleBendingParametersd kind_section<mk::ExtensibleBending>() {
  return mk::ExtensibleBendingParametersd{}.with_max_bend(kPi / 2).with_length_range(0.10, 0.14);
}
template <>
mk::InextensibleBendingParametersd kind_section<mk::InextensibleBending>() {
  return mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(kPi / 2);
}
template <>
mk::TendonPairsParametersd kind_section<mk::TendonPairs>() {
  return mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
}
template <>
mk::SegmentedSectionParametersd kind_section<mk::SegmentedExtensors>() {
  return mk::SegmentedSectionParametersd{}
      .with_rest_length(0.15)
      .with_radius(0.0125)
      .with_limits(0.0, 0.06)
      .with_segments(4);
}

// Sections of one kind, each mounted turned by 60 degrees about z on the one before.
template <class Kind, int Sections>
mk::Arm<double, Sections, mk::Exact, Kind> kind_arm() {
  using A = mk::Arm<double, Sections, mk::Exact, Kind>;
  typename A::SectionList sections;
  typename A::OffsetList offsets;
  for (int k = 0; k < Sections; ++k) {
    sections[k] = kind_section<Kind>();
    offsets[k] = Eigen::Isometry3d::Identity();
    offsets[k].linear() = Eigen::AngleAxisd(kPi / 3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  return A(sections, offsets);
}

template <class Kind>
void run_kind(std::vector<SuiteResult>& results, int targets) {
  const std::string name = Kind::name();
  results.push_back(run_suite(name + " x2", kind_arm<Kind, 2>(), targets, 2));
  results.push_back(run_suite(name + " x3", kind_arm<Kind, 3>(), targets, 3));
}

// Position IK on the prototype with and without a budget: worst and 99.9th percentile time, statuses.
void budget_study(double unit) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const double reach = mk::reach_bound(arm).distance;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> targets;
  while (targets.size() < 10000) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if (p.norm() <= 1.0) targets.push_back(reach * p);
  }
  std::printf("\nPosition IK, 10^4 targets uniform in the prototype's reach ball (radius %.3f m), cold from q = 0:\n\n",
              reach);
  std::printf(
      "| max_time | converged | mean | 99.9th pct | worst | worst / budget | worst of the best of 3 runs | statuses |\n"
      "|---|---|---|---|---|---|---|---|\n");
  for (const double budget : {double(INFINITY), 50e-6}) {
    mk::PositionOptions options;
    options.max_time = budget;
    mk::PositionWorkspace<std::decay_t<decltype(arm)>> ws(arm);
    Times t, least_disturbed;
    std::map<std::string, int> statuses;
    int converged = 0;
    for (const auto& p : targets) {
      double best = INFINITY;
      for (int run = 0; run < 3; ++run) {  // the same solve thrice: the least disturbed by the machine
        const auto t0 = Clock::now();
        const auto& r = mk::solve_position(arm, ws, p, arm.zero_joints(), options);
        const double us = microseconds(t0, Clock::now());
        best = std::min(best, us);
        if (run > 0) continue;
        t.add(us);
        converged += r.ok();
        ++statuses[mk::to_string(r.status)];
      }
      least_disturbed.add(best);
    }
    const double worst = t.quantile(1.0), worst_least = least_disturbed.quantile(1.0);
    std::string counts;
    for (const auto& [status, count] : statuses)
      counts += (counts.empty() ? "" : ", ") + status + " " + std::to_string(count);
    const auto ratio = [&](double us) {
      return std::isfinite(budget) ? " (" + std::to_string(us / (budget * 1e6)).substr(0, 4) + " x the budget)"
                                   : std::string();
    };
    std::printf("| %s | %d | %.1f us | %.1f us | %.1f us (%.0f x section_htm/cp) | %s | %.1f us%s | %s |\n",
                std::isfinite(budget) ? "50 us" : "none", converged, t.mean(), t.quantile(0.999), worst, worst / unit,
                (std::isfinite(budget) ? ratio(worst) : std::string("-")).c_str(), worst_least,
                ratio(worst_least).c_str(), counts.c_str());
  }
}

std::string misses(const std::map<std::string, int>& m) {
  std::string s;
  for (const auto& [status, count] : m) s += (s.empty() ? "" : ", ") + status + " " + std::to_string(count);
  return s.empty() ? "-" : s;
}

}  // namespace

int main(int argc, char** argv) {
  int targets = 1000;
  const char* csv = nullptr;
  bool budget = true;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--targets") == 0 && i + 1 < argc) targets = std::atoi(argv[++i]);
    if (std::strcmp(argv[i], "--csv") == 0 && i + 1 < argc) csv = argv[++i];
    if (std::strcmp(argv[i], "--untimed") == 0) g_pose_options.max_time = INFINITY;
    if (std::strcmp(argv[i], "--no-budget") == 0) budget = false;
  }
  std::vector<SuiteResult> results;
  results.push_back(
      run_suite("paper prototype (msf11)", mk::paper::prototype_arm<double, mk::Modal<11>>(), targets, 1));
  results.push_back(run_suite("paper prototype (exact)", mk::paper::prototype_arm<double, mk::Exact>(), targets, 1));
  run_kind<mk::Extensors>(results, targets);
  run_kind<mk::ExtensibleBending>(results, targets);
  run_kind<mk::InextensibleBending>(results, targets);
  run_kind<mk::TendonPairs>(results, targets);
  run_kind<mk::SegmentedExtensors>(results, targets);
  using Pairs = mk::Arm<double, 2, mk::Exact, mk::TendonPairs>;
  results.push_back(
      run_suite("tendon_pairs x2 routed", mk::RoutedArm<Pairs>(kind_arm<mk::TendonPairs, 2>()), targets, 4));
  const double unit = section_htm_cp_us();

  std::printf("One curve-parametric section transform (section_htm/cp): %.4f us\n\n", unit);
  std::printf(
      "| suite | solve | reached | not reached | mean | median | 99th pct | worst | worst / section_htm/cp |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  FILE* out = csv != nullptr ? std::fopen(csv, "w") : nullptr;
  if (out != nullptr)
    std::fprintf(out, "suite,solve,targets,reached,mean_us,median_us,p99_us,worst_us,section_htm_cp_us\n");
  for (auto& r : results) {
    for (int which = 0; which < 2; ++which) {
      Times& t = which == 0 ? r.pose : r.position;
      const int reached = which == 0 ? r.pose_reached : r.position_reached;
      const char* solve = which == 0 ? "pose" : "position";
      const double mean = t.mean(), median = t.quantile(0.5), p99 = t.quantile(0.99), worst = t.quantile(1.0);
      std::printf(
          "| %s | %s | %d/%d | %s | %.1f us (%.0f x) | %.1f us (%.0f x) | %.1f us (%.0f x) | %.1f us | %.0f x |\n",
          r.name.c_str(), solve, reached, r.targets, misses(which == 0 ? r.pose_misses : r.position_misses).c_str(),
          mean, mean / unit, median, median / unit, p99, p99 / unit, worst, worst / unit);
      if (out != nullptr) {
        std::fprintf(out, "%s,%s,%d,%d,%.3f,%.3f,%.3f,%.3f,%.5f\n", r.name.c_str(), solve, r.targets, reached, mean,
                     median, p99, worst, unit);
      }
    }
  }
  if (out != nullptr) std::fclose(out);
  if (budget) budget_study(unit);
  int failed = 0;
  for (const auto& r : results) {
    failed += (r.targets - r.pose_reached) + (r.targets - r.position_reached) + r.false_unreachable;
    if (r.false_unreachable > 0)
      std::printf("%s: %d reachable targets called unreachable\n", r.name.c_str(), r.false_unreachable);
  }
  if (failed > 0) std::printf("ik_suites: %d targets not reached\n", failed);
  return failed == 0 ? 0 : 1;
}
