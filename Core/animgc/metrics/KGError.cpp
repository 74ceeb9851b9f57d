#include "animgc/metrics/KGError.h"

#include "animgc/analysis/Pca.h"
#include "animgc/parallel/Communicator.h"
#include "animgc/parallel/Threads.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace animgc
{

namespace
{
/// 100 * numerator / denominator with the limits the formula intends:
/// 0 when nothing differs, infinity when a non-zero error meets a zero spread.
double Percent(double numerator, double denominator)
{
  if (numerator == 0.0)
  {
    return 0.0;
  }
  if (denominator == 0.0)
  {
    return std::numeric_limits<double>::infinity();
  }
  return 100.0 * numerator / denominator;
}
}

namespace
{
// Stored: a trajectory matrix of doubles or floats, read as doubles.
template <typename Stored>
double SquaredSpread(const Stored& stored)
{
  decltype(auto) original = stored.template cast<double>();
  // A column of B is one coordinate of one frame; its mean over the rows is
  // that frame's centroid coordinate.
  const Eigen::RowVectorXd frameCentroids = ColumnMeans(stored);
  return (original.rowwise() - frameCentroids).squaredNorm();
}

template <typename Stored>
double SquaredSpreadTemporalMean(const Stored& stored)
{
  decltype(auto) original = stored.template cast<double>();
  const Eigen::Index nv = original.rows();
  const Eigen::Index nf = original.cols() / 3;
  Eigen::MatrixXd meanFrame = Eigen::MatrixXd::Zero(nv, 3);
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    meanFrame += original.middleCols(3 * f, 3);
  }
  meanFrame /= static_cast<double>(nf);
  double spread2 = 0.0;
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    spread2 += (original.middleCols(3 * f, 3) - meanFrame).squaredNorm();
  }
  return spread2;
}
}

double KGError(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed)
{
  return Percent((original - reconstructed).norm(), std::sqrt(SquaredSpread(original)));
}

double KGErrorTemporalMean(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed)
{
  return Percent((original - reconstructed).norm(), std::sqrt(SquaredSpreadTemporalMean(original)));
}

Eigen::MatrixXd VertexDistances(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed)
{
  const Eigen::Index nf = original.cols() / 3;
  Eigen::MatrixXd d(original.rows(), nf);
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    d.col(f) = (original.middleCols(3 * f, 3) - reconstructed.middleCols(3 * f, 3)).rowwise().norm();
  }
  return d;
}

ErrorSummary SummarizeErrors(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed)
{
  ErrorSummary s;
  const Eigen::MatrixXd d = VertexDistances(original, reconstructed);
  s.SquaredError = d.squaredNorm();
  s.Spread = SquaredSpread(original);
  s.SpreadTemporalMean = SquaredSpreadTemporalMean(original);
  s.VertexFrames = static_cast<double>(d.size());
  s.MaxError = d.size() > 0 ? d.maxCoeff() : 0.0;
  return CombineErrors({ s });
}

namespace
{
template <typename Stored>
ErrorSummary ErrorsByFrames(const Stored& stored, const ErrorSummary& spreads,
  const std::function<void(Eigen::Index, double*)>& frame)
{
  decltype(auto) original = stored.template cast<double>();
  ErrorSummary s = spreads;
  const Eigen::Index nf = original.cols() / 3;
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> points(original.rows(), 3);
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    frame(f, points.data());
    // Each distance rounded as VertexDistances rounds it, then squared.
    const Eigen::VectorXd d = (original.middleCols(3 * f, 3) - points).rowwise().norm();
    s.SquaredError += d.squaredNorm();
    if (d.size() > 0)
    {
      s.MaxError = std::max(s.MaxError, d.maxCoeff());
    }
  }
  return CombineErrors({ s });
}

template <typename Stored>
ErrorSummary RowErrors(const Stored& original, const std::vector<std::int64_t>& rows,
  const std::function<void(Eigen::Index, double*)>& frame)
{
  constexpr std::int64_t FramesPerPiece = 4;
  const Eigen::Index nf = original.cols() / 3;
  const Eigen::Index n = static_cast<Eigen::Index>(rows.size());
  std::vector<double> squared(static_cast<std::size_t>(nf)), largest(static_cast<std::size_t>(nf));
  ForEachRange(nf, FramesPerPiece,
    [&](std::int64_t first, std::int64_t count)
    {
      Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> points(n, 3);
      Eigen::Matrix<double, Eigen::Dynamic, 3> originals(n, 3);
      for (Eigen::Index f = first; f < first + count; ++f)
      {
        frame(f, points.data());
        for (int k = 0; k < 3; ++k)
        {
          const auto* column = original.col(3 * f + k).data();
          for (Eigen::Index i = 0; i < n; ++i)
          {
            originals(i, k) = column[rows[static_cast<std::size_t>(i)]];
          }
        }
        // Each distance as SummarizeErrorsByFrames rounds it.
        const Eigen::VectorXd d = (originals - points).rowwise().norm();
        squared[static_cast<std::size_t>(f)] = d.squaredNorm();
        largest[static_cast<std::size_t>(f)] = n > 0 ? d.maxCoeff() : 0.0;
      }
    });
  ErrorSummary s;
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    s.SquaredError += squared[static_cast<std::size_t>(f)];
    s.MaxError = std::max(s.MaxError, largest[static_cast<std::size_t>(f)]);
  }
  return s;
}

}

ErrorSummary SpreadsOf(const TrajectoryMatrix& original)
{
  ErrorSummary s;
  original.Visit(
    [&](const auto& b)
    {
      s.Spread = SquaredSpread(b);
      s.SpreadTemporalMean = SquaredSpreadTemporalMean(b);
    });
  s.VertexFrames = static_cast<double>(original.rows()) * static_cast<double>(original.cols() / 3);
  return s;
}

ErrorSummary SummarizeErrorsByFrames(const TrajectoryMatrix& trajectories, const ErrorSummary& spreads,
  const std::function<void(Eigen::Index, double*)>& frame)
{
  return trajectories.Visit([&](const auto& stored) { return ErrorsByFrames(stored, spreads, frame); });
}

ErrorSummary RowErrorsByFrames(const TrajectoryMatrix& trajectories, const std::vector<std::int64_t>& rows,
  const std::function<void(Eigen::Index, double*)>& frame)
{
  return trajectories.Visit([&](const auto& stored) { return RowErrors(stored, rows, frame); });
}

ErrorSummary CombineErrors(const std::vector<ErrorSummary>& blocks)
{
  ErrorSummary s;
  for (const ErrorSummary& b : blocks)
  {
    s.SquaredError += b.SquaredError;
    s.Spread += b.Spread;
    s.SpreadTemporalMean += b.SpreadTemporalMean;
    s.VertexFrames += b.VertexFrames;
    s.MaxError = std::max(s.MaxError, b.MaxError);
  }
  s.KGError = Percent(std::sqrt(s.SquaredError), std::sqrt(s.Spread));
  s.KGErrorTemporalMean = Percent(std::sqrt(s.SquaredError), std::sqrt(s.SpreadTemporalMean));
  s.RMS = s.VertexFrames > 0 ? std::sqrt(s.SquaredError / s.VertexFrames) : 0.0;
  return s;
}

ErrorSummary SummarizeErrors(const TrajectoryMatrix& original, const Eigen::MatrixXd& reconstructed,
  const std::vector<std::uint8_t>& counted, Communicator& comm)
{
  std::vector<Eigen::Index> rows;
  for (std::size_t i = 0; i < counted.size(); ++i)
  {
    if (counted[i])
    {
      rows.push_back(static_cast<Eigen::Index>(i));
    }
  }
  Eigen::MatrixXd a(static_cast<Eigen::Index>(rows.size()), original.cols());
  Eigen::MatrixXd b(a.rows(), a.cols());
  original.Visit([&](const auto& m) { GatherRowsInto(m, rows.data(), a); });
  GatherRowsInto(reconstructed, rows.data(), b);
  const Eigen::Index nf = original.cols() / 3;
  const Eigen::MatrixXd d = VertexDistances(a, b);
  double count = static_cast<double>(a.rows());
  comm.Sum(&count, 1);
  Eigen::VectorXd centroids = a.colwise().sum().transpose();
  comm.Sum(centroids.data(), static_cast<std::size_t>(centroids.size()));
  centroids /= count;
  Eigen::MatrixXd meanFrame = Eigen::MatrixXd::Zero(a.rows(), 3);
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    meanFrame += a.middleCols(3 * f, 3) / static_cast<double>(nf);
  }
  double sums[4] = { d.squaredNorm(), (a.rowwise() - centroids.transpose()).squaredNorm(), 0.0,
    d.size() > 0 ? d.maxCoeff() : 0.0 };
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    sums[2] += (a.middleCols(3 * f, 3) - meanFrame).squaredNorm();
  }
  comm.Sum(sums, 3);
  comm.Maximum(sums + 3, 1);
  ErrorSummary s;
  s.SquaredError = sums[0];
  s.Spread = sums[1];
  s.SpreadTemporalMean = sums[2];
  s.MaxError = sums[3];
  s.VertexFrames = count * static_cast<double>(nf);
  return CombineErrors({ s });
}

} // namespace animgc
