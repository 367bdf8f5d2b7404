#pragma once
// Box-constrained convex QP: minimise 1/2 x'Gx + g'x subject to lo <= x <= hi (G positive
// definite). The WBIK's QPs and the plan tracker's wrench QP have only bounds as constraints
// (joint position and velocity limits, force bands), so this solves them exactly, allocating
// nothing (fixed maximum sizes).
//
// Two methods, the second a fall-back that keeps the answer exact:
// - primal-dual active set (Hintermueller, Ito & Kunisch 2002): each iteration guesses the
//   whole active set from the point and its multipliers and solves on the free set, so a step
//   that saturates many joints at once costs one factorisation, not one per joint (the primal
//   method below took 30 and more on a tenth of the walking tick's QPs, most of the tick). It
//   stops when the guess repeats, which is the optimum; it can cycle on hard problems, so
// - the primal active-set method runs from its point when it has not stopped after
//   kMaxPdasIterations: it adds one blocking bound or releases one per iteration and always
//   ends at the optimum.
#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace evoloco {

inline constexpr int kMaxQpVariables = 24;
using QpMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxQpVariables, kMaxQpVariables>;
using QpVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxQpVariables, 1>;

struct BoxQpResult {
  int iterations = 0;  ///< factorisations, both methods
  bool converged = false;
  bool primal_fallback = false;  ///< the primal-dual guesses did not settle
};

/// x: in/out; on entry a guess (it is clamped into the box first). max_iterations bounds the
/// primal method's iterations.
inline BoxQpResult solve_box_qp(const QpMatrix& G, const QpVector& g, const QpVector& lo,
                                const QpVector& hi, QpVector& x, int max_iterations = 100);

inline constexpr int kMaxPdasIterations = 12;

// ---------------------------------------------------------------------------------------------

namespace box_qp_detail {

using ActiveSet = Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxQpVariables, 1>;

/// Solves G_FF x_F = -(g + G x)_F restricted to the free variables (active(i) == 0), the
/// others held where x has them: x_F += step. Cholesky (G is positive definite: the WBIK adds
/// damping, the wrench QP a regulariser), LDLT only if that fails. Returns false on no free
/// variable.
struct FreeSolver {
  QpMatrix Gf;
  QpVector rhs;
  ActiveSet free_idx;
  Eigen::LLT<QpMatrix> llt;
  Eigen::LDLT<QpMatrix> ldlt;

  /// rhs must hold -grad on entry for every variable; on return p holds the step (zero on the
  /// active variables).
  bool step(const QpMatrix& G, const QpVector& minus_grad, const ActiveSet& active, QpVector& p) {
    const int n = static_cast<int>(active.size());
    int nf = 0;
    free_idx.resize(n);
    for (int i = 0; i < n; ++i)
      if (active[i] == 0) free_idx[nf++] = i;
    p.setZero(n);
    if (nf == 0) return false;
    Gf.resize(nf, nf);
    rhs.resize(nf);
    for (int a = 0; a < nf; ++a) {
      rhs[a] = minus_grad[free_idx[a]];
      for (int b = 0; b < nf; ++b) Gf(a, b) = G(free_idx[a], free_idx[b]);
    }
    llt.compute(Gf);
    if (llt.info() == Eigen::Success) {
      llt.solveInPlace(rhs);
    } else {
      ldlt.compute(Gf);
      rhs = ldlt.solve(rhs);
    }
    for (int a = 0; a < nf; ++a) p[free_idx[a]] = rhs[a];
    return true;
  }
};

}  // namespace box_qp_detail

inline BoxQpResult solve_box_qp(const QpMatrix& G, const QpVector& g, const QpVector& lo,
                                const QpVector& hi, QpVector& x, int max_iterations) {
  using box_qp_detail::ActiveSet;
  const int n = static_cast<int>(g.size());
  x = x.cwiseMax(lo).cwiseMin(hi);
  BoxQpResult result;
  box_qp_detail::FreeSolver solver;
  QpVector grad, p(n);
  /// active(i): -1 at lower bound, +1 at upper bound, 0 free.
  ActiveSet active(n), guess(n);
  active.setConstant(2);  // no guess yet

  // Primal-dual active set. Per variable the test is x_i - grad_i / G_ii against the bounds:
  // the coordinate's own Newton point, so it is scale-free.
  grad = G * x + g;
  for (int k = 0; k < kMaxPdasIterations; ++k) {
    for (int i = 0; i < n; ++i) {
      const double newton = x[i] - grad[i] / G(i, i);
      guess[i] = newton < lo[i] ? -1 : newton > hi[i] ? 1 : 0;
    }
    if (guess == active) {  // the guess repeats: x is optimal on it, and feasible
      bool kkt = true;
      for (int i = 0; i < n && kkt; ++i) {
        kkt = active[i] != 0 || (x[i] >= lo[i] && x[i] <= hi[i]);
      }
      if (kkt) {
        result.converged = true;
        return result;
      }
      break;  // a tie at a bound: leave it to the primal method
    }
    active = guess;
    for (int i = 0; i < n; ++i) {
      if (active[i] == -1) x[i] = lo[i];
      if (active[i] == 1) x[i] = hi[i];
    }
    grad = G * x + g;
    ++result.iterations;
    if (solver.step(G, -grad, active, p)) {
      x += p;
      grad = G * x + g;
    }
    if (!x.allFinite()) break;
  }

  // Primal active set from the primal-dual point, pulled into the box.
  result.primal_fallback = true;
  if (!x.allFinite()) x.setZero(n);
  x = x.cwiseMax(lo).cwiseMin(hi);
  for (int i = 0; i < n; ++i) active[i] = x[i] <= lo[i] ? -1 : x[i] >= hi[i] ? 1 : 0;
  bool stationary = false;  // a full step was taken: the free set's gradient is zero
  for (int it = 0; it < max_iterations; ++it) {
    grad = G * x + g;
    if (!stationary) {
      ++result.iterations;
      solver.step(G, -grad, active, p);
    }
    if (stationary || p.lpNorm<Eigen::Infinity>() < 1e-12) {
      stationary = false;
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
    } else {
      stationary = true;
    }
  }
  return result;
}

}  // namespace evoloco
