// Section models: the exact closed form against the paper's CP model, its behaviour at and near the
// straight pose, orthonormal rotations, and the curve parameters of Figure 15.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace mk = modalkin;
using mk::test::random_section_q;

namespace {

template <class Model, class Scalar>
mk::ElementVector<Scalar> elements(const Scalar* q3, Scalar xi = Scalar(1)) {
  mk::ElementVector<Scalar> e;
  mk::evaluate_extensor_section<Model>(mk::paper::prototype_section<Scalar>(), mk::Vector3<Scalar>(q3[0], q3[1], q3[2]),
                                       xi, e);
  return e;
}

template <class Model, class Scalar>
mk::ElementVector<Scalar> elements(const mk::Vector3<Scalar>& q, Scalar xi = Scalar(1)) {
  mk::ElementVector<Scalar> e;
  mk::evaluate_extensor_section<Model>(mk::paper::prototype_section<Scalar>(), q, xi, e);
  return e;
}

// Modal<11>'s worst rotation defect max |R^T R - I| over the prototype's actuator box, measured.
constexpr double kModal11RotationDefect = 4.618e-3;

template <class Scalar>
class SectionModelsTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(SectionModelsTyped, Scalars);

// R^T R = I and det R = 1 for random q in limits, for the models that are exact (the modal model of
// order 11 is a truncation: its rotation is orthonormal only to its truncation error, bounded too).
TYPED_TEST(SectionModelsTyped, RotationsAreOrthonormalWithUnitDeterminant) {
  using Scalar = TypeParam;
  std::mt19937_64 rng(7);
  const Scalar tol = mk::test::Tolerance<Scalar>::tight;
  double worst11 = 0;
  for (int n = 0; n < 2000; ++n) {
    const mk::Vector3<Scalar> q = random_section_q<Scalar>(rng);
    const mk::test::Uniform uxi(0.0, 1.0);
    const Scalar xi = Scalar(uxi(rng));
    for (const auto& R : {mk::rotation_from_elements(elements<mk::Exact>(q, xi)),
                          mk::rotation_from_elements(elements<mk::ModalFull>(q, xi))}) {
      EXPECT_LT(((R.transpose() * R) - mk::Matrix3<Scalar>::Identity()).cwiseAbs().maxCoeff(), 4 * tol);
      EXPECT_NEAR(R.determinant(), Scalar(1), 4 * tol);
    }
    if (mk::test::bend_measure(q) > 1e-3) {
      const auto R = mk::rotation_from_elements(elements<mk::CurveParametric>(q, xi));
      EXPECT_LT(((R.transpose() * R) - mk::Matrix3<Scalar>::Identity()).cwiseAbs().maxCoeff(), 4 * tol);
      EXPECT_NEAR(R.determinant(), Scalar(1), 4 * tol);
    }
    const auto R11 = mk::rotation_from_elements(elements<mk::Modal<11>>(q, xi));
    worst11 =
        std::max(worst11, double(((R11.transpose() * R11) - mk::Matrix3<Scalar>::Identity()).cwiseAbs().maxCoeff()));
  }
  // Modal<11>'s truncation: never more than the worst over the actuator box at the tip (the grid
  // includes the corner of largest bend), which is pinned to its measured figure.
  const double box = mk::section_accuracy<mk::Modal<11>>(mk::paper::prototype_section<double>(), 21).rotation_defect;
  std::printf("Modal<11> max |R^T R - I|: %.4g over 2000 random points, %.4g over the box\n", worst11, box);
  EXPECT_NEAR(box, kModal11RotationDefect, 0.01 * kModal11RotationDefect);
  EXPECT_LE(worst11, box * (1 + 1e-3) + 4 * double(tol));
}

TEST(SectionModels, ExactAgreesWithCurveParametricAwayFromStraightPose) {
  std::mt19937_64 rng(11);
  double worst = 0;
  int compared = 0;
  for (int n = 0; n < 20000; ++n) {
    const mk::Vector3<double> q = random_section_q<double>(rng);
    if (mk::test::bend_measure(q) < 1e-3) continue;  // the CP model loses digits as u -> 0
    ++compared;
    const mk::test::Uniform uxi(0.0, 1.0);
    const double xi = uxi(rng);
    worst = std::max(worst, (elements<mk::Exact>(q, xi) - elements<mk::CurveParametric>(q, xi)).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(compared, 19000);
  EXPECT_LT(worst, 1e-12);
}

// Where u of eq. (2) is exactly 0 the CP position is inf * 0. Lengths with few binary digits (0, and
// 1/32 m) make every product and sum in u exact, so it is 0 on any IEEE machine, contracted or not;
// at other equal lengths rounding may leave u ~ 1e-18 and the position finite but only to ~1e-9 m.
TEST(SectionModels, CurveParametricIsNaNAtTheStraightPoseAsThePaperSays) {
  for (double l : {0.0, 0.03125}) {
    const double q[3] = {l, l, l};
    const auto e = elements<mk::CurveParametric>(q);
    EXPECT_TRUE(std::isnan(e[mk::kPx]) && std::isnan(e[mk::kPy]) && std::isnan(e[mk::kPz])) << "l = " << l;
    EXPECT_TRUE(elements<mk::Exact>(q).allFinite());
  }
}

// Straight pose, then 1e-12, 1e-9, 1e-6 away from it in several directions, and all actuators at
// l_max: the exact model is finite, matches the independent full-precision MSF to 1e-13, and is
// continuous (its change from the straight pose is bounded by the local slope times the distance).
TEST(SectionModels, ExactIsFiniteAndContinuousThroughTheStraightPose) {
  const double base_l[] = {0.0, 0.03, 0.06};
  const mk::Vector3<double> directions[] = {{1, 0, 0}, {0, -1, 1}, {-1, 2, 0.5}, {0.3, 0.3, -0.6}};
  for (double l : base_l) {
    const mk::Vector3<double> q0(l, l, l);
    const auto e0 = elements<mk::Exact>(q0);
    mk::ElementPartials<double> de0;
    mk::ElementVector<double> unused;
    mk::evaluate_extensor_section<mk::Exact>(mk::paper::prototype_section<double>(), q0, 1.0, unused, &de0);
    for (const auto& d : directions) {
      for (double h : {0.0, 1e-12, 1e-9, 1e-6}) {
        const mk::Vector3<double> q = q0 + h * d.normalized();
        const auto e = elements<mk::Exact>(q);
        ASSERT_TRUE(e.allFinite());
        EXPECT_LT((e - elements<mk::ModalFull>(q)).cwiseAbs().maxCoeff(), 1e-13) << "l = " << l << " h = " << h;
        // first-order prediction from the straight pose, error O(h^2) with a generous constant
        const mk::ElementVector<double> predicted = e0 + de0 * (h * d.normalized());
        EXPECT_LT((e - predicted).cwiseAbs().maxCoeff(), 1e-14 + 1e5 * h * h) << "l = " << l << " h = " << h;
      }
    }
  }
}

// Figure 15, section 2: q = [0, 0.036, 0] gives phi = 110 deg and lambda = 84.4 mm by eq. (2).
TEST(SectionModels, CurveParametersOfFigure15Section2) {
  const auto c =
      mk::CurveParametric::curve_parameters(mk::paper::prototype_section<double>(), mk::Vector3<double>(0, 0.036, 0));
  EXPECT_NEAR(c[0], 0.084375, 1e-9);                // lambda, m
  EXPECT_NEAR(c[1] * 180 / EIGEN_PI, 110.0, 0.05);  // phi, deg
}

// Straight poses: R = I and p = (0, 0, xi (L0 + l)) in every exact model; the CP model only bends.
TEST(SectionModels, StraightSectionIsAPureExtension) {
  for (double l : {0.0, 0.02, 0.06}) {
    for (double xi : {0.0, 0.5, 1.0}) {
      const auto e = elements<mk::Exact>(mk::Vector3<double>(l, l, l), xi);
      mk::ElementVector<double> expected;
      expected << 1, 0, 0, 1, 0, 1, 0, 0, xi * (0.15 + l);
      EXPECT_LT((e - expected).cwiseAbs().maxCoeff(), 1e-15);
    }
  }
}

}  // namespace
