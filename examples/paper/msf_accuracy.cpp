// Figures 10 and 11: the worst normalised element error (%Err_max, Table 1's procedure) of every
// generated order against the exact model, for maximum bending angles from 30 to 360 degrees.
#include <string>
#include <utility>

#include "example_support.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;

template <int... Orders>
void row(std::FILE* f, const mk::SectionParameters<double>& s, double phi_deg, int grid,
         std::integer_sequence<int, Orders...>) {
  ((std::fprintf(f, "%.1f,%d,%.6e\n", phi_deg, Orders + 1, mk::max_element_error<mk::Modal<Orders + 1>>(s, grid))),
   ...);
  std::fprintf(f, "%.1f,%d,%.6e\n", phi_deg, mk::generated::msf_full_precision_order,
               mk::max_element_error<mk::ModalFull>(s, grid));
}

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  const int grid = args.short_run ? 7 : 13;
  example::Csv csv(args.out / "msf_accuracy.csv", "phi_max_deg,order,max_error_percent");
  const int angles = args.short_run ? 6 : 23;
  for (int a = 0; a < angles; ++a) {
    const double phi_deg = 30.0 + (360.0 - 30.0) * a / (angles - 1);
    auto s = mk::paper::prototype_section<double>();
    s.radius = 2.0 * 0.06 / (3.0 * phi_deg * EIGEN_PI / 180.0);  // phi_max = 2 u_max / (3 r)
    row(csv.get(), s, phi_deg, grid, std::make_integer_sequence<int, mk::generated::msf_highest_paper_order>{});
  }
  const double at184 = mk::max_element_error<mk::Modal<11>>(mk::paper::prototype_section<double>(), 31);
  return example::verdict("msf_accuracy", at184 < 0.5,
                          "order 11 at the prototype's 184 deg: " + example::sci(at184) + " % worst element");
}
