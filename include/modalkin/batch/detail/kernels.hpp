#pragma once
// The batch functions' inner loops (batch/batch.hpp): one block of W configurations at a time, lanes =
// configurations (core/lanes.hpp). A linear kind's map (kLinearMap) runs on the lanes with its own
// scalar code; any other map lane by lane (it may take square roots and arcsines); the generated MSFs
// and every product after them run on whole lanes.
//
// Each lane follows its own xi: section k is evaluated at clamp(xi - k, 0, 1), which is exactly the
// scalar path's xi_k on the sections it evaluates, and the identity (exactly) beyond them, so one pass
// over every section serves any mix of xi. A section's joint offset applies per lane (a blend).

#include <algorithm>
#include <array>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "modalkin/batch/array.hpp"
#include "modalkin/generated/msf.hpp"
#include "modalkin/batch/detail/lane_frames.hpp"
#include "modalkin/core/lanes.hpp"
#include "modalkin/core/status.hpp"
#include "modalkin/core/xi.hpp"
#include "modalkin/kinds/kind.hpp"

namespace modalkin::detail {

template <class Arm, int W>
class BatchKernel {
 public:
  using L = simd::Lanes<double, W>;
  static constexpr int kDof = Arm::kDof;
  using Model = typename Arm::Model;
  using Kind = typename Arm::Kind;
  static constexpr bool kLinearMap = kHasLinearMap<Kind>;
  using Local = LaneLocal<W>;
  using Frame = LaneFrame<W>;
  static void frame_finite(const Frame& T, bool (&finite)[W]) noexcept { lane_frame_finite(T, finite); }

  // One block of W rows: first .. first + lanes - 1 of the batch, the last one repeated in the spare
  // lanes of a partial block (computed and dropped).
  struct Block {
    std::size_t first = 0;
    int lanes = 0;
    std::size_t row(int l) const noexcept { return first + static_cast<std::size_t>(std::min(l, lanes - 1)); }
  };

  BatchKernel(const Arm& arm, const BatchArray<const double>& Q, const BatchXi& xi, JointFrame frame)
      : arm_(arm), Q_(Q), xi_(xi), frame_(frame) {
    const int n = arm.num_joints();
    if constexpr (Arm::kJoints == Eigen::Dynamic) q_.resize(static_cast<std::size_t>(n));  // once per call
    if constexpr (kLinearMap) {  // a constant dconfiguration/dq
      if constexpr (Arm::kSections == Eigen::Dynamic) slopes_.resize(static_cast<std::size_t>(arm.num_sections()));
      const typename Kind::template Joints<double> zero = Kind::template Joints<double>::Zero();
      for (int k = 0; k < arm.num_sections(); ++k)
        slopes_[k] = Kind::configuration_jacobian(arm.configuration_map(k), zero);
    }
  }

  // Loads a block: every joint of every lane, xi per lane, and which lanes the scalar path would
  // accept (finite joints, xi in [0, N]).
  void load(const Block& b) noexcept {
    const std::size_t n = static_cast<std::size_t>(arm_.num_joints());
    const bool contiguous = b.lanes == W && Q_.row_stride == 1;
    L finite(0.0);  // x * 0 is 0 for a finite x, NaN for an infinite or NaN one (every joint, as the scalar call)
    for (std::size_t j = 0; j < n; ++j) {
      L& v = q_[j];
      if (contiguous) {
        v = L::load(&Q_(b.first, j));  // one (unaligned) vector load
      } else {
        double lanes[W];
        for (int l = 0; l < W; ++l) lanes[l] = Q_(b.row(l), j);
        v = L::load(lanes);
      }
      finite += v * 0.0;
    }
    for (int l = 0; l < W; ++l) {
      const double x = xi_(b.row(l));
      XiLocation<double> at{0, 0.0};
      valid_[l] = locate_xi(x, arm_.num_sections(), at) && finite[l] == 0.0;
      xi_lanes_[l] = valid_[l] ? x : 0.0;  // any value for a bad row: its lane is dropped
      point_section_[l] = valid_[l] ? at.section : 0;
    }
  }

  bool valid(int l) const noexcept { return valid_[l]; }

  // The pose of every lane.
  void pose(Frame& T) const noexcept {
    set_identity(T);
    Configuration<L> c;
    L xi_k, e[9];
    for (int k = 0; k < arm_.num_sections(); ++k) {
      section_input<false>(k, c, xi_k, nullptr);
      generated::Msf<Model::order>::evaluate(xi_k, c.bx, c.by, c.s_rest, c.s_extension, e);
      Local S = from_elements(e);
      apply_offset(k, S);
      right_multiply(T, S);
    }
    if (arm_.has_base()) base_times<true>(arm_.base().matrix(), T);
  }

  // The pose and dT/dq_j of every lane: the arm's differentiate() on lanes; dT holds num_joints().
  void derivatives(Frame& T, Frame* dT) const noexcept {
    set_identity(T);
    Configuration<L> c;
    Columns dc;
    Partials de;
    L xi_k, e[9];
    for (int k = 0; k < arm_.num_sections(); ++k) {
      section_input<true>(k, c, xi_k, &dc);
      generated::Msf<Model::order>::evaluate(xi_k, c.bx, c.by, c.s_rest, c.s_extension, e, dc, de);
      Local S = from_elements(e);
      apply_offset(k, S);
      for (int j = 0; j < kDof * k; ++j) right_multiply(dT[j], S);
      for (int m = 0; m < kDof; ++m) {
        Local dS = from_partials(de, m);
        apply_offset(k, dS);
        times_derivative(T, dS, dT[kDof * k + m]);
      }
      right_multiply(T, S);
    }
    if (arm_.has_base()) {
      for (int j = 0; j < arm_.num_joints(); ++j) base_times<false>(arm_.base().matrix(), dT[j]);
      base_times<true>(arm_.base().matrix(), T);
    }
  }

  // Lanes [0, b.lanes) of v to element k of their rows of `out` (one vector store when it can).
  static void scatter(const Block& b, const L& v, const BatchArray<double>& out, std::size_t k) noexcept {
    if (b.lanes == W && out.row_stride == 1) {
      v.store(&out(b.first, k));
    } else {
      for (int l = 0; l < b.lanes; ++l) out(b.first + static_cast<std::size_t>(l), k) = v[l];
    }
  }

 private:
  struct Columns {  // dc = dconfiguration/dq per lane, for the generated MSFs
    L d[4][kDof];
    static constexpr int cols() noexcept { return kDof; }
    const L& operator()(int c, int m) const noexcept { return d[c][m]; }
  };
  struct Partials {
    L d[9][kDof];
    L& operator()(int i, int m) noexcept { return d[i][m]; }
  };

  // Section k's configuration (and dconfiguration/dq) per lane and its xi per lane: the part of a
  // section before the MSF. A linear map runs on the lanes, any other lane by lane.
  template <bool WithColumns>
  void section_input(int k, Configuration<L>& c, L& xi_k, Columns* dc) const noexcept {
    // A lane whose point lies before section k needs none of it (it is the identity there), and its
    // joints may be anything the scalar call never reads: the section is taken straight for that lane.
    bool beyond[W], any_beyond = false;
    for (int l = 0; l < W; ++l) {
      beyond[l] = k > point_section_[l];
      any_beyond = any_beyond || beyond[l];
    }
    if constexpr (kLinearMap) {
      std::array<L, kDof> joints;
      for (int m = 0; m < kDof; ++m) joints[m] = q_[kDof * k + m];
      if (any_beyond) {
        for (int m = 0; m < kDof; ++m) {
          double values[W];
          for (int l = 0; l < W; ++l) values[l] = beyond[l] ? 0.0 : joints[m][l];
          joints[m] = L::load(values);
        }
      }
      c = Kind::configuration(arm_.configuration_map(k), joints);  // the scalar map's own arithmetic
      if constexpr (WithColumns) {
        for (int r = 0; r < 4; ++r)
          for (int m = 0; m < kDof; ++m) dc->d[r][m] = L(slopes_[k](r, m));
      }
    } else {
      double lanes[4][W], slopes[4][kDof][W];
      for (int l = 0; l < W; ++l) {
        typename Kind::template Joints<double> joints;
        for (int m = 0; m < kDof; ++m) joints[m] = beyond[l] ? 0.0 : q_[kDof * k + m][l];
        const Configuration<double> cl = Kind::configuration(arm_.configuration_map(k), joints);
        lanes[0][l] = cl.bx;
        lanes[1][l] = cl.by;
        lanes[2][l] = cl.s_rest;
        lanes[3][l] = cl.s_extension;
        if constexpr (WithColumns) {
          const ConfigurationJacobian<double, kDof> d = Kind::configuration_jacobian(arm_.configuration_map(k), joints);
          for (int r = 0; r < 4; ++r)
            for (int m = 0; m < kDof; ++m) slopes[r][m][l] = d(r, m);
        }
      }
      c = {L::load(lanes[0]), L::load(lanes[1]), L::load(lanes[2]), L::load(lanes[3])};
      if constexpr (WithColumns) {
        for (int r = 0; r < 4; ++r)
          for (int m = 0; m < kDof; ++m) dc->d[r][m] = L::load(slopes[r][m]);
      }
    }
    double local[W];
    for (int l = 0; l < W; ++l) local[l] = std::min(1.0, std::max(0.0, xi_lanes_[l] - double(k)));
    xi_k = L::load(local);
  }

  // Section k's joint offset, on the lanes whose xi passes its tip (or stops there, after_offset).
  void apply_offset(int k, Local& S) const noexcept {
    const JointOffset<double>& offset = arm_.prepared_offset(k);
    if (offset.is_identity()) return;
    const double tip = double(k + 1);
    bool applies[W], any = false, all = true;
    for (int l = 0; l < W; ++l) {
      applies[l] = xi_lanes_[l] > tip || (xi_lanes_[l] == tip && frame_ == JointFrame::after_offset);
      any = any || applies[l];
      all = all && applies[l];
    }
    if (all) {
      offset.right_multiply(S);
      return;
    }
    if (!any) return;
    Local folded = S;
    offset.right_multiply(folded);
    for (int i = 0; i < 9; ++i) S.r[i] = simd::select(applies, folded.r[i], S.r[i]);
    for (int i = 0; i < 3; ++i) S.p[i] = simd::select(applies, folded.p[i], S.p[i]);
  }

  static Local from_partials(const Partials& de, int m) noexcept {
    L e[9];
    for (int i = 0; i < 9; ++i) e[i] = de.d[i][m];
    return from_elements(e);
  }

  template <class T, int Count>
  using PerArm = std::conditional_t<Count == Eigen::Dynamic, std::vector<T>, std::array<T, (Count > 0 ? Count : 1)>>;

  const Arm& arm_;
  const BatchArray<const double>& Q_;
  const BatchXi& xi_;
  JointFrame frame_;
  PerArm<L, Arm::kJoints> q_{};                                           // the block's joints, lane per row
  PerArm<ConfigurationJacobian<double, kDof>, Arm::kSections> slopes_{};  // linear maps: dconfiguration/dq
  double xi_lanes_[W] = {};
  int point_section_[W] = {};  // the section each lane's point lies on (core/xi.hpp)
  bool valid_[W] = {};
};

}  // namespace modalkin::detail
