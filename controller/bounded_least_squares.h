#pragma once
// Box-constrained convex QP: minimise 1/2 x'Gx + g'x subject to lo <= x <= hi (G positive
// definite), by a primal active-set method. The WBIK's QPs have only bounds as constraints
// (joint position and velocity limits on the joint-velocity variables), so this solves them
// exactly; with at most ~24 variables it finishes in a few factorisations and allocates nothing
// (fixed maximum sizes).
#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace evoloco {

inline constexpr int kMaxQpVariables = 24;
using QpMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxQpVariables, kMaxQpVariables>;
using QpVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxQpVariables, 1>;

struct BoxQpResult {
  int iterations = 0;
  bool converged = false;
};

/// x: in/out; on entry a guess (it is clamped into the box first).
inline BoxQpResult solve_box_qp(const QpMatrix& G, const QpVector& g, const QpVector& lo,
                                const QpVector& hi, QpVector& x, int max_iterations = 100) {
  const int n = static_cast<int>(g.size());
  x = x.cwiseMax(lo).cwiseMin(hi);
  /// active(i): -1 at lower bound, +1 at upper bound, 0 free.
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxQpVariables, 1> active(n);
  active.setZero();
  for (int i = 0; i < n; ++i) {
    if (x[i] <= lo[i])
      active[i] = -1;
    else if (x[i] >= hi[i])
      active[i] = 1;
  }
  QpMatrix Gf;
  QpVector rhs, p(n), grad;
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxQpVariables, 1> free_idx;
  Eigen::LDLT<QpMatrix> ldlt;
  BoxQpResult result;
  for (result.iterations = 1; result.iterations <= max_iterations; ++result.iterations) {
    grad = G * x + g;
    int nf = 0;
    free_idx.resize(n);
    for (int i = 0; i < n; ++i)
      if (active[i] == 0) free_idx[nf++] = i;
    p.setZero();
    if (nf > 0) {
      Gf.resize(nf, nf);
      rhs.resize(nf);
      for (int a = 0; a < nf; ++a) {
        rhs[a] = -grad[free_idx[a]];
        for (int b = 0; b < nf; ++b) Gf(a, b) = G(free_idx[a], free_idx[b]);
      }
      ldlt.compute(Gf);
      const QpVector pf = ldlt.solve(rhs);
      for (int a = 0; a < nf; ++a) p[free_idx[a]] = pf[a];
    }
    if (p.lpNorm<Eigen::Infinity>() < 1e-12) {
      /// Stationary on the free set: release the bound whose multiplier has the wrong sign.
      int worst = -1;
      double worst_value = -1e-12;
      for (int i = 0; i < n; ++i) {
        const double lambda = active[i] == -1 ? grad[i] : active[i] == 1 ? -grad[i] : 0.0;
        if (lambda < worst_value) {
          worst_value = lambda;
          worst = i;
        }
      }
      if (worst < 0) {
        result.converged = true;
        return result;
      }
      active[worst] = 0;
      continue;
    }
    /// Longest step along p that stays in the box.
    double alpha = 1.0;
    int blocking = -1;
    for (int i = 0; i < n; ++i) {
      if (active[i] != 0) continue;
      if (p[i] < 0 && x[i] + p[i] < lo[i]) {
        const double a = (lo[i] - x[i]) / p[i];
        if (a < alpha) alpha = a, blocking = i;
      } else if (p[i] > 0 && x[i] + p[i] > hi[i]) {
        const double a = (hi[i] - x[i]) / p[i];
        if (a < alpha) alpha = a, blocking = i;
      }
    }
    x += std::max(alpha, 0.0) * p;
    if (blocking >= 0) {
      active[blocking] = p[blocking] < 0 ? -1 : 1;
      x[blocking] = p[blocking] < 0 ? lo[blocking] : hi[blocking];
    }
  }
  result.iterations = max_iterations;
  return result;
}

}  // namespace evoloco
