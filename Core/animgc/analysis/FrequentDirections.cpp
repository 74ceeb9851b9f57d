#include "animgc/analysis/FrequentDirections.h"

#include "animgc/Errors.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace animgc
{

namespace
{
/// The eigenpairs of S^T S (ascending, as Eigen gives them) of S's columns.
Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> GramEigenpairs(const Eigen::MatrixXd& columns)
{
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(columns.cols(), columns.cols());
  gram.selfadjointView<Eigen::Lower>().rankUpdate(columns.transpose());
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gram.selfadjointView<Eigen::Lower>());
}
}

FrequentDirections::FrequentDirections(Eigen::Index rows, Eigen::Index directions)
  : Sketch(Eigen::MatrixXd::Zero(rows, 2 * directions))
  , L(directions)
{
  if (rows < 1 || directions < 1)
  {
    throw InputError("a Frequent Directions sketch needs rows and directions");
  }
}

void FrequentDirections::Append(const Eigen::MatrixXd& columns)
{
  if (columns.rows() != Sketch.rows())
  {
    throw InputError("columns of " + std::to_string(columns.rows()) + " rows for a sketch of " +
      std::to_string(Sketch.rows()));
  }
  Energy += columns.squaredNorm();
  for (Eigen::Index first = 0; first < columns.cols();)
  {
    if (Used == Sketch.cols())
    {
      Shrink();
    }
    const Eigen::Index count = std::min(columns.cols() - first, Sketch.cols() - Used);
    Sketch.middleCols(Used, count) = columns.middleCols(first, count);
    Used += count;
    first += count;
  }
}

void FrequentDirections::Shrink()
{
  const auto eigen = GramEigenpairs(Sketch.leftCols(Used));
  const Eigen::Index n = Used;
  // Eigen orders ascending: the L-th largest is at n - L.
  const double delta = std::max(0.0, eigen.eigenvalues()[n - L]);
  Shrunk += delta;
  // S V = U Sigma: each kept direction scaled to sqrt(sigma^2 - delta).
  Eigen::Index kept = 0;
  Eigen::MatrixXd rotated(Sketch.rows(), L);
  for (Eigen::Index j = n - 1; j > n - L; --j)
  {
    const double squared = eigen.eigenvalues()[j];
    if (squared <= delta)
    {
      break;
    }
    rotated.col(kept++).noalias() = Sketch.leftCols(n) * (eigen.eigenvectors().col(j) * std::sqrt((squared - delta) / squared));
  }
  Sketch.leftCols(kept) = rotated.leftCols(kept);
  Sketch.middleCols(kept, Sketch.cols() - kept).setZero();
  Used = kept;
}

FrequentDirections::Directions FrequentDirections::Leading() const
{
  Directions d;
  const auto eigen = GramEigenpairs(Sketch.leftCols(Used));
  // Directions far below the largest are rounding (the Gram squares S's condition).
  const double largest = Used > 0 ? eigen.eigenvalues()[Used - 1] : 0.0;
  Eigen::Index r = 0;
  while (r < Used && eigen.eigenvalues()[Used - 1 - r] > 1e-13 * largest)
  {
    ++r;
  }
  d.Vectors.resize(Sketch.rows(), r);
  d.SquaredValues.resize(r);
  for (Eigen::Index i = 0; i < r; ++i)
  {
    const double squared = eigen.eigenvalues()[Used - 1 - i];
    d.SquaredValues[i] = squared;
    d.Vectors.col(i).noalias() = Sketch.leftCols(Used) * (eigen.eigenvectors().col(Used - 1 - i) / std::sqrt(squared));
  }
  return d;
}

} // namespace animgc
