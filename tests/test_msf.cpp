// The generated mode shape functions: Table 1 reproduced, error against order (Figures 10 and 11),
// singularity-free at every order, and the full-precision order against the exact model.
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace mk = modalkin;

namespace {

constexpr const char* kNames[9] = {"R11", "R12", "R13", "R22", "R23", "R33", "px", "py", "pz"};

void print_table(const char* title, const std::array<double, 9>& ours, const std::array<double, 9>* paper) {
  // Laid out as the paper's 3 x 4 table: [R | p] rows; R21, R31, R32 repeat R12, R13, R23.
  const int layout[3][4] = {{0, 1, 2, 6}, {1, 3, 4, 7}, {2, 4, 5, 8}};
  std::printf("%s\n", title);
  for (const auto& row : layout) {
    for (int e : row) {
      if (paper != nullptr) {
        std::printf("  %-4s %.3f (paper %.3f)", kNames[e], ours[e], (*paper)[e]);
      } else {
        std::printf("  %-4s %.3f", kNames[e], ours[e]);
      }
    }
    std::printf("\n");
  }
}

// Table 1: %Err_max of the prototype section (phi_max ~ 184 deg), grid over [0, 0.06]^3, xi = 1,
// normalised by each element's range (footnote b). The paper's "order 11" is reproduced to its printed
// digits when the rotation elements keep total degree <= 10 and the position elements degree <= 9
// (docs/mathematics.md): under our uniform rule those are Modal<10> and Modal<9>.
TEST(Msf, ReproducesTable1) {
  const std::array<double, 9> paper = {0.114, 0.050, 0.423, 0.088, 0.366, 0.114, 0.092, 0.081, 0.235};
  const auto section = mk::paper::prototype_section<double>();
  const auto rotation = mk::element_errors<mk::Modal<10>>(section);
  const auto position = mk::element_errors<mk::Modal<9>>(section);
  std::array<double, 9> ours{};
  for (int e = 0; e < 9; ++e) ours[e] = e < 6 ? rotation[e] : position[e];
  print_table("Table 1, paper's order 11 = our Modal<10> (R) and Modal<9> (p):", ours, &paper);
  for (int e = 0; e < 9; ++e) EXPECT_NEAR(ours[e], paper[e], 0.002) << kNames[e];
  // Our uniform order 11: every element at total degree <= 11; smaller errors than the paper's.
  const auto uniform = mk::element_errors<mk::Modal<11>>(section);
  print_table("Uniform order 11 (Modal<11>):", uniform, nullptr);
  for (int e = 0; e < 9; ++e) EXPECT_LE(uniform[e], ours[e] + 1e-12) << kNames[e];
  EXPECT_NEAR(uniform[mk::kR13], 0.028, 0.001);
  EXPECT_NEAR(uniform[mk::kPx], 0.008, 0.001);
}

// Largest tip position error of one section under the paper's convention (paper: 0.62 mm).
TEST(Msf, SingleSectionTipErrorUnderThePapersConvention) {
  const auto section = mk::paper::prototype_section<double>();
  double worst = 0;
  for (int i = 0; i <= 30; ++i)
    for (int j = 0; j <= 30; ++j)
      for (int k = 0; k <= 30; ++k) {
        const mk::Vector3<double> q(0.002 * i, 0.002 * j, 0.002 * k);
        mk::ElementVector<double> exact, modal;
        mk::evaluate_extensor_section<mk::Exact>(section, q, 1.0, exact);
        mk::evaluate_extensor_section<mk::Modal<9>>(section, q, 1.0, modal);
        worst = std::max(worst, (mk::translation_from_elements(exact) - mk::translation_from_elements(modal)).norm());
      }
  std::printf("single-section tip error, paper's order 11 convention: %.3f mm (paper 0.62 mm)\n", worst * 1e3);
  EXPECT_NEAR(worst * 1e3, 0.56, 0.02);
}

template <int... Orders>
std::array<double, sizeof...(Orders)> errors_by_order(const mk::SectionParameters<double>& s, int grid,
                                                      std::integer_sequence<int, Orders...>) {
  return {mk::max_element_error<mk::Modal<Orders + 1>>(s, grid)...};
}

// Figures 10 and 11: worst element error against order for several phi_max. Up to the prototype's
// 184 deg the error never grows with the order. Beyond it the first terms of the series grow
// (t^2 > (2j+2)(2j+3) for xi*phi = t), so the error rises over the first floor(phi_max) - 1 orders and
// falls from there on. The full-precision order's truncation error is bounded below 1e-15 by the
// generator; what is measured here in double is the rounding of both evaluations, a few ulps.
TEST(Msf, ErrorAgainstOrderFigures10And11) {
  std::printf("phi_max  order: worst %%Err_max over the nine elements\n");
  for (double phi_deg : {45.0, 90.0, 184.0, 270.0, 360.0}) {
    auto s = mk::paper::prototype_section<double>();
    s.radius = 2.0 * 0.06 / (3.0 * phi_deg * EIGEN_PI / 180.0);  // phi_max = 2 u_max / (3 r), u_max = 0.06
    const auto err = errors_by_order(s, 13, std::make_integer_sequence<int, 15>{});
    const double full = mk::max_element_error<mk::ModalFull>(s, 13);
    std::printf("%5.0f deg:", phi_deg);
    for (double e : err) std::printf(" %.1e", e);
    std::printf(" | order %d: %.1e\n", mk::generated::msf_full_precision_order, full);
    const double phi = phi_deg * EIGEN_PI / 180.0;
    const std::size_t first = phi <= 3.3 ? 1 : static_cast<std::size_t>(std::floor(phi)) - 1;
    for (std::size_t n = first; n < err.size(); ++n) {
      EXPECT_LE(err[n], err[n - 1] * (1 + 1e-9)) << phi_deg << " deg, order " << n + 1;
    }
    EXPECT_LE(full, err.back());
    // Rounding, not truncation: double evaluation of an alternating series loses about
    // eps * sum |c_j| w^j = eps * sinh(t) / t, 43 eps at t = 2 pi; up to 184 deg 2e-15 of the range
    // (the exact model rounds too: this is the difference of two double evaluations).
    EXPECT_LT(full, phi_deg <= 184.0 ? 2e-13 : 2e-12);  // percent
  }
}

// Polynomials have no singular points: every order is finite at and next to the straight pose.
template <class Model>
bool finite_near_straight() {
  const auto section = mk::paper::prototype_section<double>();
  for (double l : {0.0, 0.03, 0.06})
    for (double h : {0.0, 1e-12, 1e-9, 1e-6}) {
      const mk::Vector3<double> q(l + h, l, l - h / 2);
      mk::ElementVector<double> e;
      mk::ElementPartials<double> de;
      mk::evaluate_extensor_section<Model>(section, q, 1.0, e, &de);
      if (!e.allFinite() || !de.allFinite()) return false;
    }
  return true;
}

template <int... Orders>
void expect_finite_near_straight(std::integer_sequence<int, Orders...>) {
  const bool finite[] = {finite_near_straight<mk::Modal<Orders + 1>>()...};
  for (std::size_t n = 0; n < sizeof...(Orders); ++n) EXPECT_TRUE(finite[n]) << "order " << n + 1;
  EXPECT_TRUE(finite_near_straight<mk::ModalFull>());
}

TEST(Msf, EveryOrderIsFiniteAtAndNearTheStraightPose) {
  expect_finite_near_straight(std::make_integer_sequence<int, 15>{});
}

TEST(Msf, FullPrecisionOrderMatchesExactEverywhereInThePrototypeLimits) {
  const auto section = mk::paper::prototype_section<double>();
  std::mt19937_64 rng(17);
  double worst = 0, worst_partial = 0;
  for (int n = 0; n < 200000; ++n) {
    const auto q = mk::test::random_section_q<double>(rng);
    const mk::test::Uniform uxi(0.0, 1.0);
    const double xi = n % 4 == 0 ? 1.0 : uxi(rng);
    mk::ElementVector<double> exact, modal;
    mk::ElementPartials<double> dexact, dmodal;
    mk::evaluate_extensor_section<mk::Exact>(section, q, xi, exact, &dexact);
    mk::evaluate_extensor_section<mk::ModalFull>(section, q, xi, modal, &dmodal);
    worst = std::max(worst, (exact - modal).cwiseAbs().maxCoeff());
    worst_partial = std::max(worst_partial, (dexact - dmodal).cwiseAbs().maxCoeff() / dexact.cwiseAbs().maxCoeff());
  }
  std::printf("full-precision order %d vs exact: max |difference| %.2e, partials (relative) %.2e\n",
              mk::generated::msf_full_precision_order, worst, worst_partial);
  EXPECT_LT(worst, 1e-13);
  EXPECT_LT(worst_partial, 1e-13);
}

// max_element_error<Modal<order>>(s, grid) for an order chosen at run time (1..15 or the full order).
template <int... Orders>
double element_error_of_order(int order, const mk::SectionParametersd& s, int grid,
                              std::integer_sequence<int, Orders...>) {
  double e = NAN;
  ((order == Orders + 1 ? (e = mk::max_element_error<mk::Modal<Orders + 1>>(s, grid), 0) : 0), ...);
  if (order == mk::generated::msf_full_precision_order) e = mk::max_element_error<mk::ModalFull>(s, grid);
  return e;
}
double element_error_of_order(int order, const mk::SectionParametersd& s) {
  return element_error_of_order(order, s, 21,
                                std::make_integer_sequence<int, mk::generated::msf_highest_paper_order>{});
}

// select_order's answer is the smallest that meets the target (order - 1 does not), pinned to the
// docs/kinds_and_models.md's figures ("Which model": 6 / 8, 10 / 13, 13 / 38, 38 / 38 for 1 % and 0.01 %), and eq. (8)
// pinned to docs/kinds_and_models.md's 14 for the prototype.
TEST(Msf, OrderSelection) {
  const auto section = mk::paper::prototype_section<double>();
  EXPECT_NEAR(mk::max_bending_angle(section) * 180 / EIGEN_PI, 183.35, 0.01);
  const int paper = mk::paper_order(mk::max_bending_angle(section), 1.0);
  std::printf("1 %% at phi_max = 184 deg: measured order %d, eq. (8) order %d (paper chose 11)\n",
              mk::select_order(section, 1.0), paper);
  EXPECT_EQ(paper, 14);
  EXPECT_LE(mk::max_element_error<mk::Modal<11>>(section), 1.0);  // the paper's choice meets 1 % too
  const struct {
    double l_max;
    int one_percent, hundredth;
  } rows[] = {{0.03, 6, 8}, {0.06, 10, 13}, {0.08, 13, 38}, {0.12, 38, 38}};
  for (const auto& row : rows) {
    const auto s = mk::SectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0.0, row.l_max);
    for (const auto& [percent, expected] : {std::pair{1.0, row.one_percent}, std::pair{0.01, row.hundredth}}) {
      const int order = mk::select_order(s, percent);
      EXPECT_EQ(order, expected) << "l_max " << row.l_max << ", " << percent << " %";
      EXPECT_LE(element_error_of_order(order, s), percent) << "order " << order << " misses the target";
      if (order <= mk::generated::msf_highest_paper_order && order > 1) {
        EXPECT_GT(element_error_of_order(order - 1, s), percent) << "order " << order - 1 << " meets it too";
      }
      if (order == mk::generated::msf_full_precision_order) {  // none of the orders 1..15 meets it
        EXPECT_GT(element_error_of_order(mk::generated::msf_highest_paper_order, s), percent);
      }
    }
  }
  EXPECT_EQ(mk::select_order(section, 1e-30), mk::generated::msf_full_precision_order);
}

// docs/kinds_and_models.md's accuracy table ("Which model"), each figure to the digits printed there: element error
// in percent and tip error of one section, worst over the actuator box (section_accuracy, grid 21).
TEST(Msf, ReadmeAccuracyTable) {
  struct Figure {
    double l_max;
    int order;
    double percent, tip;  // tip < 0: not printed
  };
  const Figure figures[] = {
      {0.03, 5, 2.2, 0.58e-3}, {0.03, 8, 0.009, 3.7e-6}, {0.03, 11, 6e-5, 10e-9},  {0.03, 15, 8.5e-9, -1},
      {0.06, 5, 62, 35e-3},    {0.06, 8, 4.4, 1.8e-3},   {0.06, 11, 0.11, 40e-6},  {0.06, 15, 3e-4, 87.5e-9},
      {0.08, 5, 307, -1},      {0.08, 8, 55, 24e-3},     {0.08, 11, 3.4, 1.25e-3}, {0.08, 15, 0.027, 8.6e-6},
      {0.12, 5, 2600, 1.9},    {0.12, 8, 1760, 0.86},    {0.12, 11, 399, 0.155},   {0.12, 15, 17, 5.5e-3},
  };
  // Half a unit of the figure's last printed digit (its significant digits, at most three).
  const auto half_unit = [](double v) {
    const double lead = std::floor(std::log10(std::abs(v)) + 1e-12);
    for (int digits = 0; digits < 3; ++digits) {
      const double unit = std::pow(10, lead - digits);
      if (std::abs(v / unit - std::round(v / unit)) < 1e-6) return 0.5 * unit * (1 + 1e-9);
    }
    return 0.5 * std::pow(10, lead - 2) * (1 + 1e-9);
  };
  for (const auto& f : figures) {
    const auto s = mk::SectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0.0, f.l_max);
    mk::SectionAccuracy a;
    switch (f.order) {
      case 5: a = mk::section_accuracy<mk::Modal<5>>(s, 21); break;
      case 8: a = mk::section_accuracy<mk::Modal<8>>(s, 21); break;
      case 11: a = mk::section_accuracy<mk::Modal<11>>(s, 21); break;
      default: a = mk::section_accuracy<mk::Modal<15>>(s, 21); break;
    }
    EXPECT_NEAR(a.element_error_percent, f.percent, half_unit(f.percent))
        << "l_max " << f.l_max << ", Modal<" << f.order << ">";
    if (f.tip > 0) {
      EXPECT_NEAR(a.tip_position_error, f.tip, half_unit(f.tip)) << "l_max " << f.l_max << ", Modal<" << f.order << ">";
    }
  }
  for (double l_max : {0.03, 0.06, 0.08, 0.12}) {  // ModalFull: rounding only (printed 1e-13 % and below)
    const auto s = mk::SectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0.0, l_max);
    EXPECT_LT(mk::section_accuracy<mk::ModalFull>(s, 21).element_error_percent, 1e-12);
  }
}

}  // namespace
