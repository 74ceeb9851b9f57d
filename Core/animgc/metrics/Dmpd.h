// DMPD (Torkhani et al.; thesis 5.3.3 b, eq. 5.24-5.38): differences of
// local roughness (weighted by speed), of speed and of motion direction,
// pooled over the vertices by Minkowski means and over the frames by
// rank-weighted and Minkowski means.
#pragma once

#include "animgc/metrics/DistortionReport.h"
#include "animgc/metrics/Pooling.h"

namespace animgc
{

class DmpdMetric
{
public:
  /// Zeroes the report's DMPD fields; the bounding-box diagonals that
  /// normalize the motion of each sequence. Collective.
  DmpdMetric(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed, const MeshGraph& g,
    const DistortionOptions& options, Pool& pool, DistortionReport& report);
  void AddFrame(Eigen::Index f, const FramePoints& p, const FramePoints& q, const Pool& pool,
    DistortionReport& report) const;
  /// The pooled frame values and DMPD. Collective.
  void Finish(Pool& pool, DistortionReport& report) const;

private:
  const Eigen::MatrixXd& Original;
  const Eigen::MatrixXd& Reconstructed;
  const MeshGraph& Graph;
  const DistortionOptions& Options;
  double DiagonalOriginal = 0.0;
  double DiagonalReconstructed = 0.0;
};

} // namespace animgc
