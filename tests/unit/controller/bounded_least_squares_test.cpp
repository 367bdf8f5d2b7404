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

}  // namespace
}  // namespace evoloco
