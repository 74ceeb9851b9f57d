#include "animgc/metrics/Aisted.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <cmath>

namespace animgc
{

namespace
{
/// The similarity of eq. 5.44-5.53 from the moments of the point pairs:
/// the means, the variance of `from` and the cross-covariance (eq. 5.48).
Similarity SimilarityFromMoments(const Eigen::RowVector3d& muFrom, const Eigen::RowVector3d& muTo,
  double varianceFrom, const Eigen::Matrix3d& covariance)
{
  Similarity s;
  if (!(varianceFrom > 0.0))
  {
    s.Translation = (muTo - muFrom).transpose();
    return s;
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d sign = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0)
  {
    sign[2] = -1.0; // eq. 5.50
  }
  s.Rotation = svd.matrixU() * sign.asDiagonal() * svd.matrixV().transpose();  // eq. 5.52
  s.Scale = svd.singularValues().dot(sign) / varianceFrom;                     // eq. 5.51
  s.Translation = muTo.transpose() - s.Scale * s.Rotation * muFrom.transpose(); // eq. 5.53
  return s;
}

/// FitSimilarity over the counted vertices of all processes.
Similarity PooledSimilarity(const FramePoints& from, const FramePoints& to, Pool& pool)
{
  double sums[6] = {};
  for (Eigen::Index i = 0; i < from.rows(); ++i)
  {
    if (pool.Vertex(i))
    {
      for (int k = 0; k < 3; ++k)
      {
        sums[k] += from(i, k);
        sums[3 + k] += to(i, k);
      }
    }
  }
  pool.Sum(sums, 6);
  const double n = pool.Vertices;
  const Eigen::RowVector3d muFrom(sums[0] / n, sums[1] / n, sums[2] / n);
  const Eigen::RowVector3d muTo(sums[3] / n, sums[4] / n, sums[5] / n);
  double moments[10] = {}; // the variance of from, then the covariance
  for (Eigen::Index i = 0; i < from.rows(); ++i)
  {
    if (pool.Vertex(i))
    {
      const Eigen::RowVector3d x = from.row(i) - muFrom;
      const Eigen::RowVector3d y = to.row(i) - muTo;
      moments[0] += x.squaredNorm();
      Eigen::Map<Eigen::Matrix3d>(moments + 1) += y.transpose() * x;
    }
  }
  pool.Sum(moments, 10);
  return SimilarityFromMoments(muFrom, muTo, moments[0] / n, Eigen::Map<Eigen::Matrix3d>(moments + 1) / n);
}
} // namespace

Similarity FitSimilarity(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to)
{
  const Eigen::Index n = from.rows();
  const Eigen::RowVector3d muFrom = from.colwise().mean();
  const Eigen::RowVector3d muTo = to.colwise().mean();
  const Eigen::MatrixXd x = from.rowwise() - muFrom;
  const Eigen::MatrixXd y = to.rowwise() - muTo;
  return SimilarityFromMoments(
    muFrom, muTo, x.squaredNorm() / static_cast<double>(n), y.transpose() * x / static_cast<double>(n));
}

AistedMetric::AistedMetric(const MeshGraph& g, const DistortionOptions& options, Eigen::Index nv, Eigen::Index nf,
  DistortionReport& r)
  : Graph(g)
  , Options(options)
  , SpatialError(Eigen::VectorXd::Zero(nf))
  , SpatialLength(Eigen::VectorXd::Zero(nf))
  , TemporalError(Eigen::VectorXd::Zero(nf))
  , TemporalLength(Eigen::VectorXd::Zero(nf))
{
  r.AISTEDSpatialField.setZero(nv, nf);
  r.AISTEDTemporalField.setZero(nv, nf);
  r.FrameSpatialEdgeError.setZero(nf);
  r.FrameTemporalEdgeError.setZero(nf);
}

void AistedMetric::AddFrame(Eigen::Index f, const Eigen::MatrixXd& original, const FramePoints& p,
  const FramePoints& q, const Eigen::VectorXd& el, Pool& pool, DistortionReport& r)
{
  if (!Options.ComputeAISTED)
  {
    return;
  }
  const MeshGraph& g = Graph;
  // Undo the best similarity transform of the reconstructed frame, then
  // compare unique edges and temporal edges. Identical frames need no
  // alignment (and would pick up SVD rounding).
  FramePoints aligned = q;
  double differs = p != q ? 1.0 : 0.0;
  pool.Maximum(&differs, 1);
  if (differs > 0.0)
  {
    const Similarity sim = PooledSimilarity(p, q, pool);
    if (sim.Scale > 0.0 && std::isfinite(sim.Scale))
    {
      aligned = ((q.rowwise() - sim.Translation.transpose()) * sim.Rotation) / sim.Scale;
    }
  }
  const Eigen::VectorXd ela = EdgeLengths(g, aligned);
  for (std::int64_t k = 0; k < g.NumberOfEdges(); ++k)
  {
    if (pool.Edge(k))
    {
      SpatialError[f] += (el[k] - ela[k]) * (el[k] - ela[k]);
      SpatialLength[f] += el[k] * el[k];
    }
  }
  for (Eigen::Index i = 0; i < p.rows(); ++i)
  {
    double sum = 0.0;
    int count = 0;
    for (std::int64_t k = g.IncidentOffsets[i]; k < g.IncidentOffsets[i + 1]; ++k)
    {
      const std::int64_t e = g.IncidentEdges[k];
      if (el[e] > 0.0)
      {
        sum += std::abs(el[e] - ela[e]) / el[e];
        ++count;
      }
    }
    r.AISTEDSpatialField(i, f) = count ? sum / count : 0.0;
  }
  if (f > 0)
  {
    const Eigen::VectorXd tel = (p - FrameOf(original, f - 1)).rowwise().norm();
    const Eigen::VectorXd tela = (aligned - PreviousAligned).rowwise().norm();
    TemporalError[f] = pool.SumOfPowers(tel - tela, 2.0);
    TemporalLength[f] = pool.SumOfPowers(tel + tela, 2.0);
    for (Eigen::Index i = 0; i < p.rows(); ++i)
    {
      r.AISTEDTemporalField(i, f) = Ratio(std::abs(tel[i] - tela[i]), tel[i] + tela[i]);
    }
  }
  PreviousAligned = aligned;
}

void AistedMetric::Finish(Pool& pool, DistortionReport& r)
{
  const Eigen::Index nf = SpatialError.size();
  for (Eigen::VectorXd* sums : { &SpatialError, &SpatialLength, &TemporalError, &TemporalLength })
  {
    pool.Sum(*sums);
  }
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    r.FrameSpatialEdgeError[f] = Ratio(std::sqrt(SpatialError[f]), std::sqrt(SpatialLength[f]));
    r.FrameTemporalEdgeError[f] = f > 0 ? Ratio(std::sqrt(TemporalError[f]), std::sqrt(TemporalLength[f])) : 0.0;
  }
  if (nf > 1)
  {
    // The first frame shows the edge out of it.
    r.AISTEDTemporalField.col(0) = r.AISTEDTemporalField.col(1);
  }
  r.MEESpatial = r.FrameSpatialEdgeError.mean(); // eq. 5.58
  r.MEETemporal = nf > 1 ? r.FrameTemporalEdgeError.tail(nf - 1).mean() : 0.0; // eq. 5.61
  r.AistedWeight = Options.AistedWeight >= 0.0 ? Options.AistedWeight : pool.Edges / (pool.Edges + pool.Vertices);
  r.AISTED = std::sqrt(r.AistedWeight * r.MEESpatial * r.MEESpatial + (1.0 - r.AistedWeight) * r.MEETemporal * r.MEETemporal);
}

} // namespace animgc
