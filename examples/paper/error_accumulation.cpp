// Table 3 and section 4.2's error accumulation: the normalised maximum percentage errors of the twelve
// tip HTM elements of the three-section prototype (Theta_3 and Psi_3 at xi = 3, eq. 22), for the
// paper's "order 11" (PaperOrder11: rotation degree <= 10, position <= 9, as it reproduces Table 1) and
// for our uniform Modal<11>, and the maximum tip position error for orders 5-15 and the full order,
// for one section and for three (the paper: 0.0043 m for its order 11 on three sections).
//
// Each maximum is over the whole actuator box (9 dimensions for the arm) by analysis::maximize_over_box:
// a grid of 5 points per axis (1 953 125 points, corners included), then BOBYQA from the 16 best
// mutually non-adjacent grid points of each objective. The element ranges that normalise the errors
// (Table 1, footnote b) are maximised and minimised the same way on the exact model. A seeded random
// sample of 200 000 points checks the search: no sample may beat it.
//
// Writes table3.csv (element, paper, ours, uniform, where) and tip_error_vs_order.csv.
#include <array>
#include <random>
#include <string>

#include "example_support.hpp"
#include "modalkin/analysis/box_maximum.hpp"
#include "modalkin/paper/order11.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;
namespace an = modalkin::analysis;

namespace {

constexpr const char* kElementNames[12] = {"T11", "T12", "T13", "T21", "T22", "T23",
                                           "T31", "T32", "T33", "Px",  "Py",  "Pz"};
// Table 3 as printed: Theta_3 row by row, then Psi_3.
constexpr std::array<double, 12> kPaperTable3 = {0.88, 0.81, 1.02, 0.76, 0.76, 1.07,
                                                 0.82, 1.06, 0.43, 0.28, 0.31, 0.31};

template <class Model, int Sections>
std::array<double, 12> tip_elements(const mk::Arm<double, Sections, Model>& arm, const Eigen::VectorXd& x) {
  const auto T = mk::tip_pose(arm, typename mk::Arm<double, Sections, Model>::Joints(x));
  std::array<double, 12> e{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e[static_cast<std::size_t>(3 * i + j)] = T.linear()(i, j);
  for (int i = 0; i < 3; ++i) e[static_cast<std::size_t>(9 + i)] = T.translation()[i];
  return e;
}

struct ElementErrors {
  std::array<double, 12> percent{};
  std::array<Eigen::VectorXd, 12> where;
  double tip_error = 0;
  Eigen::VectorXd tip_where;
};

// Objectives 0-11: model - exact, 12-23: exact - model, 24: |p_model - p_exact|.
template <class Model, int Sections>
ElementErrors element_errors(const std::array<double, 12>& range, const an::BoxSearchOptions& options, bool elements) {
  const auto arm = mk::paper::prototype_arm<double, Model, Sections>();
  const auto exact = mk::paper::prototype_arm<double, mk::Exact, Sections>();
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(3 * Sections, 0.0),
                        upper = Eigen::VectorXd::Constant(3 * Sections, 0.06);
  const int count = elements ? 25 : 1;
  const auto found = an::maximize_over_box(
      [&](const Eigen::VectorXd& x, Eigen::VectorXd& v) {
        const auto m = tip_elements(arm, x), e = tip_elements(exact, x);
        const double tip = std::sqrt((m[9] - e[9]) * (m[9] - e[9]) + (m[10] - e[10]) * (m[10] - e[10]) +
                                     (m[11] - e[11]) * (m[11] - e[11]));
        if (!elements) {
          v[0] = tip;
          return;
        }
        for (int i = 0; i < 12; ++i) {
          v[i] = m[static_cast<std::size_t>(i)] - e[static_cast<std::size_t>(i)];
          v[12 + i] = -v[i];
        }
        v[24] = tip;
      },
      count, lower, upper, options);
  ElementErrors out;
  out.tip_error = found[static_cast<std::size_t>(count - 1)].value;
  out.tip_where = found[static_cast<std::size_t>(count - 1)].x;
  if (elements) {
    for (std::size_t i = 0; i < 12; ++i) {
      const bool plus = found[i].value >= found[12 + i].value;
      out.percent[i] = 100.0 * std::max(found[i].value, found[12 + i].value) / range[i];
      out.where[i] = plus ? found[i].x : found[12 + i].x;
    }
  }
  return out;
}

// Range (max - min) of each tip element of the exact arm over the box.
std::array<double, 12> element_ranges(const an::BoxSearchOptions& options) {
  const auto exact = mk::paper::prototype_arm<double, mk::Exact>();
  const auto found = an::maximize_over_box(
      [&](const Eigen::VectorXd& x, Eigen::VectorXd& v) {
        const auto e = tip_elements(exact, x);
        for (int i = 0; i < 12; ++i) {
          v[i] = e[static_cast<std::size_t>(i)];
          v[12 + i] = -e[static_cast<std::size_t>(i)];
        }
      },
      24, Eigen::VectorXd::Zero(9), Eigen::VectorXd::Constant(9, 0.06), options);
  std::array<double, 12> range{};
  for (std::size_t i = 0; i < 12; ++i) range[i] = found[i].value + found[12 + i].value;
  return range;
}

// The largest tip error a seeded random sample finds: the global search must not be beaten by it.
template <class Model>
double sampled_tip_error(int samples) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  const auto exact = mk::paper::prototype_arm<double, mk::Exact>();
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> u(0.0, 0.06);
  double worst = 0;
  for (int s = 0; s < samples; ++s) {
    typename mk::Arm<double, 3, Model>::Joints q;
    for (int j = 0; j < 9; ++j) q[j] = u(rng);
    worst = std::max(worst, (mk::tip_pose(arm, q).translation() - mk::tip_pose(exact, q).translation()).norm());
  }
  return worst;
}

std::string joints(const Eigen::VectorXd& x) {
  std::string s;
  for (int i = 0; i < x.size(); ++i) {
    char text[16];
    std::snprintf(text, sizeof text, "%s%.4f", i ? " " : "", x[i]);
    s += text;
  }
  return s;
}

template <class Model>
void tip_error_row(example::Csv& csv, const char* name, int order, const an::BoxSearchOptions& arm_search,
                   const an::BoxSearchOptions& section_search, double& three) {
  const auto one = element_errors<Model, 1>({}, section_search, false);
  const auto arm = element_errors<Model, 3>({}, arm_search, false);
  three = arm.tip_error;
  std::fprintf(csv.get(), "%s,%d,%.6e,%.6e,%s\n", name, order, one.tip_error, arm.tip_error,
               joints(arm.tip_where).c_str());
}

template <int... Orders>
void tip_errors_by_order(example::Csv& csv, const an::BoxSearchOptions& a, const an::BoxSearchOptions& s,
                         std::integer_sequence<int, Orders...>, std::array<double, sizeof...(Orders)>& three) {
  std::size_t i = 0;
  ((tip_error_row<mk::Modal<Orders + 5>>(csv, "msf", Orders + 5, a, s, three[i++])), ...);
}

}  // namespace

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  an::BoxSearchOptions arm_search, section_search;
  arm_search.points_per_axis = args.short_run ? 3 : 5;
  arm_search.refine = args.short_run ? 4 : 16;
  section_search.points_per_axis = 31;  // one section: a dense 3-D grid is cheap
  section_search.refine = 8;

  const auto range = element_ranges(arm_search);
  const auto paper11 = element_errors<mk::paper::PaperOrder11, 3>(range, arm_search, true);
  const auto uniform11 = element_errors<mk::Modal<11>, 3>(range, arm_search, true);
  example::Csv table(args.out / "table3.csv", "element,paper,paper_order_11,modal_11,range,q_at_max_paper_order_11");
  for (std::size_t i = 0; i < 12; ++i) {
    std::fprintf(table.get(), "%s,%.2f,%.3f,%.3f,%.4f,%s\n", kElementNames[i], kPaperTable3[i], paper11.percent[i],
                 uniform11.percent[i], range[i], joints(paper11.where[i]).c_str());
  }
  std::fprintf(table.get(), "tip_error_m,0.0043,%.9e,%.9e,,%s\n", paper11.tip_error, uniform11.tip_error,
               joints(paper11.tip_where).c_str());

  example::Csv by_order(args.out / "tip_error_vs_order.csv",
                        "model,order,one_section_m,three_sections_m,q_at_max_three");
  std::array<double, 11> three{};
  tip_errors_by_order(by_order, arm_search, section_search, std::make_integer_sequence<int, 11>{}, three);
  double full_three = 0, paper_three = 0;
  tip_error_row<mk::ModalFull>(by_order, "msf", mk::generated::msf_full_precision_order, arm_search, section_search,
                               full_three);
  tip_error_row<mk::paper::PaperOrder11>(by_order, "paper_order_11", 11, arm_search, section_search, paper_three);

  // Checks: the search is not beaten by random samples; errors fall with the order at these bends;
  // the full order is exact to rounding.
  const int samples = args.short_run ? 20000 : 200000;
  const double sampled = sampled_tip_error<mk::paper::PaperOrder11>(samples);
  bool monotone = true;
  for (std::size_t i = 1; i < three.size(); ++i) monotone = monotone && three[i] <= three[i - 1] * 1.0001;
  const bool ok = sampled <= paper_three * (1 + 1e-9) && monotone && full_three < 1e-12 && paper11.tip_error > 0;
  return example::verdict("error_accumulation", ok,
                          "tip error, paper's order 11 on three sections: " + example::sci(paper11.tip_error) +
                              " m (paper 0.0043 m), " + "Modal<11> " + example::sci(uniform11.tip_error) +
                              " m; best of " + std::to_string(samples) + " random samples " + example::sci(sampled) +
                              " m; full order " + example::sci(full_three) + " m");
}
