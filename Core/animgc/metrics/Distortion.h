// Distortion metrics of chapter 5 between an original and a reconstructed
// sequence: non-perceptual (KG, ARMS, MSE, SNR, ...), STED (Vasa & Skala),
// AISTED (the thesis's affine-invariant metric), DMPD (Torkhani et al.) and
// AHD, globally, per frame and per vertex; each family in a file of its own,
// this one the driver. See docs/METRICS.md.
#pragma once

#include "animgc/Progress.h"
#include "animgc/analysis/MeshGraph.h"
#include "animgc/metrics/Aisted.h"
#include "animgc/metrics/DistortionReport.h"
#include "animgc/metrics/Hausdorff.h"
#include "animgc/metrics/Pooling.h"

#include <Eigen/Core>

namespace animgc
{

/// original, reconstructed: trajectory matrices B (N_v x 3N_f) of the same
/// size. With a piece: collective over its communicator; per-vertex fields
/// are this piece's, global and per-frame values the whole mesh's.
DistortionReport ComputeDistortion(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed,
  const MeshGraph& graph, const DistortionOptions& options, const ProgressCallback& progress = {},
  const DistortionPiece* piece = nullptr);

} // namespace animgc
