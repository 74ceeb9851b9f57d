#include "animgc/metrics/Hausdorff.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace animgc
{

double DirectedHausdorff(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to)
{
  if (from.rows() == 0 || to.rows() == 0)
  {
    return 0.0;
  }
  const Eigen::RowVector3d lo = to.colwise().minCoeff();
  const Eigen::RowVector3d span = to.colwise().maxCoeff() - lo;
  const double largest = span.maxCoeff();
  if (!(largest > 0.0))
  {
    // All target points coincide.
    return (from.rowwise() - to.row(0)).rowwise().norm().maxCoeff();
  }
  // About one target point per cell; flat directions get at least a thin slab.
  const Eigen::Array3d extent = span.array().max(1e-3 * largest).transpose();
  const double cell = std::cbrt(extent.prod() / static_cast<double>(to.rows()));
  const Eigen::Array3i dims = (extent / cell).ceil().cast<int>().max(1);
  auto index = [&](const Eigen::RowVector3d& p)
  {
    Eigen::Array3i c;
    for (int k = 0; k < 3; ++k)
    {
      c[k] = std::clamp(static_cast<int>(std::floor((p[k] - lo[k]) / cell)), 0, dims[k] - 1);
    }
    return c;
  };
  auto flat = [&](int x, int y, int z) { return (static_cast<std::size_t>(z) * dims[1] + y) * dims[0] + x; };
  std::vector<std::vector<Eigen::Index>> buckets(static_cast<std::size_t>(dims.prod()));
  for (Eigen::Index j = 0; j < to.rows(); ++j)
  {
    const Eigen::Array3i c = index(to.row(j));
    buckets[flat(c[0], c[1], c[2])].push_back(j);
  }
  double worst = 0.0;
  for (Eigen::Index i = 0; i < from.rows(); ++i)
  {
    const Eigen::RowVector3d p = from.row(i);
    const Eigen::Array3i c = index(p);
    double best2 = std::numeric_limits<double>::infinity();
    // Shells of cells around p's (clamped) cell: shell r holds no point
    // closer than (r - 1) cells, wherever p lies in its cell or outside.
    for (int r = 0; r <= dims.maxCoeff(); ++r)
    {
      if (r > 0 && std::sqrt(best2) <= (r - 1) * cell)
      {
        break;
      }
      const int z0 = std::max(0, c[2] - r), z1 = std::min(dims[2] - 1, c[2] + r);
      const int y0 = std::max(0, c[1] - r), y1 = std::min(dims[1] - 1, c[1] + r);
      const int x0 = std::max(0, c[0] - r), x1 = std::min(dims[0] - 1, c[0] + r);
      for (int z = z0; z <= z1; ++z)
      {
        for (int y = y0; y <= y1; ++y)
        {
          const bool face = std::abs(z - c[2]) == r || std::abs(y - c[1]) == r;
          // Inside the shell only its two x ends are on it.
          for (int x = x0; x <= x1; x += (face || x1 == x0) ? 1 : std::max(1, x1 - x0))
          {
            if (!face && std::abs(x - c[0]) != r)
            {
              continue;
            }
            for (Eigen::Index j : buckets[flat(x, y, z)])
            {
              best2 = std::min(best2, (to.row(j) - p).squaredNorm());
            }
          }
        }
      }
    }
    worst = std::max(worst, std::sqrt(best2));
  }
  return worst;
}

double PointSetDiameter(const Eigen::MatrixXd& points)
{
  const Eigen::Index n = points.rows();
  if (n < 2)
  {
    return 0.0;
  }
  const Eigen::RowVector3d centre = 0.5 * (points.colwise().minCoeff() + points.colwise().maxCoeff());
  std::vector<std::pair<double, Eigen::Index>> radius(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
  {
    radius[i] = { (points.row(i) - centre).norm(), i };
  }
  std::sort(radius.begin(), radius.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  // A lower bound from a few farthest-point hops, then exact search among the
  // pairs that could beat it: |p - q| <= |p - c| + |q - c|.
  double best = 0.0;
  Eigen::Index from = radius.front().second;
  for (int hop = 0; hop < 4; ++hop)
  {
    Eigen::Index far = from;
    double distance = 0.0;
    for (Eigen::Index j = 0; j < n; ++j)
    {
      const double d = (points.row(j) - points.row(from)).norm();
      if (d > distance)
      {
        distance = d;
        far = j;
      }
    }
    best = std::max(best, distance);
    from = far;
  }
  for (std::size_t a = 0; a < radius.size(); ++a)
  {
    if (radius[a].first + radius.front().first < best)
    {
      break;
    }
    for (std::size_t b = a + 1; b < radius.size(); ++b)
    {
      if (radius[a].first + radius[b].first < best)
      {
        break;
      }
      best = std::max(best, (points.row(radius[a].second) - points.row(radius[b].second)).norm());
    }
  }
  return best;
}

} // namespace animgc
