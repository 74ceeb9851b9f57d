// PCA of vertex trajectories (thesis section 2.2, applied to the trajectory
// matrix B as in CPCA/S-CPCA): eigen-trajectories and their coefficients.
#pragma once

#include "animgc/Communicator.h"

#include <Eigen/Core>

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

/// Rows per block for PrincipalTrajectoriesByBlocks and similar passes.
constexpr Eigen::Index RowBlock = 4096;

/// Smallest c whose leading eigenvalues hold at least percent of the total
/// energy (0 when the total is 0).
Eigen::Index ComponentsForEnergy(const Eigen::VectorXd& eigenvalues, double percent);

} // namespace animgc
