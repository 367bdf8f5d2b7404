#include "controller/bounded_least_squares.h"

#include <gtest/gtest.h>

#include <random>

namespace evoloco {
namespace {

double objective(const QpMatrix& G, const QpVector& g, const QpVector& x) {
  return 0.5 * x.dot(G * x) + g.dot(x);
}

TEST(BoxQp, UnconstrainedSolutionWhenInsideTheBox) {
  QpMatrix G = QpMatrix::Identity(3, 3) * 2;
  QpVector g(3), lo(3), hi(3), x = QpVector::Zero(3);
  g << -2, 4, 0;  // minimiser (1, -2, 0)
  lo.setConstant(-10);
  hi.setConstant(10);
  const auto r = solve_box_qp(G, g, lo, hi, x);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(x[0], 1, 1e-12);
  EXPECT_NEAR(x[1], -2, 1e-12);
}

TEST(BoxQp, MatchesProjectedGradientOptimalityOnRandomProblems) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 16;
    QpMatrix A(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = n01(rng);
    const QpMatrix G = A.transpose() * A + 1e-3 * QpMatrix::Identity(n, n);
    QpVector g(n), lo(n), hi(n), x = QpVector::Zero(n);
    for (int i = 0; i < n; ++i) {
      g[i] = 3 * n01(rng);
      lo[i] = -std::abs(n01(rng));
      hi[i] = std::abs(n01(rng));
    }
    const auto r = solve_box_qp(G, g, lo, hi, x, 200);
    ASSERT_TRUE(r.converged) << "trial " << trial;
    // KKT: inside the box; the gradient vanishes on free variables and points outwards on
    // active ones.
    const QpVector grad = G * x + g;
    for (int i = 0; i < n; ++i) {
      ASSERT_GE(x[i], lo[i] - 1e-12);
      ASSERT_LE(x[i], hi[i] + 1e-12);
      if (x[i] > lo[i] + 1e-9 && x[i] < hi[i] - 1e-9) {
        EXPECT_NEAR(grad[i], 0, 1e-7) << trial;
      }
      if (x[i] <= lo[i] + 1e-9) {
        EXPECT_GT(grad[i], -1e-7) << trial;
      }
      if (x[i] >= hi[i] - 1e-9) {
        EXPECT_LT(grad[i], 1e-7) << trial;
      }
    }
    // And no random feasible point does better.
    std::uniform_real_distribution<double> u(0, 1);
    for (int k = 0; k < 50; ++k) {
      QpVector y(n);
      for (int i = 0; i < n; ++i) y[i] = lo[i] + u(rng) * (hi[i] - lo[i]);
      EXPECT_GE(objective(G, g, y), objective(G, g, x) - 1e-9);
    }
  }
}

// KKT conditions of the box QP at x, to 1e-7 on the gradient.
void expect_optimal(const QpMatrix& G, const QpVector& g, const QpVector& lo, const QpVector& hi,
                    const QpVector& x, int trial) {
  const QpVector grad = G * x + g;
  for (int i = 0; i < static_cast<int>(x.size()); ++i) {
    ASSERT_GE(x[i], lo[i] - 1e-12) << trial;
    ASSERT_LE(x[i], hi[i] + 1e-12) << trial;
    const double scale = 1e-7 * std::max(1.0, G.diagonal().cwiseAbs().maxCoeff());
    const bool at_lo = x[i] <= lo[i] + 1e-9, at_hi = x[i] >= hi[i] - 1e-9;
    if (!at_lo && !at_hi) {
      EXPECT_NEAR(grad[i], 0, scale) << trial;
    } else if (at_lo && !at_hi) {
      EXPECT_GT(grad[i], -scale) << trial;
    } else if (at_hi && !at_lo) {
      EXPECT_LT(grad[i], scale) << trial;
    }
  }
}

TEST(BoxQp, ManyBoundsAtOnceCostFewFactorisations) {
  // The WBIK's per-tick velocity budget: a Newton step far outside a small box in most joints.
  // The primal method alone needed one factorisation per saturated joint (12 and more).
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  const int n = 18;
  QpMatrix A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = (i == j ? 3.0 : 0.3) * n01(rng);
  const QpMatrix G = A.transpose() * A + 1e-6 * QpMatrix::Identity(n, n);
  QpVector g(n), lo(n), hi(n), x = QpVector::Zero(n);
  for (int i = 0; i < n; ++i) {
    g[i] = 10 * n01(rng);
    const bool base = i < 6;  // unbounded, as the WBIK's base velocities
    lo[i] = base ? -std::numeric_limits<double>::infinity() : -0.0075;
    hi[i] = base ? std::numeric_limits<double>::infinity() : 0.0075;
  }
  const auto r = solve_box_qp(G, g, lo, hi, x);
  ASSERT_TRUE(r.converged);
  expect_optimal(G, g, lo, hi, x, 0);
  int saturated = 0;
  for (int i = 6; i < n; ++i) saturated += std::abs(std::abs(x[i]) - 0.0075) < 1e-12;
  EXPECT_GE(saturated, 6) << "the problem should saturate most joints";
  EXPECT_FALSE(r.primal_fallback);
  EXPECT_LE(r.iterations, 6) << "factorisations";
}

TEST(BoxQp, DegenerateBoxesStillEndOptimal) {
  // Fixed variables (lo == hi, the WBIK's "stay put"), bounds at the guess, nearly singular G:
  // the primal-dual guesses may cycle here, the primal method then finishes.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01;
  int fallbacks = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 3 + trial % 20;
    QpMatrix A(n / 2 + 1, n);
    for (int i = 0; i < A.rows(); ++i)
      for (int j = 0; j < n; ++j) A(i, j) = n01(rng);
    const QpMatrix G = A.transpose() * A + 1e-8 * QpMatrix::Identity(n, n);  // rank-deficient
    QpVector g(n), lo(n), hi(n), x(n);
    for (int i = 0; i < n; ++i) {
      g[i] = n01(rng);
      lo[i] = trial % 3 == 0 && i % 4 == 0 ? 0.0 : -std::abs(n01(rng));
      hi[i] = trial % 3 == 0 && i % 4 == 0 ? 0.0 : std::abs(n01(rng));
      x[i] = i % 2 ? lo[i] : hi[i];  // start on the bounds
    }
    const auto r = solve_box_qp(G, g, lo, hi, x, 400);
    ASSERT_TRUE(r.converged) << "trial " << trial;
    fallbacks += r.primal_fallback;
    expect_optimal(G, g, lo, hi, x, trial);
  }
  RecordProperty("primal_fallbacks", fallbacks);
}

}  // namespace
}  // namespace evoloco
