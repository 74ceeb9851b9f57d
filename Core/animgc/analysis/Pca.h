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
  /// The eigenvalues of the centred data's covariance, descending: all of
  /// them, or the leading ones of a partial spectrum (see SpectrumNeed).
  Eigen::VectorXd Eigenvalues;
  /// The sum of the eigenvalues a partial spectrum left out (0 when
  /// Eigenvalues is complete): energy fractions stay exact either way.
  double UnresolvedEnergy = 0.0;
  /// Leading eigen-trajectories as orthonormal columns, 3N_f x c.
  Eigen::MatrixXd Basis;
};

/// The leading part of a spectrum its user can select: the components that
/// hold Energy percent of the total, and at least Components of them. Below
/// 100 %, a Gram matrix of PartialSpectrumRows or more rows is decomposed
/// for those leading eigenpairs alone (Lanczos, Spectra), not in full: a
/// full decomposition is cubic in the rows, which grow with the frames.
struct SpectrumNeed
{
  double Energy = 100.0;
  Eigen::Index Components = 0;
};

/// Below this size the full decomposition is a small part of an encode;
/// above it, it dominates: at 666 rows (222 frames, 15,625 points) the full
/// decompositions were half of S-CPCA's 3.3 s encode (1.7 s with Lanczos);
/// at 2,000 rows one takes 15 s where 20 leading eigenpairs take 0.2 s.
constexpr Eigen::Index PartialSpectrumRows = 512;

/// Leading eigen-trajectories of centred (N_v x 3N_f, columns of zero mean).
/// Works on the smaller Gram matrix: B^T B (3N_f x 3N_f) when N_v >= 3N_f,
/// otherwise B B^T (N_v x N_v), never a full SVD of both sides.
PrincipalTrajectories ComputePrincipalTrajectories(
  const Eigen::MatrixXd& centred, Eigen::Index maxComponents, const SpectrumNeed& need = {});

/// Fills block with rows first .. first + block.rows() - 1 of a centred matrix.
using RowBlockSource = std::function<void(Eigen::Index first, Eigen::MatrixXd& block)>;

/// ComputePrincipalTrajectories of a rows x cols centred matrix given by
/// blocks of rows, for rows >= cols: B^T B is summed block by block, so no
/// more than one block of the matrix exists at a time (large sequences).
/// With a communicator (collective): the processes' rows together, their
/// B^T B added, rank 0's decomposition on every process.
PrincipalTrajectories PrincipalTrajectoriesByBlocks(Eigen::Index rows, Eigen::Index cols, const RowBlockSource& source,
  Eigen::Index maxComponents, Communicator* comm = nullptr, const SpectrumNeed& need = {});

/// The same from B^T B of a centred matrix (its lower triangle is read),
/// however it was summed (a parallel run adds the processes' parts).
PrincipalTrajectories PrincipalTrajectoriesOfGram(
  const Eigen::MatrixXd& gram, Eigen::Index maxComponents, const SpectrumNeed& need = {});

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
/// of it (a trajectory matrix is tens of megabytes). m may be float32 (a
/// TrajectoryMatrix's): its values are widened.
template <typename Matrix, typename Index>
void GatherRowsInto(const Matrix& m, const Index* rows, Eigen::MatrixXd& block)
{
  for (Eigen::Index c = 0; c < block.cols(); ++c)
  {
    const auto* from = m.col(c).data();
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
/// energy, their sum plus unresolved (0 when the total is 0; all of them
/// when they do not reach it).
Eigen::Index ComponentsForEnergy(const Eigen::VectorXd& eigenvalues, double percent, double unresolved = 0.0);

/// The same for a spectrum, complete or partial.
inline Eigen::Index ComponentsForEnergy(const PrincipalTrajectories& pca, double percent)
{
  return ComponentsForEnergy(pca.Eigenvalues, percent, pca.UnresolvedEnergy);
}

/// The variance a spectrum's data holds: the sum of all its eigenvalues.
inline double TotalEnergy(const PrincipalTrajectories& pca)
{
  return pca.Eigenvalues.sum() + pca.UnresolvedEnergy;
}

/// The components a rate keeps of a spectrum: its fixed count, or those
/// that hold its energy threshold; never more than the basis has.
Eigen::Index ComponentsAtRate(const PrincipalTrajectories& pca, const Rate& rate);

} // namespace animgc
