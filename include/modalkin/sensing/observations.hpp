#pragma once
// What a tracker saw of an arm, for shape sensing (sensing/shape_sensing.hpp): rigid bodies' frames
// and single markers' positions, each fixed to the arm at a point xi along it (core/xi.hpp).
//
// A marker sits at a known place on the arm: at xi, in the arm's frame there (the section's own frame:
// at an integer xi = k, section k's tip before its joint offset), displaced by `offset`. A ring of three
// markers on a section's tip disc is three PointObservations at xi = k with the ring's offsets. The
// measurements are in the tracker's frame; `world_from_tracker` places it in the arm's world (the frame
// the arm's base mount is given in), so neither the base nor the earlier sections need subtracting by
// hand.

#include <vector>

#include <Eigen/Geometry>
#include <Eigen/StdVector>

namespace modalkin {

template <class Scalar>
struct FrameObservation {
  using Transform = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
  Scalar xi;                                 // where on the arm, in [0, N]
  Transform measured;                        // the tracked body's frame, in the tracker's frame
  Transform offset = Transform::Identity();  // the tracked body's frame in the arm's frame at xi
};

template <class Scalar>
struct PointObservation {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  Scalar xi;                         // where on the arm, in [0, N]
  Vector3 measured;                  // m, in the tracker's frame
  Vector3 offset = Vector3::Zero();  // m, the marker in the arm's frame at xi
};

template <class Scalar>
struct Observations {
  using Transform = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
  std::vector<FrameObservation<Scalar>, Eigen::aligned_allocator<FrameObservation<Scalar>>> frames;
  std::vector<PointObservation<Scalar>, Eigen::aligned_allocator<PointObservation<Scalar>>> points;
  Transform world_from_tracker = Transform::Identity();

  std::size_t size() const noexcept { return frames.size() + points.size(); }
  // Residual rows: 6 per frame, 3 per point.
  int residual_count() const noexcept { return static_cast<int>(6 * frames.size() + 3 * points.size()); }

  // One tracked frame at each section's tip, section k's at xi = k + 1 (the usual rig).
  static Observations section_tips(const std::vector<Transform, Eigen::aligned_allocator<Transform>>& tips) {
    Observations o;
    for (std::size_t k = 0; k < tips.size(); ++k) o.frames.push_back({Scalar(k + 1), tips[k], Transform::Identity()});
    return o;
  }
};

using FrameObservationd = FrameObservation<double>;
using PointObservationd = PointObservation<double>;
using Observationsd = Observations<double>;

}  // namespace modalkin
