#pragma once
// Gauss-Legendre quadrature on xi in [0, 1], and how many nodes each model's integrals need to be
// exact (docs/dynamics.md, "Integrals along xi, exactly"): Modal<N>'s integrands are polynomials of
// degree <= 2N + 2 in xi, which N + 2 nodes integrate exactly; the exact and curve-parametric models'
// are entire functions, for which kEntireModelNodes keeps the error below 1e-14 of the integrals'
// scale over the feasible set (measured: tests/test_dynamics.cpp, Dynamics.QuadratureIsExact).

#include <cmath>
#include <type_traits>
#include <vector>

namespace modalkin {

inline constexpr int kEntireModelNodes = 16;

namespace detail {
template <class Model, class = void>
struct PolynomialOrder {
  static constexpr int value = -1;  // not a polynomial model
};
template <class Model>
struct PolynomialOrder<Model, std::void_t<decltype(Model::order)>> {
  static constexpr int value = Model::order;
};
}  // namespace detail

template <class Model>
constexpr int quadrature_nodes() {
  constexpr int order = detail::PolynomialOrder<Model>::value;
  return order >= 0 ? order + 2 : kEntireModelNodes;
}

// n nodes and weights on [0, 1] (weights sum to 1), by Newton's method on the Legendre polynomial
// P_n from the Chebyshev guesses: converged to rounding in a few iterations for any n used here.
struct GaussLegendre {
  std::vector<double> nodes;
  std::vector<double> weights;

  explicit GaussLegendre(int n) : nodes(static_cast<std::size_t>(n)), weights(static_cast<std::size_t>(n)) {
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < n; ++i) {
      double x = std::cos(pi * (i + 0.75) / (n + 0.5));
      double dp = 1;
      for (int iteration = 0; iteration < 100; ++iteration) {
        double p0 = 1, p1 = x;  // P_0, P_1, recurrence up to P_n
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        const double pn = n == 0 ? 1 : p1, pn_1 = n == 1 ? 1 : p0;
        dp = n * (x * pn - pn_1) / (x * x - 1);
        const double step = pn / dp;
        x -= step;
        if (std::abs(step) < 1e-16) break;
      }
      nodes[static_cast<std::size_t>(n - 1 - i)] = 0.5 * (x + 1);                    // ascending in xi
      weights[static_cast<std::size_t>(n - 1 - i)] = 1.0 / ((1 - x * x) * dp * dp);  // 2 / (...) on [-1, 1], halved
    }
  }
};

}  // namespace modalkin
