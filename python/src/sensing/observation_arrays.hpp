#pragma once
// What shape sensing and calibration (bind_sensing.cpp, bind_calibration.cpp) check alike of the
// tracker arrays they are given: rigid frames, and where on the arm each observation sits.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/arrays.hpp"

namespace modalkin::python {

// Finite, a rotation to 1e-2 (a truncated model's own poses pass) and a last row 0 0 0 1.
inline bool is_rigid_frame(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  return T.matrix().allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-2 &&
      R.determinant() > 0 && T.matrix().row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1));
}

inline void require_rigid(const Eigen::Isometry3d& T, const std::string& name) {
  if (!is_rigid_frame(T)) {
    throw nb::value_error(
        (name + ": not a finite rigid transform (a rotation to 1e-2 and a last row 0 0 0 1)").c_str());
  }
}

// `count` values of xi, each on the arm.
inline std::vector<double> xi_values(nb::handle xi, std::size_t count, const char* name, int sections) {
  const InArray a = as_float64(xi, name);
  require_shape(a, name, {static_cast<long>(count)});
  std::vector<double> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    out[i] = a.data()[static_cast<std::ptrdiff_t>(i) * a.stride(0)];
    if (!(out[i] >= 0 && out[i] <= sections)) {
      throw nb::value_error((std::string(name) + "[" + std::to_string(i) + "] = " + std::to_string(out[i]) +
                             ": outside [0, " + std::to_string(sections) + "], the arm")
                                .c_str());
    }
  }
  return out;
}

// frame_xi for K frames: as given, or by default the section tips 1 ... N when K = N.
inline std::vector<double> frame_xi_values(nb::handle frame_xi, std::size_t K, int sections) {
  if (!frame_xi.is_none()) return xi_values(frame_xi, K, "frame_xi", sections);
  if (K != static_cast<std::size_t>(sections)) {
    throw nb::value_error(("frame_xi: needed for " + std::to_string(K) + " frames on an arm of " +
                           std::to_string(sections) + " sections (without it, one frame per section tip)")
                              .c_str());
  }
  std::vector<double> xi(K);
  for (std::size_t k = 0; k < K; ++k) xi[k] = double(k + 1);
  return xi;
}

}  // namespace modalkin::python
