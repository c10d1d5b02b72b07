#pragma once
// Calibration: the parameters of a real arm (its sections' lengths and radii, base mount, joint
// offsets, actuator zeros) that explain recorded (command, tracker observations) samples best, by
// Levenberg-Marquardt on the residuals whitened by the tracker's noise, with Huber's loss against
// outliers and parameter Jacobians by AutoDiff through the arm's own kinematics (docs/calibration.md).
//
// The result carries the calibrated arm, each parameter's estimate and standard error, the parameter
// combinations the data cannot see (which stay at their nominal values), the outliers, and the
// residuals before and after; its status says whether the fit converged and reaches the noise.
// Calibration is an offline step: it allocates, and throws std::invalid_argument for invalid input.

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "modalkin/calibration/calibration_options.hpp"
#include "modalkin/calibration/calibration_result.hpp"
#include "modalkin/calibration/detail/calibration_rows.hpp"
#include "modalkin/calibration/detail/identifiability.hpp"
#include "modalkin/calibration/detail/parameter_set.hpp"
#include "modalkin/sensing/shape_sensing.hpp"

namespace modalkin {

namespace detail {

template <class A>
void validate_calibration_input(const A& arm, const CalibrationSamples<double>& samples,
                                const CalibrationOptions& options) {
  const auto fail = [](const std::string& why) { throw std::invalid_argument("modalkin: calibrate: " + why); };
  if (samples.empty()) fail("no samples");
  if (!(options.position_sigma > 0) || !(options.rotation_sigma > 0))
    fail("position_sigma and rotation_sigma must be > 0");
  if (!(options.huber >= 0) || !(options.outlier > 0) || !(options.max_residual > 0) ||
      !(options.rank_tolerance > 0 && options.rank_tolerance < 1) || options.max_iterations < 1 ||
      !(options.max_outlier_fraction >= 0 && options.max_outlier_fraction < 1)) {
    fail(
        "huber must be >= 0, outlier and max_residual > 0, rank_tolerance and max_outlier_fraction in (0, 1), "
        "max_iterations >= 1");
  }
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const auto& sample = samples[s];
    const std::string which = "sample " + std::to_string(s) + ": ";
    if (sample.command.size() != arm.num_joints() || !sample.command.allFinite()) {
      fail(which + "the command needs " + std::to_string(arm.num_joints()) + " finite joints (got " +
           std::to_string(sample.command.size()) + ")");
    }
    if (!valid_observations(sample.observations, arm.num_sections())) {
      fail(which + "invalid observations (none, one not finite, a frame not rigid, or xi outside [0, " +
           std::to_string(arm.num_sections()) + "])");
    }
  }
}

// Levenberg-Marquardt from theta (updated in place) to a minimum of the robust cost.
struct CalibrationFit {
  Accumulated at;  // the residuals and normal equations at the final theta
  int iterations = 0;
  bool converged = false;
};
template <class A>
CalibrationFit levenberg_marquardt(const A& nominal, const ParameterSet<A>& set, std::vector<double>& theta,
                                   const CalibrationSamples<double>& samples, const CalibrationOptions& options,
                                   const std::vector<bool>* excluded) {
  const int n = set.size();
  CalibrationFit out;
  out.at = accumulate(nominal, set, theta, samples, options, true, excluded);
  double mu = 1e-3;  // damping, relative to the scaled normal matrix's unit diagonal
  out.converged = n == 0;
  while (!out.converged && out.iterations < options.max_iterations) {
    ++out.iterations;
    const ParameterSpace space(out.at.normal, options.rank_tolerance);
    bool accepted = false;
    for (int attempt = 0; attempt < 30 && !accepted; ++attempt) {
      const Eigen::VectorXd step = space.step(out.at.gradient, mu);
      std::vector<double> trial = theta;
      for (int j = 0; j < n; ++j) trial[static_cast<std::size_t>(j)] += step[j];
      double cost = std::numeric_limits<double>::infinity();
      try {
        cost = accumulate(nominal, set, trial, samples, options, false, excluded).cost;
      } catch (const std::invalid_argument&) {  // the step left the valid arms (a radius past its length)
      }
      const double scaled_step = (space.scale.asDiagonal() * step).norm();
      if (cost <= out.at.cost) {
        const bool small = out.at.cost - cost <= 1e-12 * out.at.cost || scaled_step <= 1e-10;
        theta = trial;
        out.at = accumulate(nominal, set, theta, samples, options, true, excluded);
        mu = std::max(mu / 3, 1e-12);
        accepted = true;
        out.converged = small;
      } else {
        mu *= 4;
        if (scaled_step <= 1e-10) accepted = out.converged = true;  // nothing left to gain in any direction
      }
    }
    if (!accepted) out.converged = true;  // no step lowers the cost: a minimum to the damping's reach
  }
  return out;
}

// The blocks whose whitened residual norm is beyond options.outlier * sqrt(rows).
inline std::vector<bool> beyond_outlier(const Accumulated& at, const CalibrationOptions& options) {
  std::vector<bool> beyond(at.blocks.size());
  for (std::size_t b = 0; b < at.blocks.size(); ++b) {
    beyond[b] = at.blocks[b].norm > options.outlier * std::sqrt(double(at.blocks[b].rows));
  }
  return beyond;
}

// Residual statistics over the inliers.
inline void residual_statistics(const Accumulated& at, const std::vector<bool>& inlier, int rank, double& residual_rms,
                                double& position_rms, double& rotation_rms) {
  double whitened = 0, position = 0, rotation = 0;
  int rows = 0, blocks = 0, frames = 0;
  for (std::size_t b = 0; b < at.blocks.size(); ++b) {
    if (!inlier[b]) continue;
    const auto& block = at.blocks[b];
    whitened += block.norm * block.norm;
    position += block.position2;
    rotation += block.rotation2;
    rows += block.rows;
    ++blocks;
    if (block.rows == 6) ++frames;
  }
  residual_rms = std::sqrt(whitened / std::max(1, rows - rank));
  position_rms = std::sqrt(position / std::max(1, blocks));
  rotation_rms = frames > 0 ? std::sqrt(rotation / frames) : 0.0;
}

}  // namespace detail

template <class A>
Calibration<A> calibrate(const A& nominal, const CalibrationSamples<double>& samples,
                         const CalibrationOptions& options = {}) {
  static_assert(std::is_same_v<typename A::Scalar, double>, "calibrate: an arm of doubles");
  detail::validate_calibration_input(nominal, samples, options);
  const detail::ParameterSet<A> set(nominal, options);
  const int n = set.size();
  std::vector<double> theta = set.nominal;

  // Huber's loss first; then, as long as the outliers it leaves beyond options.outlier change, the fit
  // again without them, so that they bias it by nothing rather than by a bounded amount.
  std::vector<bool> excluded;
  auto fit = detail::levenberg_marquardt(nominal, set, theta, samples, options, nullptr);
  int iterations = fit.iterations;
  bool converged = fit.converged;
  const auto too_many = [&](const std::vector<bool>& beyond) {  // a misfit, not outliers: keep them all
    return double(std::count(beyond.begin(), beyond.end(), true)) >
        options.max_outlier_fraction * double(beyond.size());
  };
  for (int round = 0; options.reject_outliers && round < 5; ++round) {
    const std::vector<bool> beyond = detail::beyond_outlier(fit.at, options);
    if (beyond == excluded || std::count(beyond.begin(), beyond.end(), true) == 0 || too_many(beyond)) break;
    excluded = beyond;
    fit = detail::levenberg_marquardt(nominal, set, theta, samples, options, &excluded);
    iterations += fit.iterations;
    converged = fit.converged;
  }
  const auto& at = fit.at;

  CalibrationReport out;
  out.zeros = Eigen::VectorXd::Zero(nominal.num_joints());
  const detail::ParameterSpace space(at.normal, options.rank_tolerance);
  out.rank = space.rank();
  out.iterations = iterations;
  std::vector<bool> inlier = detail::beyond_outlier(at, options);
  const bool misfit = too_many(inlier);
  inlier.flip();
  if (misfit) inlier.assign(inlier.size(), true);  // the statistics over all: they show the misfit
  detail::residual_statistics(at, inlier, out.rank, out.residual_rms, out.position_rms, out.rotation_rms);
  const auto before = detail::accumulate(nominal, set, set.nominal, samples, options, false);
  detail::residual_statistics(before, inlier, 0, out.residual_rms_before, out.position_rms_before,
                              out.rotation_rms_before);
  std::vector<bool> identifiable;
  out.covariance = space.covariance(out.residual_rms * out.residual_rms, identifiable);
  out.unidentifiable = space.unseen(set.names);
  for (int j = 0; j < n; ++j) {
    const auto J = static_cast<std::size_t>(j);
    const double se = std::sqrt(out.covariance(j, j));
    out.parameters.push_back({set.names[J], set.slots[J].group, set.nominal[J], theta[J], se, identifiable[J]});
    if (set.slots[J].group == ParameterGroup::actuator_zero) out.zeros[set.slots[J].index] = theta[J];
  }
  std::size_t b = 0;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const int count = static_cast<int>(samples[s].observations.size());
    for (int o = 0; o < count; ++o, ++b) {
      const double norm = at.blocks[b].norm;
      if (norm > options.outlier * std::sqrt(double(at.blocks[b].rows))) out.outliers.push_back({int(s), o, norm});
    }
  }
  out.status = !converged
      ? CalibrationStatus::not_converged
      : (misfit || out.residual_rms > options.max_residual ? CalibrationStatus::poor_fit : CalibrationStatus::ok);
  return Calibration<A>(set.template arm<double>(nominal, theta), std::move(out));
}

}  // namespace modalkin
