// STED (Vasa & Skala; thesis 5.3.3 a): the spatial part from the relative
// edge-length differences over each vertex's neighbourhood of topological
// distance d (eq. 5.14-5.18), the temporal part from the virtual temporal
// edges within a window of w frames (eq. 5.19-5.22).
#pragma once

#include "animgc/metrics/DistortionReport.h"
#include "animgc/metrics/Pooling.h"

#include <cstdint>
#include <vector>

namespace animgc
{

class StedMetric
{
public:
  /// Zeroes the report's STED fields.
  StedMetric(const MeshGraph& g, const DistortionOptions& options, Eigen::Index frames, DistortionReport& report);
  /// Frame f's spatial deviations; el: the original frame's edge lengths.
  void AddFrame(Eigen::Index f, const Eigen::VectorXd& el, const FramePoints& reconstructed, const Pool& pool,
    DistortionReport& report) const;
  /// The pooled spatial means, the temporal part over the whole sequence and STED. Collective.
  void Finish(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed, Pool& pool,
    DistortionReport& report) const;

private:
  const MeshGraph& Graph;
  const DistortionOptions& Options;
  std::vector<std::int64_t> HoodOffsets, HoodEdges; // n_e(i, d)
};

} // namespace animgc
