// Clustering of vertex trajectories for the clustered PCA codecs
// (thesis sections 2.3-2.4): subtractive clustering for stable initial
// centres, K-means on Euclidean distance (S-CPCA), and Sattler et al.'s
// reconstruction-error clustering (CPCA).
#pragma once

#include "animgc/parallel/Communicator.h"

#include <Eigen/Core>

#include <functional>

#include <cstdint>
#include <vector>

namespace animgc
{

struct SubtractiveOptions
{
  double RadiusA = 0.6325;         // r_a, in the unit hypercube of the normalized trajectories
  double RadiusBFactor = 1.414;    // r_b = RadiusBFactor * r_a
  /// Energy of the normalized trajectories kept by the reduced space in
  /// which potentials are computed (percent); 100 keeps every dimension.
  double ReducedEnergy = 99.99;
  int MaxReducedDimensions = 64;
  /// exp(-x) is treated as 0 beyond x = Truncation (e^-36 ~ 2e-16).
  double Truncation = 36.0;
  /// Above ExactPotentialLimit vertices, eq. 2.9-2.11 run on
  /// PotentialSources evenly spaced vertices alone, each a source and a
  /// candidate centre (the Gaussian of radius r_a is wide in the unit cube:
  /// its neighbourhoods hold most points, so the exact sum is quadratic).
  /// The limit is above every reference sequence (horse-gallop: 8431).
  Eigen::Index ExactPotentialLimit = 16384;
  Eigen::Index PotentialSources = 8192;
};

/// Indices of K vertices chosen as initial centres by subtractive clustering
/// (eq. 2.9-2.11) on min-max normalized trajectories, computed in a reduced
/// PCA space with a grid neighbour search that truncates the Gaussians.
/// progress, if given, receives values in [0, 1] while the potentials are summed.
/// With a share (a parallel run; collective), trajectories are this
/// process's rows and the centres are indices in the whole matrix, the same
/// on every process.
/// Stored: Eigen::MatrixXd or Eigen::MatrixXf (a float32 trajectory matrix, read as doubles).
template <typename Stored>
std::vector<std::int64_t> SubtractiveCentres(const Stored& trajectories, int clusters,
  const SubtractiveOptions& options = {}, const std::function<void(double)>& progress = {},
  const RowShare* share = nullptr);

/// The literal O(N_v^2 * 3N_f) computation of eq. 2.9-2.11, for tests.
std::vector<std::int64_t> SubtractiveCentresLiteral(
  const Eigen::MatrixXd& trajectories, int clusters, const SubtractiveOptions& options = {});

struct KMeansResult
{
  std::vector<int> Labels;           // cluster of each vertex
  Eigen::MatrixXd Centres;           // K x 3N_f
  std::vector<double> Objective;     // sum of squared distances after each iteration
  int Iterations = 0;
};

/// K-means (eq. 2.16-2.19) from the given centre rows, until no more than
/// settledMoves rows (of all processes) change cluster in an iteration, or
/// maxIterations. An emptied cluster keeps its previous centre.
/// With a share (collective): this process's rows, their labels; the
/// centres and the objective are the whole matrix's.
/// Stored: as SubtractiveCentres's.
template <typename Stored>
KMeansResult KMeans(const Stored& trajectories, const Eigen::MatrixXd& initialCentres, int maxIterations = 200,
  const RowShare* share = nullptr, std::int64_t settledMoves = 0);

struct LabelMeans
{
  Eigen::MatrixXd Means;             // K x 3N_f; a row of no member is zero
  std::vector<std::int64_t> Counts;  // members of each label
};

/// The mean trajectory of each label's rows (eq. 2.19), labels within 0..K-1.
/// With a share (collective): this process's rows and labels, the means and
/// counts the whole matrix's.
template <typename Stored>
LabelMeans MeansByLabel(const Stored& trajectories, const std::vector<int>& labels, Eigen::Index k,
  const RowShare* share = nullptr);

/// A deterministic pseudo-random choice of K distinct vertex indices.
std::vector<std::int64_t> RandomCentres(std::int64_t numberOfPoints, int clusters, std::uint64_t seed);

} // namespace animgc
