#include "animgc/metrics/Dmpd.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace animgc
{

namespace
{
constexpr double Pi = 3.14159265358979323846;

/// Local roughness r_i (eq. 5.25-5.27): |Gaussian curvature - its
/// cotangent-weighted neighbour average|.
Eigen::VectorXd Roughness(const MeshGraph& g, const FramePoints& p)
{
  const Eigen::Index nv = p.rows();
  Eigen::VectorXd angleSum = Eigen::VectorXd::Zero(nv);
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(g.NumberOfEdges());
  for (std::size_t t = 0; t < g.Triangles.size(); ++t)
  {
    const auto& tri = g.Triangles[t];
    for (int corner = 0; corner < 3; ++corner)
    {
      const std::int64_t i = tri[corner];
      const Eigen::RowVector3d u = p.row(tri[(corner + 1) % 3]) - p.row(i);
      const Eigen::RowVector3d v = p.row(tri[(corner + 2) % 3]) - p.row(i);
      const double cross = u.cross(v).norm();
      const double dot = u.dot(v);
      angleSum[i] += std::atan2(cross, dot);
      // Degenerate corners (zero area) give no cotangent weight.
      if (cross > 1e-12 * u.norm() * v.norm())
      {
        weight[g.TriangleEdges[t][corner]] += 0.5 * dot / cross;
      }
    }
  }
  const Eigen::VectorXd curvature = (2.0 * Pi - angleSum.array()).abs();
  Eigen::VectorXd weightedSum = Eigen::VectorXd::Zero(nv);
  Eigen::VectorXd weightTotal = Eigen::VectorXd::Zero(nv);
  for (std::int64_t k = 0; k < g.NumberOfEdges(); ++k)
  {
    const std::int64_t a = g.Edges[k][0], b = g.Edges[k][1];
    weightedSum[a] += weight[k] * curvature[b];
    weightedSum[b] += weight[k] * curvature[a];
    weightTotal[a] += weight[k];
    weightTotal[b] += weight[k];
  }
  Eigen::VectorXd r(nv);
  for (Eigen::Index i = 0; i < nv; ++i)
  {
    r[i] = weightTotal[i] != 0.0 ? std::abs(curvature[i] - weightedSum[i] / weightTotal[i]) : 0.0;
  }
  return r;
}

double Minkowski(const Eigen::VectorXd& values, double power)
{
  if (values.size() == 0)
  {
    return 0.0;
  }
  return std::pow(values.array().abs().pow(power).mean(), 1.0 / power);
}

double Angle(const Eigen::RowVector3d& a, const Eigen::RowVector3d& b)
{
  const double cross = a.cross(b).norm();
  return cross == 0.0 && a.dot(b) >= 0.0 ? 0.0 : std::atan2(cross, a.dot(b));
}
} // namespace

DmpdMetric::DmpdMetric(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed, const MeshGraph& g,
  const DistortionOptions& options, Pool& pool, DistortionReport& r)
  : Original(original)
  , Reconstructed(reconstructed)
  , Graph(g)
  , Options(options)
  , DiagonalOriginal(PooledBoundingBoxDiagonal(original, pool))
  , DiagonalReconstructed(PooledBoundingBoxDiagonal(reconstructed, pool))
{
  const Eigen::Index nv = original.rows(), nf = original.cols() / 3;
  r.DMPDRoughnessField.setZero(nv, nf);
  r.DMPDSpeedField.setZero(nv, nf);
  r.DMPDAngleField.setZero(nv, nf);
  r.FrameRoughness.setZero(nf);
  r.FrameSpeed.setZero(nf);
  r.FrameAngle.setZero(nf);
}

void DmpdMetric::AddFrame(
  Eigen::Index f, const FramePoints& p, const FramePoints& q, const Pool& pool, DistortionReport& r) const
{
  if (!Options.ComputeDMPD)
  {
    return;
  }
  const DistortionOptions& o = Options;
  const Eigen::MatrixXd& original = Original;
  const Eigen::MatrixXd& reconstructed = Reconstructed;
  const Eigen::Index nv = original.rows(), nf = original.cols() / 3;
  // Motion vectors: forward, backward in the last frame; each sequence
  // normalized by its own bounding-box diagonal.
  const Eigen::VectorXd roughP = Roughness(Graph, p);
  const Eigen::VectorXd roughQ = Roughness(Graph, q);
  const Eigen::Index next = f + 1 < nf ? f + 1 : f;
  const Eigen::Index last = f + 1 < nf ? f : std::max<Eigen::Index>(f - 1, 0);
  const FramePoints motionP =
    (FrameOf(original, next) - FrameOf(original, last)) / (DiagonalOriginal > 0 ? DiagonalOriginal : 1.0);
  const FramePoints motionQ = (FrameOf(reconstructed, next) - FrameOf(reconstructed, last)) /
    (DiagonalReconstructed > 0 ? DiagonalReconstructed : 1.0);
  Eigen::VectorXd roughnessDistance(nv), speedDistance(nv);
  for (Eigen::Index i = 0; i < nv; ++i)
  {
    const double dr = std::abs(roughP[i] - roughQ[i]) / (roughP[i] + roughQ[i] + o.RoughnessConstant); // 5.28
    const double speed = motionP.row(i).norm();
    double w = o.SlowSpeedWeight; // eq. 5.29
    if (speed > o.SpeedThreshold2)
    {
      w = o.FastSpeedWeight;
    }
    else if (speed > o.SpeedThreshold1)
    {
      w = o.SlowSpeedWeight -
        (o.SlowSpeedWeight - o.FastSpeedWeight) / (o.SpeedThreshold2 - o.SpeedThreshold1) * (speed - o.SpeedThreshold1);
    }
    roughnessDistance[i] = w * dr;
    const double sp = motionP.row(i).norm(), sq = motionQ.row(i).norm();
    speedDistance[i] = std::abs(sp - sq) / (sp + sq + o.SpeedConstant); // eq. 5.33
  }
  r.DMPDRoughnessField.col(f) = roughnessDistance;
  r.DMPDSpeedField.col(f) = speedDistance;
  r.FrameRoughness[f] = pool.SumOfPowers(roughnessDistance, 3.0);
  r.FrameSpeed[f] = pool.SumOfPowers(speedDistance, 5.0);
  if (f > 0 && f + 1 < nf)
  {
    // Angle between the motion into and out of frame f.
    Eigen::VectorXd angleDistance(nv);
    for (Eigen::Index i = 0; i < nv; ++i)
    {
      const double a = Angle(original.block<1, 3>(i, 3 * f) - original.block<1, 3>(i, 3 * f - 3),
        original.block<1, 3>(i, 3 * f + 3) - original.block<1, 3>(i, 3 * f));
      const double b = Angle(reconstructed.block<1, 3>(i, 3 * f) - reconstructed.block<1, 3>(i, 3 * f - 3),
        reconstructed.block<1, 3>(i, 3 * f + 3) - reconstructed.block<1, 3>(i, 3 * f));
      angleDistance[i] = std::abs(a - b) / (a + b + o.AngleConstant); // eq. 5.36
    }
    r.DMPDAngleField.col(f) = angleDistance;
    r.FrameAngle[f] = pool.SumOfPowers(angleDistance, 5.0);
  }
}

void DmpdMetric::Finish(Pool& pool, DistortionReport& r) const
{
  const DistortionOptions& o = Options;
  const Eigen::Index nf = r.FrameRoughness.size();
  const double vertices = pool.Vertices;
  for (Eigen::VectorXd* sums : { &r.FrameRoughness, &r.FrameSpeed, &r.FrameAngle })
  {
    pool.Sum(*sums);
  }
  // Minkowski means over the vertices (eq. 5.30, 5.34, 5.37).
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    r.FrameRoughness[f] = std::pow(r.FrameRoughness[f] / vertices, 1.0 / 3.0);
    r.FrameSpeed[f] = std::pow(r.FrameSpeed[f] / vertices, 1.0 / 5.0);
    r.FrameAngle[f] = std::pow(r.FrameAngle[f] / vertices, 1.0 / 5.0);
  }
  // SWSPD: frames sorted by error, weighted by (rank / N_f)^pw (eq. 5.31-5.32).
  Eigen::VectorXd sorted = r.FrameRoughness;
  std::sort(sorted.data(), sorted.data() + nf);
  double weighted = 0.0, weights = 0.0;
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    const double w = std::pow(static_cast<double>(f + 1) / nf, o.FramePoolingExponent);
    weighted += w * sorted[f];
    weights += w;
  }
  r.SWSPD = weights > 0.0 ? weighted / weights : 0.0;
  r.SPPD = Minkowski(r.FrameSpeed, 3.0);                                   // eq. 5.35
  r.APD = nf > 2 ? Minkowski(r.FrameAngle.segment(1, nf - 2), 3.0) : 0.0; // eq. 5.38, interior frames
  r.DMPD = std::sqrt(o.RoughnessWeight * r.SWSPD * r.SWSPD + o.SpeedWeight * r.SPPD * r.SPPD +
    o.AngleWeight * r.APD * r.APD); // eq. 5.24
}

} // namespace animgc
