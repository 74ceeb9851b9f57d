// Frequent Directions (Liberty 2013; Ghashami et al. 2016): a sketch of the
// column space of a tall matrix A whose columns come a few at a time, as a
// sequence's frames do. The sketch S (rows x 2L) keeps
// 0 <= x^T (A A^T - S S^T) x <= |A - A_k|_F^2 / (L - k) for every unit x and
// k < L, in memory that does not grow with A's columns: the first pass of
// an encoder whose windows share one block's coefficients (DECISIONS
// "Windows sharing the first block's coefficients").
#pragma once

#include <Eigen/Core>

namespace animgc
{

class FrequentDirections
{
public:
  /// rows: of A; directions: L, the directions the sketch resolves (it
  /// holds 2L columns).
  FrequentDirections(Eigen::Index rows, Eigen::Index directions);
  /// Appends columns (rows x any) of A.
  void Append(const Eigen::MatrixXd& columns);

  struct Directions
  {
    Eigen::MatrixXd Vectors;      // rows x r, orthonormal, leading first
    Eigen::VectorXd SquaredValues; // their squared singular values, descending
  };
  /// The sketch's nonzero directions (r <= 2L), leading first.
  Directions Leading() const;
  /// |A|_F^2 of every column appended, exactly.
  double AppendedEnergy() const { return Energy; }
  /// The sum of the shrinks so far: |A A^T - S S^T|_2 is at most this.
  double LostEnergyBound() const { return Shrunk; }
  Eigen::Index Rows() const { return Sketch.rows(); }

private:
  /// Rotates the sketch onto its singular directions and subtracts the L-th
  /// squared singular value from each, freeing at least L + 1 columns.
  void Shrink();
  Eigen::MatrixXd Sketch; // rows x 2L; columns Used.. are zero
  Eigen::Index L = 0;
  Eigen::Index Used = 0;
  double Energy = 0.0;
  double Shrunk = 0.0;
};

} // namespace animgc
