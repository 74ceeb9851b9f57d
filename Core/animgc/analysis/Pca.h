// PCA of vertex trajectories (thesis section 2.2, applied to the trajectory
// matrix B as in CPCA/S-CPCA): eigen-trajectories and their coefficients.
#pragma once

#include "animgc/Rate.h"
#include "animgc/parallel/Communicator.h"

#include <Eigen/Core>

#include <algorithm>
#include <functional>

namespace animgc
{

struct PrincipalTrajectories
{
  /// All eigenvalues of the centred data's covariance, descending.
  Eigen::VectorXd Eigenvalues;
  /// Leading eigen-trajectories as orthonormal columns, 3N_f x c.
  Eigen::MatrixXd Basis;
};

/// Leading eigen-trajectories of centred (N_v x 3N_f, columns of zero mean).
/// Works on the smaller Gram matrix: B^T B (3N_f x 3N_f) when N_v >= 3N_f,
/// otherwise B B^T (N_v x N_v), never a full SVD of both sides.
PrincipalTrajectories ComputePrincipalTrajectories(const Eigen::MatrixXd& centred, Eigen::Index maxComponents);

/// Fills block with rows first .. first + block.rows() - 1 of a centred matrix.
using RowBlockSource = std::function<void(Eigen::Index first, Eigen::MatrixXd& block)>;

/// ComputePrincipalTrajectories of a rows x cols centred matrix given by
/// blocks of rows, for rows >= cols: B^T B is summed block by block, so no
/// more than one block of the matrix exists at a time (large sequences).
/// With a communicator (collective): the processes' rows together, their
/// B^T B added, rank 0's decomposition on every process.
PrincipalTrajectories PrincipalTrajectoriesByBlocks(Eigen::Index rows, Eigen::Index cols, const RowBlockSource& source,
  Eigen::Index maxComponents, Communicator* comm = nullptr);

/// The same from B^T B of a centred matrix (its lower triangle is read),
/// however it was summed (a parallel run adds the processes' parts).
PrincipalTrajectories PrincipalTrajectoriesOfGram(const Eigen::MatrixXd& gram, Eigen::Index maxComponents);

/// Rows per block for PrincipalTrajectoriesByBlocks and similar passes: a
/// block of about 8 MiB of doubles whatever the number of frames, so that a
/// pass over a sequence adds little beside its trajectory matrix (a block of
/// 4096 rows of dance's 603 columns was 20 MB, more than half the matrix).
inline Eigen::Index RowsPerBlock(Eigen::Index cols)
{
  constexpr Eigen::Index blockElements = Eigen::Index(1) << 20;
  return std::max<Eigen::Index>(256, blockElements / std::max<Eigen::Index>(cols, 1));
}

/// block's rows are the rows of m that rows[0 .. block.rows()) name. Copied
/// column by column: m is column-major, so a row copy strides through all
/// of it (a trajectory matrix is tens of megabytes).
template <typename Index>
void GatherRowsInto(const Eigen::MatrixXd& m, const Index* rows, Eigen::MatrixXd& block)
{
  for (Eigen::Index c = 0; c < block.cols(); ++c)
  {
    const double* from = m.col(c).data();
    double* to = block.col(c).data();
    for (Eigen::Index i = 0; i < block.rows(); ++i)
    {
      to[i] = from[rows[i]];
    }
  }
}

/// The reverse: block's rows to the rows of m that rows names, column by column.
template <typename Index>
void ScatterRowsInto(const Eigen::MatrixXd& block, const Index* rows, Eigen::MatrixXd& m)
{
  for (Eigen::Index c = 0; c < block.cols(); ++c)
  {
    const double* from = block.col(c).data();
    double* to = m.col(c).data();
    for (Eigen::Index i = 0; i < block.rows(); ++i)
    {
      to[rows[i]] = from[i];
    }
  }
}

/// Smallest c whose leading eigenvalues hold at least percent of the total
/// energy (0 when the total is 0).
Eigen::Index ComponentsForEnergy(const Eigen::VectorXd& eigenvalues, double percent);

/// The components a rate keeps of a spectrum: its fixed count, or those
/// that hold its energy threshold; never more than the basis has.
Eigen::Index ComponentsAtRate(const PrincipalTrajectories& pca, const Rate& rate);

} // namespace animgc
