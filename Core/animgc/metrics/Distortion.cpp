#include "animgc/metrics/Distortion.h"

#include "animgc/Errors.h"
#include "animgc/metrics/Dmpd.h"
#include "animgc/metrics/KGError.h"
#include "animgc/metrics/Sted.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace animgc
{

namespace
{
/// KG, RMS, maximum, MSE (eq. 5.8), SNR (eq. 5.9) and ARMS (eq. 5.1).
void NonPerceptual(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed, Pool& pool, DistortionReport& r)
{
  const Eigen::Index nf = original.cols() / 3;
  const double vertices = pool.Vertices;
  const ErrorSummary summary = PooledErrors(original, reconstructed, pool);
  r.KGError = summary.KGError;
  r.KGErrorTemporalMean = summary.KGErrorTemporalMean;
  r.MaxError = summary.MaxError;
  r.RMS = summary.RMS;
  const double squaredError = summary.SquaredError;
  double energy = pool.CountedRows(original).squaredNorm();
  pool.Sum(&energy, 1);
  r.MSE = squaredError / (3.0 * vertices * static_cast<double>(nf));          // eq. 5.8
  r.SNR = squaredError == 0.0 ? std::numeric_limits<double>::infinity()            // eq. 5.9
                              : 10.0 * std::log10(energy / squaredError);
  r.VertexError = VertexDistances(original, reconstructed);
  r.FrameRMS.setZero(nf);
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    r.FrameRMS[f] = pool.SumOfPowers(r.VertexError.col(f), 2.0);
  }
  pool.Sum(r.FrameRMS);
  r.FrameRMS = (r.FrameRMS / vertices).cwiseSqrt();
  r.ARMS = r.FrameRMS.mean(); // eq. 5.1
}

/// AHD: the symmetric vertex Hausdorff distance of each frame (eq. 5.2-5.4), serial.
void AverageHausdorff(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed, DistortionReport& r)
{
  const Eigen::Index nf = original.cols() / 3;
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    const FramePoints p = FrameOf(original, f);
    const FramePoints q = FrameOf(reconstructed, f);
    r.FrameHausdorff[f] = std::max(DirectedHausdorff(p, q), DirectedHausdorff(q, p)); // eq. 5.2
  }
  r.AHD = r.FrameHausdorff.mean();
}
} // namespace

DistortionReport ComputeDistortion(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed,
  const MeshGraph& g, const DistortionOptions& o, const ProgressCallback& progress, const DistortionPiece* piece)
{
  const Eigen::Index nv = original.rows();
  const Eigen::Index nf = original.cols() / 3;
  DistortionReport r;
  if (piece && o.ComputeAHD)
  {
    throw InputError("AHD compares whole vertex sets and is not computed in a parallel run");
  }
  // Means over vertices and norms over edges are pooled: local sums of the
  // counted vertices and edges, added over the processes of a parallel run.
  Pool pool(g, nv, piece);
  NonPerceptual(original, reconstructed, pool, r);

  // The perceptual metrics visit the frames once, together.
  const StedMetric sted(g, o, nf, r);
  AistedMetric aisted(g, o, nv, nf, r);
  const DmpdMetric dmpd(original, reconstructed, g, o, pool, r);
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    const FramePoints p = FrameOf(original, f);
    const FramePoints q = FrameOf(reconstructed, f);
    const Eigen::VectorXd el = EdgeLengths(g, p);
    sted.AddFrame(f, el, q, pool, r);
    aisted.AddFrame(f, original, p, q, el, pool, r);
    dmpd.AddFrame(f, p, q, pool, r);
    if (progress)
    {
      progress(0.9 * (f + 1) / nf);
    }
  }
  sted.Finish(original, reconstructed, pool, r);
  aisted.Finish(pool, r);
  dmpd.Finish(pool, r);
  r.FrameHausdorff.setZero(nf);
  if (o.ComputeAHD)
  {
    AverageHausdorff(original, reconstructed, r);
  }
  if (progress)
  {
    progress(1.0);
  }
  return r;
}

} // namespace animgc
