#include "animgc/metrics/Sted.h"

#include <algorithm>
#include <cmath>

namespace animgc
{

StedMetric::StedMetric(const MeshGraph& g, const DistortionOptions& options, Eigen::Index frames, DistortionReport& r)
  : Graph(g)
  , Options(options)
{
  g.NeighbourhoodEdges(options.TopologicalDistance, HoodOffsets, HoodEdges);
  const Eigen::Index nv = static_cast<Eigen::Index>(HoodOffsets.size()) - 1;
  r.STEDSpatialField.setZero(nv, frames);
  r.FrameSTEDSpatial.setZero(frames);
  r.STEDTemporalField.setZero(nv, frames);
  r.FrameSTEDTemporal.setZero(frames);
}

void StedMetric::AddFrame(
  Eigen::Index f, const Eigen::VectorXd& el, const FramePoints& q, const Pool& pool, DistortionReport& r) const
{
  if (!Options.ComputeSTED)
  {
    return;
  }
  // Relative edge differences, weighted by the original edge lengths, their
  // deviation over n_e(i, d).
  const std::int64_t ne = Graph.NumberOfEdges();
  const Eigen::VectorXd elq = EdgeLengths(Graph, q);
  Eigen::VectorXd relative(ne);
  for (std::int64_t k = 0; k < ne; ++k)
  {
    relative[k] = el[k] > 0.0 ? std::abs(el[k] - elq[k]) / el[k] : 0.0;
  }
  for (Eigen::Index i = 0; i < r.STEDSpatialField.rows(); ++i)
  {
    double total = 0.0, mean = 0.0;
    for (std::int64_t k = HoodOffsets[i]; k < HoodOffsets[i + 1]; ++k)
    {
      total += el[HoodEdges[k]];
      mean += relative[HoodEdges[k]] * el[HoodEdges[k]];
    }
    double deviation = 0.0;
    if (total > 0.0)
    {
      mean /= total;
      for (std::int64_t k = HoodOffsets[i]; k < HoodOffsets[i + 1]; ++k)
      {
        const double d = relative[HoodEdges[k]] - mean;
        deviation += d * d * el[HoodEdges[k]];
      }
      deviation = std::sqrt(deviation / total);
    }
    r.STEDSpatialField(i, f) = deviation;
  }
  r.FrameSTEDSpatial[f] = pool.SumOfColumn(r.STEDSpatialField, f);
}

void StedMetric::Finish(
  const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed, Pool& pool, DistortionReport& r) const
{
  const DistortionOptions& o = Options;
  const Eigen::Index nv = original.rows();
  const Eigen::Index nf = original.cols() / 3;
  const double vertices = pool.Vertices;
  pool.Sum(r.FrameSTEDSpatial);
  r.FrameSTEDSpatial /= vertices;
  // The temporal part over the N_f - 1 virtual temporal edges.
  if (nf > 1 && o.ComputeSTED)
  {
    const double ld = PooledDiameter(FrameOf(original, 0), pool);
    const double scale = ld > 0.0 ? ld : 1.0;
    const double dt2 = o.TemporalEdgeOffset * o.TemporalEdgeOffset;
    Eigen::MatrixXd tel(nv, nf - 1), telq(nv, nf - 1);
    for (Eigen::Index f = 0; f + 1 < nf; ++f)
    {
      tel.col(f) = (((FrameOf(original, f + 1) - FrameOf(original, f)) / scale).rowwise().squaredNorm().array() + dt2).sqrt();
      telq.col(f) =
        (((FrameOf(reconstructed, f + 1) - FrameOf(reconstructed, f)) / scale).rowwise().squaredNorm().array() + dt2).sqrt();
    }
    // s_t: mean of the temporal edges within w frames on either side.
    Eigen::MatrixXd prefix = Eigen::MatrixXd::Zero(nv, nf);
    for (Eigen::Index f = 0; f + 1 < nf; ++f)
    {
      prefix.col(f + 1) = prefix.col(f) + tel.col(f);
    }
    for (Eigen::Index f = 0; f + 1 < nf; ++f)
    {
      const Eigen::Index lo = std::max<Eigen::Index>(0, f - o.TemporalWindow);
      const Eigen::Index hi = std::min<Eigen::Index>(nf - 2, f + o.TemporalWindow);
      const Eigen::VectorXd speed = (prefix.col(hi + 1) - prefix.col(lo)) / static_cast<double>(hi - lo + 1);
      for (Eigen::Index i = 0; i < nv; ++i)
      {
        r.STEDTemporalField(i, f) = Ratio(std::abs(tel(i, f) - telq(i, f)), speed[i]);
      }
      r.FrameSTEDTemporal[f] = pool.SumOfColumn(r.STEDTemporalField, f);
    }
    pool.Sum(r.FrameSTEDTemporal);
    const double sum = r.FrameSTEDTemporal.sum();
    r.FrameSTEDTemporal /= vertices;
    r.STEDTemporal = sum / (vertices * static_cast<double>(nf - 1));
    // The last frame has no forward edge: show the edge into it.
    r.STEDTemporalField.col(nf - 1) = r.STEDTemporalField.col(nf - 2);
  }
  r.STEDSpatial = r.FrameSTEDSpatial.mean(); // eq. 5.18
  r.STED = std::sqrt(r.STEDSpatial * r.STEDSpatial + o.TemporalWeight * o.TemporalWeight * r.STEDTemporal * r.STEDTemporal);
}

} // namespace animgc
