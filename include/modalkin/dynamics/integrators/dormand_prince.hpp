#pragma once
// The Dormand-Prince 5(4) pair on (q, v) (docs/dynamics.md, "Adaptive stepping"): seven stages, the
// seventh at the new state and so the next attempt's first (first same as last), the fifth-order
// solution kept and its difference from the embedded fourth-order one the error estimate. Explicit:
// the steps its error control picks resolve the fastest mode the motion excites. For studies, through
// dynamics/adaptive.hpp.

#include <array>
#include <limits>

#include <Eigen/Core>

namespace modalkin::detail {

// The tableau (Dormand and Prince 1980): the stages' nodes c, their coefficients a (row i, i entries),
// the fifth-order weights (the last row of a) and the error weights e = b5 - b4.
struct DormandPrince {
  static constexpr double c[7] = {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
  static constexpr double a[7][6] = {{},
                                     {1.0 / 5},
                                     {3.0 / 40, 9.0 / 40},
                                     {44.0 / 45, -56.0 / 15, 32.0 / 9},
                                     {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
                                     {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
                                     {35.0 / 384, 0.0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  static constexpr double e[7] = {71.0 / 57600,      0.0,        -71.0 / 16695, 71.0 / 1920,
                                  -17253.0 / 339200, 22.0 / 525, -1.0 / 40};
};

// The stages' storage: k[i] = (v_i, a_i) at stage i, the stage state, the attempt's result and error.
template <class A>
struct DormandPrinceStages {
  using Joints = typename A::Joints;
  std::array<Joints, 7> kq, kv;
  Joints q, v, q_new, v_new, q_error, v_error;
  // The state (and time) whose stage 0 is kq[0], kv[0]: reused only for that state.
  Joints first_q, first_v;
  double first_t = std::numeric_limits<double>::quiet_NaN();

  void resize(int joints) {
    for (auto& k : kq) k.setZero(joints);
    for (auto& k : kv) k.setZero(joints);
    for (auto* x : {&q, &v, &q_new, &v_new, &q_error, &v_error, &first_q, &first_v}) x->setZero(joints);
    first_t = std::numeric_limits<double>::quiet_NaN();
  }
};

// An attempt of dt from (t, q, v) into st.q_new, st.v_new and the error into st.q_error, st.v_error;
// acceleration(t, q, v, a) writes a stage's acceleration (false if it cannot). False where a stage
// failed: the attempt is to be retried shorter.
template <class A, class Acceleration>
bool dormand_prince_attempt(DormandPrinceStages<A>& st, Acceleration& acceleration, double t,
                            const typename A::Joints& q, const typename A::Joints& v, double dt) noexcept {
  using Scalar = typename A::Scalar;
  using Table = DormandPrince;
  const bool first_known = t == st.first_t && q == st.first_q && v == st.first_v;
  if (!first_known) {
    st.kq[0] = v;
    if (!acceleration(t, q, v, st.kv[0])) return false;
    st.first_q = q;  // a retry from this state reuses it
    st.first_v = v;
    st.first_t = t;
  }
  for (int i = 1; i < 7; ++i) {
    st.q = q;
    st.v = v;
    for (int j = 0; j < i; ++j) {
      const Scalar w = Scalar(dt * Table::a[i][j]);
      st.q.noalias() += w * st.kq[static_cast<std::size_t>(j)];
      st.v.noalias() += w * st.kv[static_cast<std::size_t>(j)];
    }
    if (i == 6) {  // the fifth-order solution is the last stage's state
      st.q_new = st.q;
      st.v_new = st.v;
    }
    if (!st.q.allFinite() || !st.v.allFinite()) return false;
    st.kq[static_cast<std::size_t>(i)] = st.v;
    if (!acceleration(t + Table::c[i] * dt, st.q, st.v, st.kv[static_cast<std::size_t>(i)])) return false;
  }
  st.q_error.setZero();
  st.v_error.setZero();
  for (int j = 0; j < 7; ++j) {
    const Scalar w = Scalar(dt * Table::e[j]);
    st.q_error.noalias() += w * st.kq[static_cast<std::size_t>(j)];
    st.v_error.noalias() += w * st.kv[static_cast<std::size_t>(j)];
  }
  return st.q_error.allFinite() && st.v_error.allFinite();
}

// The new state's derivative becomes the next attempt's stage 0 (first same as last).
template <class A>
void dormand_prince_accept(DormandPrinceStages<A>& st, double t_new) noexcept {
  st.kq[0] = st.kq[6];
  st.kv[0] = st.kv[6];
  st.first_q = st.q_new;
  st.first_v = st.v_new;
  st.first_t = t_new;
}

}  // namespace modalkin::detail
