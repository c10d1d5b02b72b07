#pragma once
// What shape sensing (sensing/shape_sensing.hpp) takes besides the observations, and what it returns:
// the arm's joints that explain the markers best, how well they are known, and how well they fit.

#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

namespace modalkin {

enum class SensingStatus : std::uint8_t {
  ok,             // the fit explains the markers to the stated noise
  poor_fit,       // converged, but the residual is beyond options.max_residual times the noise
  ambiguous,      // two readings explain the markers equally well: the one nearest `previous` is returned
  unobservable,   // the markers do not determine every joint (joint_sigma is infinite for those)
  not_converged,  // the iteration limit came first: q is the best found
  invalid_input,  // an observation off the arm or not finite, a previous of the wrong size: q untouched
};

constexpr const char* to_string(SensingStatus s) {
  switch (s) {
    case SensingStatus::ok: return "ok";
    case SensingStatus::poor_fit: return "poor_fit";
    case SensingStatus::ambiguous: return "ambiguous";
    case SensingStatus::unobservable: return "unobservable";
    case SensingStatus::not_converged: return "not_converged";
    default: return "invalid_input";
  }
}

template <class Scalar>
struct SensingOptions {
  // The tracker's noise, one standard deviation: each residual is divided by it, so that the fit
  // weighs millimetres against degrees as the tracker does and the covariance is in its units.
  Scalar position_sigma = Scalar(2e-4);                                // m
  Scalar rotation_sigma = Scalar(0.2 * 3.14159265358979323846 / 180);  // rad
  // The whitened RMS residual beyond which the fit is poor_fit: 1 is the noise itself.
  Scalar max_residual = Scalar(3);
  int max_iterations = 60;
};

// Section k's configuration as read, with one standard deviation of each coordinate.
template <class Scalar>
struct SectionReading {
  Eigen::Matrix<Scalar, 2, 1> b;        // rad
  Scalar s;                             // m
  Eigen::Matrix<Scalar, 2, 1> b_sigma;  // rad
  Scalar s_sigma;                       // m: 0 for a kind whose length is held
};

template <class Scalar, int Joints>
struct ShapeEstimate {
  using JointVector = Eigen::Matrix<Scalar, Joints, 1>;
  using Covariance = Eigen::Matrix<Scalar, Joints, Joints>;
  JointVector q;            // the arm's own joints (a routed arm's motors)
  Covariance covariance;    // of q, from the stated noise; infinite where unobservable
  JointVector joint_sigma;  // sqrt of its diagonal
  std::vector<SectionReading<Scalar>, Eigen::aligned_allocator<SectionReading<Scalar>>> sections;
  Scalar residual_rms = std::numeric_limits<Scalar>::quiet_NaN();        // whitened: about 1 at the noise
  Scalar max_position_error = std::numeric_limits<Scalar>::quiet_NaN();  // m, the worst marker
  Scalar max_rotation_error = std::numeric_limits<Scalar>::quiet_NaN();  // rad, the worst frame
  int iterations = 0;
  int rank = 0;  // how many joint directions the markers determine, of num_joints
  SensingStatus status = SensingStatus::invalid_input;

  bool usable() const noexcept { return status == SensingStatus::ok; }
};

template <class A>
using ShapeEstimateOf = ShapeEstimate<typename A::Scalar, A::kJoints>;

}  // namespace modalkin
