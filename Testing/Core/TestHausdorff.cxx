#include "animgc/metrics/Distortion.h"

#include <gtest/gtest.h>

#include <random>

using namespace animgc;

namespace
{
double BruteForce(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to)
{
  double worst = 0.0;
  for (Eigen::Index i = 0; i < from.rows(); ++i)
  {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < to.rows(); ++j)
    {
      best = std::min(best, (from.row(i) - to.row(j)).norm());
    }
    worst = std::max(worst, best);
  }
  return worst;
}
}

TEST(Hausdorff, GridSearchEqualsBruteForce)
{
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial)
  {
    const int n = 50 + 37 * trial;
    Eigen::MatrixXd a(n, 3), b(n + 11, 3);
    for (Eigen::Index i = 0; i < a.size(); ++i)
    {
      a.data()[i] = u(rng);
    }
    for (Eigen::Index i = 0; i < b.size(); ++i)
    {
      b.data()[i] = u(rng) * (trial % 3 == 0 ? 3.0 : 1.0);
    }
    if (trial % 4 == 1)
    {
      b.col(2).setZero(); // a flat target
    }
    EXPECT_DOUBLE_EQ(DirectedHausdorff(a, b), BruteForce(a, b)) << trial;
    EXPECT_DOUBLE_EQ(DirectedHausdorff(b, a), BruteForce(b, a)) << trial;
  }
  Eigen::MatrixXd one = Eigen::MatrixXd::Zero(1, 3);
  Eigen::MatrixXd far = Eigen::MatrixXd::Constant(4, 3, 10.0);
  EXPECT_DOUBLE_EQ(DirectedHausdorff(far, one), std::sqrt(300.0));
  EXPECT_EQ(DirectedHausdorff(one, one), 0.0);
}
