// Figure 4: the reachable tip positions of one section and of the three-section arm, sampled over the
// actuator limits (seeded), with the exact model.
#include <random>
#include <string>

#include "example_support.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  const auto section = mk::paper::prototype_arm<double, mk::Exact, 1>();
  const auto arm = mk::paper::prototype_arm<double, mk::Exact>();
  const int n = args.short_run ? 2000 : 20000;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 0.06);
  example::Csv csv(args.out / "workspace.csv", "arm,x,y,z");
  bool ok = true;
  double reach1 = 0, reach3 = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d q1(u(rng), u(rng), u(rng));
    const Eigen::Vector3d p1 = mk::tip_pose(section, q1).translation();
    Eigen::Matrix<double, 9, 1> q;
    for (int j = 0; j < 9; ++j) q[j] = u(rng);
    const Eigen::Vector3d p3 = mk::tip_pose(arm, q).translation();
    ok = ok && p1.allFinite() && p3.allFinite();
    reach1 = std::max(reach1, p1.norm());
    reach3 = std::max(reach3, p3.norm());
    std::fprintf(csv.get(), "1,%.5f,%.5f,%.5f\n3,%.5f,%.5f,%.5f\n", p1.x(), p1.y(), p1.z(), p3.x(), p3.y(), p3.z());
  }
  ok = ok && reach1 <= 0.21 + 1e-12 && reach3 <= 0.63 + 1e-12;
  return example::verdict("workspace", ok,
                          std::to_string(n) + " samples each; farthest tip " + std::to_string(reach1) +
                              " m (one section), " + std::to_string(reach3) + " m (three)");
}
