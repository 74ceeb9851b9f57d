#include "animgc/metrics/Pooling.h"

#include "animgc/Errors.h"
#include "animgc/metrics/Hausdorff.h"
#include "animgc/parallel/Communicator.h"

#include <algorithm>
#include <cstring>
#include <limits>

namespace animgc
{

FramePoints FrameOf(const Eigen::MatrixXd& trajectories, Eigen::Index f)
{
  return trajectories.middleCols(3 * f, 3);
}

Eigen::VectorXd EdgeLengths(const MeshGraph& g, const FramePoints& p)
{
  Eigen::VectorXd el(g.NumberOfEdges());
  for (std::int64_t k = 0; k < g.NumberOfEdges(); ++k)
  {
    el[k] = (p.row(g.Edges[k][0]) - p.row(g.Edges[k][1])).norm();
  }
  return el;
}

double Ratio(double numerator, double denominator)
{
  if (numerator == 0.0)
  {
    return 0.0;
  }
  return denominator == 0.0 ? std::numeric_limits<double>::infinity() : numerator / denominator;
}

Pool::Pool(const MeshGraph& g, Eigen::Index nv, const DistortionPiece* piece)
  : Comm(piece ? piece->Comm : nullptr)
{
  double counts[2] = { static_cast<double>(nv), static_cast<double>(g.NumberOfEdges()) };
  if (piece)
  {
    if (static_cast<Eigen::Index>(piece->Owned.size()) != nv ||
      static_cast<Eigen::Index>(piece->GlobalIds.size()) != nv)
    {
      throw InputError("the piece's owned flags or global ids do not match its points");
    }
    VertexMask = piece->Owned;
    EdgeMask.resize(static_cast<std::size_t>(g.NumberOfEdges()));
    for (std::int64_t k = 0; k < g.NumberOfEdges(); ++k)
    {
      const std::int64_t a = g.Edges[k][0], b = g.Edges[k][1];
      EdgeMask[static_cast<std::size_t>(k)] = VertexMask[static_cast<std::size_t>(
        piece->GlobalIds[static_cast<std::size_t>(a)] < piece->GlobalIds[static_cast<std::size_t>(b)] ? a : b)];
    }
    counts[0] = static_cast<double>(std::count(VertexMask.begin(), VertexMask.end(), 1));
    counts[1] = static_cast<double>(std::count(EdgeMask.begin(), EdgeMask.end(), 1));
    Sum(counts, 2);
  }
  Vertices = counts[0];
  Edges = counts[1];
}

void Pool::Sum(double* v, std::size_t n)
{
  if (Comm)
  {
    Comm->Sum(v, n);
  }
}

void Pool::Maximum(double* v, std::size_t n)
{
  if (Comm)
  {
    Comm->Maximum(v, n);
  }
}

Eigen::MatrixXd Pool::CountedRows(const Eigen::MatrixXd& m) const
{
  if (VertexMask.empty())
  {
    return m;
  }
  Eigen::MatrixXd rows(std::count(VertexMask.begin(), VertexMask.end(), 1), m.cols());
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < m.rows(); ++i)
  {
    if (Vertex(i))
    {
      rows.row(k++) = m.row(i);
    }
  }
  return rows;
}

double PooledBoundingBoxDiagonal(const Eigen::MatrixXd& b, Pool& pool)
{
  double extremes[6]; // -lo, hi: both maxima
  std::fill_n(extremes, 6, -std::numeric_limits<double>::infinity());
  for (Eigen::Index c = 0; c < b.cols(); ++c)
  {
    for (Eigen::Index i = 0; i < b.rows(); ++i)
    {
      extremes[c % 3] = std::max(extremes[c % 3], -b(i, c));
      extremes[3 + c % 3] = std::max(extremes[3 + c % 3], b(i, c));
    }
  }
  pool.Maximum(extremes, 6);
  return Eigen::Vector3d(extremes[3] + extremes[0], extremes[4] + extremes[1], extremes[5] + extremes[2]).norm();
}

ErrorSummary PooledErrors(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed, Pool& pool)
{
  return pool.Parallel() ? SummarizeErrors(original, reconstructed, pool.VertexFlags(), *pool.Comm)
                         : SummarizeErrors(original, reconstructed);
}

double PooledDiameter(const FramePoints& p, Pool& pool)
{
  const Eigen::MatrixXd mine = pool.CountedRows(p);
  if (!pool.Parallel())
  {
    return PointSetDiameter(mine);
  }
  using RowMajorPoints = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const RowMajorPoints rows = mine;
  ByteWriter w;
  w.Raw(rows.data(), sizeof(double) * static_cast<std::size_t>(rows.size()));
  std::vector<double> all; // copied out of the bytes, not read through them: no aliasing
  for (const Bytes& part : pool.Comm->AllGather(w.Data))
  {
    const std::size_t at = all.size();
    all.resize(at + part.size() / sizeof(double));
    std::memcpy(all.data() + at, part.data(), part.size());
  }
  return PointSetDiameter(
    Eigen::Map<const RowMajorPoints>(all.data(), static_cast<Eigen::Index>(all.size() / 3), 3));
}

} // namespace animgc
