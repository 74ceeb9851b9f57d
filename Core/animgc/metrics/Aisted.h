// AISTED, the thesis's affine-invariant metric (eq. 5.54-5.63): each
// reconstructed frame aligned to its original by the best similarity
// transform (Umeyama; eq. 5.44-5.53), then its spatial and temporal edges
// compared.
#pragma once

#include "animgc/metrics/DistortionReport.h"
#include "animgc/metrics/Pooling.h"

#include <Eigen/Core>

namespace animgc
{

/// A similarity transform y = s R x + t.
struct Similarity
{
  double Scale = 1.0;
  Eigen::Matrix3d Rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d Translation = Eigen::Vector3d::Zero();
};
/// The (s, R, t) minimizing sum |to_i - (s R from_i + t)|^2 over the rows
/// (N x 3) (Umeyama's solution; thesis eq. 5.44-5.53). Identity when `from`
/// has no spread.
Similarity FitSimilarity(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to);

class AistedMetric
{
public:
  /// Zeroes the report's AISTED fields.
  AistedMetric(const MeshGraph& g, const DistortionOptions& options, Eigen::Index vertices, Eigen::Index frames,
    DistortionReport& report);
  /// Frame f of the original (p) and the reconstruction (q); el: p's edge
  /// lengths. Collective (the alignment pools its moments).
  void AddFrame(Eigen::Index f, const Eigen::MatrixXd& original, const FramePoints& p, const FramePoints& q,
    const Eigen::VectorXd& el, Pool& pool, DistortionReport& report);
  /// The pooled edge errors (eq. 5.57, 5.60) and AISTED. Collective.
  void Finish(Pool& pool, DistortionReport& report);

private:
  const MeshGraph& Graph;
  const DistortionOptions& Options;
  FramePoints PreviousAligned;
  // Per frame: the squared norms behind the edge errors, pooled in Finish.
  Eigen::VectorXd SpatialError, SpatialLength, TemporalError, TemporalLength;
};

} // namespace animgc
