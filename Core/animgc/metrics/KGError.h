// The Karni-Gotsman error (thesis eq. 1.9) and the vertex-error sums behind
// it (RMS, maximum), between an original and a reconstructed sequence given
// as trajectory matrices B (N_v x 3N_f); serially, frame by frame, over
// blocks, and over the processes of a parallel run. See docs/METRICS.md.
#pragma once

#include "animgc/TrajectoryMatrix.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

namespace animgc
{

/// Karni-Gotsman error in percent, E(A) holding each frame's per-coordinate
/// mean over the vertices (Karni & Gotsman 2004; Vasa's consensus form).
double KGError(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed);

/// The thesis's wording of eq. 1.9: E(A) holds the mean frame over all frames.
double KGErrorTemporalMean(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed);

/// Euclidean distance of vertex i in frame f, as an N_v x N_f matrix.
Eigen::MatrixXd VertexDistances(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed);

struct ErrorSummary
{
  double KGError = 0.0;
  double KGErrorTemporalMean = 0.0;
  double MaxError = 0.0; // largest vertex distance over all frames
  double RMS = 0.0;      // root mean square vertex distance over all vertices and frames
  // The sums behind them, for combining blocks.
  double SquaredError = 0.0;        // sum of squared vertex distances
  double Spread = 0.0;              // KGError's squared denominator
  double SpreadTemporalMean = 0.0;  // KGErrorTemporalMean's
  double VertexFrames = 0.0;
};

ErrorSummary SummarizeErrors(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed);

/// The sums of SummarizeErrors that depend on the original alone (Spread,
/// SpreadTemporalMean, VertexFrames): a caller measuring many
/// reconstructions of one sequence computes them once.
ErrorSummary SpreadsOf(const TrajectoryMatrix& original);

/// SummarizeErrors of reconstructed frames given one at a time (frame(f, xyz)
/// writes frame f as 3 N_v doubles, x y z per point), without a
/// reconstructed trajectory matrix. spreads: SpreadsOf(original).
ErrorSummary SummarizeErrorsByFrames(const TrajectoryMatrix& original, const ErrorSummary& spreads,
  const std::function<void(Eigen::Index, double*)>& frame);

/// SummarizeErrorsByFrames's SquaredError and MaxError over some rows of
/// original alone: frame(f, xyz) writes those rows' points in the order of
/// rows (it is called from the current threads). Each frame is summed
/// alone, the frames' sums added in frame order: the same figures on any
/// number of threads.
ErrorSummary RowErrorsByFrames(const TrajectoryMatrix& original, const std::vector<std::int64_t>& rows,
  const std::function<void(Eigen::Index, double*)>& frame);

/// The errors of a sequence made of blocks (each measured against its own
/// centroids or mean frame): the sums add, the maximum is the largest.
ErrorSummary CombineErrors(const std::vector<ErrorSummary>& blocks);

class Communicator;

/// SummarizeErrors (KG, RMS, maximum) of the whole sequence, from each
/// process's trajectory rows and the flags of the rows it counts.
/// Collective.
ErrorSummary SummarizeErrors(const TrajectoryMatrix& original, const Eigen::MatrixXd& reconstructed,
  const std::vector<std::uint8_t>& counted, Communicator& comm);

} // namespace animgc
