#include "animgc/analysis/Pca.h"

#include "animgc/parallel/Threads.h"

#include <Eigen/Eigenvalues>
#include <Spectra/MatOp/DenseSymMatProd.h>
#include <Spectra/SymEigsSolver.h>

#include <algorithm>

namespace animgc
{

namespace
{
/// The energy the leading eigenvalues must reach to hold percent of total
/// (a relative 1e-12 below it, so that rounding in the sums does not add a
/// component): the one rule of ComponentsForEnergy and partial spectra.
double EnergyTarget(double total, double percent)
{
  return std::clamp(percent, 0.0, 100.0) / 100.0 * total * (1.0 - 1e-12);
}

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
void AddLowerGram(const Eigen::Ref<const Eigen::MatrixXd>& block, Eigen::MatrixXd& gram)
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

/// The lower triangle of the Gram matrix of rows [0, rows), summed by
/// blocks of RowsPerBlock(cols) rows: blockOf(first, count) gives each.
template <typename BlockOf>
Eigen::MatrixXd LowerGramByBlocks(Eigen::Index rows, Eigen::Index cols, BlockOf&& blockOf)
{
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(cols, cols);
  const Eigen::Index rowsPerBlock = RowsPerBlock(cols);
  for (Eigen::Index first = 0; first < rows; first += rowsPerBlock)
  {
    AddLowerGram(blockOf(first, std::min(rowsPerBlock, rows - first)), gram);
  }
  return gram;
}

/// The leading eigenpairs of a Gram matrix (lower triangle) by Lanczos,
/// as many as need asks, doubled from 16 until they hold its energy or
/// reach maxComponents (no caller selects more). False when they would be
/// a quarter of the rows or more (the full decomposition is then no
/// slower) or Lanczos did not converge.
bool DecomposeLeading(const Eigen::MatrixXd& gram, Eigen::Index maxComponents, const SpectrumNeed& need,
  PrincipalTrajectories& result, Eigen::MatrixXd& vectors)
{
  const Eigen::Index n = gram.rows();
  const double trace = gram.diagonal().sum();
  if (!(trace > 0.0))
  {
    return false;
  }
  Spectra::DenseSymMatProd<double, Eigen::Lower> product(gram);
  for (Eigen::Index wanted = std::min(maxComponents, std::max<Eigen::Index>(16, need.Components));
       wanted > 0 && 4 * wanted < n; wanted = std::min(2 * wanted, maxComponents))
  {
    Spectra::SymEigsSolver<Spectra::DenseSymMatProd<double, Eigen::Lower>> solver(
      product, wanted, std::min(n, 2 * wanted + 1));
    solver.init(); // a fixed start vector: the same basis every run
    solver.compute(Spectra::SortRule::LargestAlge, 1000, 1e-10);
    if (solver.info() != Spectra::CompInfo::Successful)
    {
      return false;
    }
    const Eigen::VectorXd values = solver.eigenvalues().cwiseMax(0.0);
    const double resolved = values.sum();
    const double unresolved = std::max(0.0, trace - resolved);
    if (resolved >= EnergyTarget(resolved + unresolved, need.Energy) || wanted == maxComponents)
    {
      result.Eigenvalues = values;
      result.UnresolvedEnergy = unresolved;
      vectors = solver.eigenvectors();
      FixSigns(vectors);
      return true;
    }
  }
  return false;
}

/// Eigen-decomposition of a Gram matrix whose lower triangle is filled:
/// in full, or its leading part where need allows (SpectrumNeed).
/// Eigen sorts ascending; the file format and energy selection want descending.
void Decompose(const Eigen::MatrixXd& gram, Eigen::Index maxComponents, const SpectrumNeed& need,
  PrincipalTrajectories& result, Eigen::MatrixXd& vectors)
{
  if (need.Energy < 100.0 && gram.rows() >= PartialSpectrumRows &&
    DecomposeLeading(gram, maxComponents, need, result, vectors))
  {
    return;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(gram);
  result.Eigenvalues = solver.eigenvalues().reverse().cwiseMax(0.0);
  result.UnresolvedEnergy = 0.0;
  const Eigen::Index c = std::min(maxComponents, gram.rows());
  vectors = solver.eigenvectors().rowwise().reverse().leftCols(c);
  FixSigns(vectors);
}
}

PrincipalTrajectories ComputePrincipalTrajectories(
  const Eigen::MatrixXd& centred, Eigen::Index maxComponents, const SpectrumNeed& need)
{
  const Eigen::Index rows = centred.rows();
  const Eigen::Index cols = centred.cols();
  if (rows >= cols)
  {
    // The rows read in place (a product packs its operands: the same sums
    // as PrincipalTrajectoriesByBlocks's copied blocks, without their 8 MB).
    return PrincipalTrajectoriesOfGram(
      LowerGramByBlocks(rows, cols, [&centred](Eigen::Index first, Eigen::Index count) { return centred.middleRows(first, count); }),
      maxComponents, need);
  }
  PrincipalTrajectories result;
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(rows, rows);
  gram.selfadjointView<Eigen::Lower>().rankUpdate(centred);
  Eigen::MatrixXd vectors;
  Decompose(gram, maxComponents, need, result, vectors);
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
  Eigen::Index maxComponents, Communicator* comm, const SpectrumNeed& need)
{
  Eigen::MatrixXd block;
  Eigen::MatrixXd gram = LowerGramByBlocks(rows, cols,
    [&](Eigen::Index first, Eigen::Index count) -> const Eigen::MatrixXd&
    {
      block.resize(count, cols);
      source(first, block);
      return block;
    });
  if (!comm)
  {
    return PrincipalTrajectoriesOfGram(gram, maxComponents, need);
  }
  SumOver(*comm, gram);
  PrincipalTrajectories pca;
  if (comm->Rank() == 0)
  {
    pca = PrincipalTrajectoriesOfGram(gram, maxComponents, need);
  }
  // The eigenvalues and, last, the unresolved energy.
  Eigen::MatrixXd values(pca.Eigenvalues.size() + 1, 1);
  values << pca.Eigenvalues, pca.UnresolvedEnergy;
  BroadcastMatrix(*comm, values);
  BroadcastMatrix(*comm, pca.Basis);
  pca.Eigenvalues = values.col(0).head(values.rows() - 1);
  pca.UnresolvedEnergy = values(values.rows() - 1, 0);
  return pca;
}

PrincipalTrajectories PrincipalTrajectoriesOfGram(
  const Eigen::MatrixXd& gram, Eigen::Index maxComponents, const SpectrumNeed& need)
{
  PrincipalTrajectories result;
  Decompose(gram, maxComponents, need, result, result.Basis);
  return result;
}

Eigen::Index ComponentsAtRate(const PrincipalTrajectories& pca, const Rate& rate)
{
  const Eigen::Index c = rate.Components > 0 ? static_cast<Eigen::Index>(rate.Components)
                                             : ComponentsForEnergy(pca, rate.EnergyThreshold);
  return std::min<Eigen::Index>(c, pca.Basis.cols());
}

Eigen::Index ComponentsForEnergy(const Eigen::VectorXd& eigenvalues, double percent, double unresolved)
{
  const double total = eigenvalues.sum() + unresolved;
  if (!(total > 0.0))
  {
    return 0;
  }
  const double target = EnergyTarget(total, percent);
  double cumulative = 0.0;
  for (Eigen::Index c = 0; c < eigenvalues.size(); ++c)
  {
    cumulative += eigenvalues[c];
    if (cumulative >= target)
    {
      return c + 1;
    }
  }
  return eigenvalues.size();
}

} // namespace animgc
