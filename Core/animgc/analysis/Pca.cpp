#include "animgc/analysis/Pca.h"

#include "animgc/parallel/Threads.h"

#include <Eigen/Eigenvalues>

#include <algorithm>

namespace animgc
{

namespace
{
/// An eigenvector's sign is arbitrary and may follow rounding; fix it (the
/// largest entry positive) so that Gram matrices summed in another order,
/// as by a parallel run, give the same basis.
void FixSigns(Eigen::MatrixXd& vectors)
{
  for (Eigen::Index j = 0; j < vectors.cols(); ++j)
  {
    Eigen::Index largest = 0;
    vectors.col(j).cwiseAbs().maxCoeff(&largest);
    if (vectors(largest, j) < 0.0)
    {
      vectors.col(j) = -vectors.col(j);
    }
  }
}

/// The lower triangle of gram += block^T block, by panels of columns
/// computed in parallel. The panels do not depend on the thread count, so
/// neither do the sums' rounding and the basis.
void AddLowerGram(const Eigen::MatrixXd& block, Eigen::MatrixXd& gram)
{
  constexpr Eigen::Index PanelColumns = 32;
  const Eigen::Index cols = block.cols();
  ForEachRange(cols, PanelColumns,
    [&](Eigen::Index first, Eigen::Index width)
    {
      const Eigen::Index below = cols - first;
      const Eigen::MatrixXd panel = block.rightCols(below).transpose() * block.middleCols(first, width);
      gram.block(first, first, width, width).triangularView<Eigen::Lower>() += panel.topRows(width);
      gram.block(first + width, first, below - width, width) += panel.bottomRows(below - width);
    });
}

/// Eigen-decomposition of a Gram matrix whose lower triangle is filled.
/// Eigen sorts ascending; the file format and energy selection want descending.
void Decompose(const Eigen::MatrixXd& gram, Eigen::Index maxComponents, PrincipalTrajectories& result,
  Eigen::MatrixXd& vectors)
{
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(gram);
  result.Eigenvalues = solver.eigenvalues().reverse().cwiseMax(0.0);
  const Eigen::Index c = std::min(maxComponents, gram.rows());
  vectors = solver.eigenvectors().rowwise().reverse().leftCols(c);
  FixSigns(vectors);
}
}

PrincipalTrajectories ComputePrincipalTrajectories(const Eigen::MatrixXd& centred, Eigen::Index maxComponents)
{
  const Eigen::Index rows = centred.rows();
  const Eigen::Index cols = centred.cols();
  if (rows >= cols)
  {
    return PrincipalTrajectoriesByBlocks(
      rows, cols, [&centred](Eigen::Index first, Eigen::MatrixXd& block) { block = centred.middleRows(first, block.rows()); },
      maxComponents);
  }
  PrincipalTrajectories result;
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(rows, rows);
  gram.selfadjointView<Eigen::Lower>().rankUpdate(centred);
  Eigen::MatrixXd vectors;
  Decompose(gram, maxComponents, result, vectors);
  const Eigen::Index c = vectors.cols();
  // u = B^T v / sigma maps the vertex-side eigenvectors to trajectory space;
  // re-orthonormalize to remove the rounding that division amplifies.
  Eigen::MatrixXd basis = centred.transpose() * vectors;
  Eigen::Index kept = 0;
  for (Eigen::Index j = 0; j < c; ++j)
  {
    const double norm = basis.col(j).norm();
    if (norm > 0.0)
    {
      basis.col(kept++) = basis.col(j) / norm;
    }
  }
  basis.conservativeResize(Eigen::NoChange, kept);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(basis);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(basis.rows(), kept);
  // The sign convention of the B^T B path (largest entry positive), so that
  // both paths, and a parallel run's summed Gram matrix, agree.
  FixSigns(q);
  result.Basis = q;
  return result;
}

PrincipalTrajectories PrincipalTrajectoriesByBlocks(Eigen::Index rows, Eigen::Index cols, const RowBlockSource& source,
  Eigen::Index maxComponents, Communicator* comm)
{
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(cols, cols);
  Eigen::MatrixXd block;
  const Eigen::Index rowsPerBlock = RowsPerBlock(cols);
  for (Eigen::Index first = 0; first < rows; first += rowsPerBlock)
  {
    block.resize(std::min(rowsPerBlock, rows - first), cols);
    source(first, block);
    AddLowerGram(block, gram);
  }
  if (!comm)
  {
    return PrincipalTrajectoriesOfGram(gram, maxComponents);
  }
  SumOver(*comm, gram);
  PrincipalTrajectories pca;
  if (comm->Rank() == 0)
  {
    pca = PrincipalTrajectoriesOfGram(gram, maxComponents);
  }
  Eigen::MatrixXd eigenvalues = pca.Eigenvalues;
  BroadcastMatrix(*comm, eigenvalues);
  BroadcastMatrix(*comm, pca.Basis);
  pca.Eigenvalues = eigenvalues.col(0);
  return pca;
}

PrincipalTrajectories PrincipalTrajectoriesOfGram(const Eigen::MatrixXd& gram, Eigen::Index maxComponents)
{
  PrincipalTrajectories result;
  Decompose(gram, maxComponents, result, result.Basis);
  return result;
}

Eigen::Index ComponentsAtRate(const PrincipalTrajectories& pca, const Rate& rate)
{
  const Eigen::Index c = rate.Components > 0 ? static_cast<Eigen::Index>(rate.Components)
                                             : ComponentsForEnergy(pca.Eigenvalues, rate.EnergyThreshold);
  return std::min<Eigen::Index>(c, pca.Basis.cols());
}

Eigen::Index ComponentsForEnergy(const Eigen::VectorXd& eigenvalues, double percent)
{
  const double total = eigenvalues.sum();
  if (!(total > 0.0))
  {
    return 0;
  }
  const double target = std::clamp(percent, 0.0, 100.0) / 100.0 * total;
  double cumulative = 0.0;
  for (Eigen::Index c = 0; c < eigenvalues.size(); ++c)
  {
    cumulative += eigenvalues[c];
    if (cumulative >= target * (1.0 - 1e-12))
    {
      return c + 1;
    }
  }
  return eigenvalues.size();
}

} // namespace animgc
