// Figure 18: the solve time of every point of the spiral (section 5.3), warm-started from the previous
// point and from a seeded random start at the first, measured one by one (median of 21 passes) and
// written as CSV: point, t, model, microseconds, iterations, converged.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"
#include "modalkin/paper/scenarios.hpp"

namespace mk = modalkin;

template <class Model>
void time_spiral(const char* name, std::FILE* out) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  const auto ts = mk::paper::samples(100);
  constexpr int kPasses = 21;
  std::vector<std::vector<double>> times(ts.size());
  std::vector<int> iterations(ts.size()), converged(ts.size());
  for (int pass = 0; pass < kPasses; ++pass) {
    std::mt19937_64 rng(18);
    std::uniform_real_distribution<double> u(0.0, 0.06);
    Eigen::Matrix<double, 9, 1> q;
    for (int j = 0; j < 9; ++j) q[j] = u(rng);
    for (std::size_t k = 0; k < ts.size(); ++k) {
      const Eigen::Vector3d target = mk::paper::spiral_point(ts[k]);
      const auto started = std::chrono::steady_clock::now();
      const auto r = mk::solve_position(arm, target, q);
      const auto stopped = std::chrono::steady_clock::now();
      times[k].push_back(std::chrono::duration<double, std::micro>(stopped - started).count());
      iterations[k] = r.iterations;
      converged[k] = r.ok() ? 1 : 0;
      q = r.q;
    }
  }
  for (std::size_t k = 0; k < ts.size(); ++k) {
    auto& v = times[k];
    std::nth_element(v.begin(), v.begin() + kPasses / 2, v.end());
    std::fprintf(out, "%zu,%.4f,%s,%.3f,%d,%d\n", k, ts[k], name, v[kPasses / 2], iterations[k], converged[k]);
  }
}

int main(int argc, char** argv) {
  std::FILE* out = argc > 1 ? std::fopen(argv[1], "w") : stdout;
  if (out == nullptr) {
    std::perror(argv[1]);
    return 1;
  }
  std::fprintf(out, "point,t,model,microseconds,iterations,converged\n");
  time_spiral<mk::Modal<11>>("msf11", out);
  time_spiral<mk::Exact>("exact", out);
  time_spiral<mk::CurveParametric>("cp", out);
  if (out != stdout) std::fclose(out);
  return 0;
}
