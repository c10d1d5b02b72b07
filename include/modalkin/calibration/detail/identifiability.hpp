#pragma once
// What the data determines of the parameters, from the Gauss-Newton normal matrix N = J^T W J. Its
// columns are scaled to unit diagonal first (D^-1 N D^-1, D = sqrt(diag N)), so that metres, radians
// and a parameter's own scale weigh alike; the scaled matrix's eigenvectors with eigenvalues below
// rank_tolerance^2 times the largest (singular values of the scaled J below rank_tolerance times its
// largest) are the directions the data cannot see. A step, a covariance and each parameter's standard
// error are taken on the rest (the pseudo-inverse): a parameter with a part in an unseen direction is
// not identifiable on its own and its standard error is infinite.

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "modalkin/calibration/calibration_result.hpp"

namespace modalkin::detail {

struct ParameterSpace {
  Eigen::VectorXd scale;    // D
  Eigen::MatrixXd vectors;  // eigenvectors of the scaled N, ascending eigenvalues
  Eigen::VectorXd values;   // their eigenvalues
  int first_seen = 0;       // eigenvalues [first_seen, n) are the seen directions
  int rank() const noexcept { return static_cast<int>(values.size()) - first_seen; }

  ParameterSpace(const Eigen::MatrixXd& normal, double rank_tolerance) {
    const Eigen::Index n = normal.rows();
    scale = normal.diagonal().cwiseMax(0.0).cwiseSqrt();
    for (Eigen::Index i = 0; i < n; ++i)
      if (!(scale[i] > 0)) scale[i] = 1.0;  // a parameter no residual moves: its column is 0
    const Eigen::MatrixXd scaled = scale.cwiseInverse().asDiagonal() * normal * scale.cwiseInverse().asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
    vectors = eigen.eigenvectors();
    values = eigen.eigenvalues();
    const double floor = n > 0 ? rank_tolerance * rank_tolerance * values[n - 1] : 0.0;
    while (first_seen < n && !(values[first_seen] > floor)) ++first_seen;
  }

  // The Levenberg-Marquardt step, -(N + mu D^2)^+ g on the seen directions.
  Eigen::VectorXd step(const Eigen::VectorXd& gradient, double mu) const {
    const Eigen::VectorXd g = scale.cwiseInverse().asDiagonal() * gradient;
    Eigen::VectorXd scaled_step = Eigen::VectorXd::Zero(g.size());
    for (Eigen::Index i = first_seen; i < values.size(); ++i)
      scaled_step -= vectors.col(i) * (vectors.col(i).dot(g) / (values[i] + mu));
    return scale.cwiseInverse().asDiagonal() * scaled_step;
  }

  // sigma2 N^+, with the rows and columns of parameters not identifiable set to infinity.
  Eigen::MatrixXd covariance(double sigma2, std::vector<bool>& identifiable) const {
    const Eigen::Index n = values.size();
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index i = first_seen; i < n; ++i) C += vectors.col(i) * vectors.col(i).transpose() / values[i];
    C = sigma2 * scale.cwiseInverse().asDiagonal() * C * scale.cwiseInverse().asDiagonal();
    identifiable.assign(static_cast<std::size_t>(n), true);
    for (Eigen::Index j = 0; j < n; ++j) {
      const double unseen = vectors.row(j).head(first_seen).squaredNorm();  // |P_unseen e_j|^2, of 1
      if (unseen > 1e-6) identifiable[static_cast<std::size_t>(j)] = false;
    }
    const double inf = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < n; ++j) {
      if (identifiable[static_cast<std::size_t>(j)]) continue;
      C.row(j).setConstant(inf);
      C.col(j).setConstant(inf);
    }
    return C;
  }

  // The unseen directions in the parameters' own units, named. The eigenvectors of a repeated
  // eigenvalue (two sections' own unseen combinations) are any basis of their space; reduced to row
  // echelon form, each direction has a pivot parameter the others lack, so that separate combinations
  // come out separately. Each is scaled to its pivot's coefficient 1, the other terms in parameter order,
  // and the directions are in their pivots' order.
  std::vector<UnidentifiableDirection> unseen(const std::vector<std::string>& names) const {
    Eigen::MatrixXd M = (scale.cwiseInverse().asDiagonal() * vectors.leftCols(first_seen)).transpose();
    std::vector<Eigen::Index> pivots;
    for (Eigen::Index r = 0; r < M.rows(); ++r) {
      // The first parameter (in ParameterGroup order) with at least half the largest coefficient.
      const double largest = M.row(r).cwiseAbs().maxCoeff();
      Eigen::Index pivot = 0;
      while (std::abs(M(r, pivot)) < 0.5 * largest) ++pivot;
      M.row(r) /= M(r, pivot);
      for (Eigen::Index o = 0; o < M.rows(); ++o)
        if (o != r) M.row(o) -= M(o, pivot) * M.row(r);
      pivots.push_back(pivot);
    }
    std::vector<UnidentifiableDirection> out;
    for (Eigen::Index r = 0; r < M.rows(); ++r) {
      UnidentifiableDirection d;
      d.terms.emplace_back(static_cast<int>(pivots[static_cast<std::size_t>(r)]), 1.0);
      for (Eigen::Index j = 0; j < M.cols(); ++j)
        if (j != pivots[static_cast<std::size_t>(r)] && std::abs(M(r, j)) > 1e-6)
          d.terms.emplace_back(static_cast<int>(j), M(r, j));

      std::ostringstream text;
      text.precision(3);
      for (std::size_t t = 0; t < d.terms.size(); ++t) {
        const double c = d.terms[t].second;
        text << (t == 0 ? "" : (c < 0 ? " - " : " + "));
        if (t > 0 && std::abs(std::abs(c) - 1) > 1e-9) text << std::abs(c) << " ";
        text << names[static_cast<std::size_t>(d.terms[t].first)];
      }
      d.description = text.str();
      out.push_back(std::move(d));
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.terms[0].first < b.terms[0].first; });
    return out;
  }
};

}  // namespace modalkin::detail
