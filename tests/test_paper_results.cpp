// The paper's results that need a global search or a study (issue "the paper's results the report
// still lacks"): the box maximiser finds a planted maximum; Table 3 and section 4.2's tip error under
// the paper's order 11; Figure 19's reachability under eq. 22 and without offsets, every unreached
// point confirmed by an independent multistart.
#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "modalkin/analysis/box_maximum.hpp"
#include "modalkin/paper/order11.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"
#include "figure19_study.hpp"

namespace mk = modalkin;
namespace an = modalkin::analysis;

namespace {

// Two hills in [0, 1]^6: one of height 1 on the grid's centre, and the planted global maximum of
// height 1.5, off every grid point, one grid step wide (the other's tail there is below 1e-6). The grid
// ranks the first hill's centre first (1.0 against 0.86 for the planted hill's nearest cell): refining
// only the best grid point would miss the planted maximum.
TEST(BoxMaximum, FindsAPlantedMaximumOffTheGrid) {
  const Eigen::VectorXd broad = Eigen::VectorXd::Constant(6, 0.5);
  Eigen::VectorXd planted(6);
  planted << 0.131, 0.872, 0.377, 0.619, 0.058, 0.913;
  const auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& v) {
    v[0] = std::exp(-(x - broad).squaredNorm() / (2 * 0.15 * 0.15)) +
        1.5 * std::exp(-(x - planted).squaredNorm() / (2 * 0.25 * 0.25));
    v[1] = -(x - broad).squaredNorm();  // a second objective, maximised at the broad centre
  };
  an::BoxSearchOptions options;
  options.points_per_axis = 5;
  options.refine = 8;
  const auto found = an::maximize_over_box(f, 2, Eigen::VectorXd::Zero(6), Eigen::VectorXd::Ones(6), options);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_LT((found[0].x - planted).norm(), 1e-4) << found[0].x.transpose();
  Eigen::VectorXd v(2);
  f(planted, v);
  EXPECT_NEAR(found[0].value, v[0], 1e-9);
  EXPECT_NEAR(found[0].value, 1.5, 1e-6);
  EXPECT_LT(found[0].grid_value, found[0].value);  // refinement moved it
  EXPECT_LT(found[1].x.size() == 6 ? (found[1].x - broad).norm() : 1.0, 1e-6);
  // on a corner: a maximum at the bound is found exactly
  const auto corner = an::maximize_over_box([](const Eigen::VectorXd& x, Eigen::VectorXd& v) { v[0] = x.sum(); }, 1,
                                            Eigen::VectorXd::Zero(3), Eigen::VectorXd::Constant(3, 2.0));
  EXPECT_DOUBLE_EQ(corner[0].value, 6.0);
}

TEST(PaperResults, ModalMixedIsModal10RotationAndModal9Position) {
  const auto s = mk::paper::prototype_section<double>();
  const mk::Vector3<double> q(0.01, 0.05, 0.03);
  mk::ElementVector<double> mixed, r10, p9;
  mk::ElementPartials<double> dmixed, d10, d9;
  mk::evaluate_extensor_section<mk::paper::PaperOrder11>(s, q, 0.7, mixed, &dmixed);
  mk::evaluate_extensor_section<mk::Modal<10>>(s, q, 0.7, r10, &d10);
  mk::evaluate_extensor_section<mk::Modal<9>>(s, q, 0.7, p9, &d9);
  EXPECT_EQ(mixed.head<6>(), r10.head<6>());
  EXPECT_EQ(mixed.tail<3>(), p9.tail<3>());
  EXPECT_EQ(dmixed.topRows<6>(), d10.topRows<6>());
  EXPECT_EQ(dmixed.bottomRows<3>(), d9.bottomRows<3>());
}

// Section 4.2: the paper's order 11 gives 0.0043 m at the three-section tip; we find 4.05 mm, at
// q = (0 0.06 0.06 | 0 0.06 0 | 0.0495 0.0495 0.06) or a twin under the arm's 120-degree symmetry,
// and Table 3's T11, T22, T23 to the printed digits.
TEST(PaperResults, Table3TipErrorOfThePapersOrder11) {
  const auto arm = mk::paper::prototype_arm<double, mk::paper::PaperOrder11>();
  const auto exact = mk::paper::prototype_arm<double, mk::Exact>();
  an::BoxSearchOptions options;
  options.points_per_axis = 3;
  options.refine = 4;
  const auto found = an::maximize_over_box(
      [&](const Eigen::VectorXd& x, Eigen::VectorXd& v) {
        const mk::Arm<double, 3, mk::Exact>::Joints q(x);
        const auto Tm = mk::tip_pose(arm, q), Te = mk::tip_pose(exact, q);
        v[0] = (Tm.translation() - Te.translation()).norm();
        const Eigen::Matrix3d D = Tm.linear() - Te.linear();  // signed, both ways: smooth objectives
        v[1] = D(0, 0), v[2] = -D(0, 0), v[3] = D(1, 1), v[4] = -D(1, 1), v[5] = D(1, 2), v[6] = -D(1, 2);
      },
      7, Eigen::VectorXd::Zero(9), Eigen::VectorXd::Constant(9, 0.06), options);
  EXPECT_NEAR(found[0].value * 1e3, 4.045, 0.005);
  // rotation elements range over [-1, 1] on this box: normalised by 2
  const auto percent = [&](int k) {
    return 100 * std::max(found[static_cast<std::size_t>(k)].value, found[static_cast<std::size_t>(k) + 1].value) / 2;
  };
  EXPECT_NEAR(percent(1), 0.877, 0.005);  // paper 0.88
  EXPECT_NEAR(percent(3), 0.760, 0.005);  // paper 0.76
  EXPECT_NEAR(percent(5), 1.070, 0.005);  // paper 1.07
}

void expect_reachability(int reading_index, const std::array<int, 4>& expected_reached, int points) {
  const auto reading = mk::paper::frame_readings()[static_cast<std::size_t>(reading_index)];
  for (int line = 0; line < 4; ++line) {
    // No wall-time limit: the counts depend on the solver's restarts and evaluations alone.
    const auto r = mk::paper::track_figure19_line<mk::Modal<11>>(
        reading, line, points, 20, [](double, const auto&, const auto&) {}, INFINITY);
    EXPECT_EQ(r.reached + r.confirmed, r.points) << reading.name << " line " << char('a' + line);
    if (expected_reached[static_cast<std::size_t>(line)] >= 0) {
      EXPECT_EQ(r.reached, expected_reached[static_cast<std::size_t>(line)])
          << reading.name << " line " << char('a' + line);
    }
  }
}

// Eq. 22 (offsets pi/3, tip after the last): (a) and (c) unreachable along their whole length, (d)
// reachable throughout; (b) partly (-1: not pinned, counted in the report).
TEST(PaperResults, Figure19UnderEquation22) { expect_reachability(0, {0, -1, 0, 8}, 8); }

// No joint offsets (the authors' public multisection code): (a) reachable throughout, as the paper's
// 98 % for IK2 implies; (d) then is not.
TEST(PaperResults, Figure19WithoutJointOffsets) {
  ASSERT_EQ(mk::paper::frame_readings()[8].name, "offset 0");
  expect_reachability(8, {8, -1, -1, -1}, 8);
}

}  // namespace
